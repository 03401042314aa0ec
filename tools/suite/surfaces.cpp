#include "surfaces.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <utility>

namespace bsnormal::suite {
namespace {

constexpr double kPi = std::numbers::pi;

// A (columns x rows) grid of vertices, column index periodic when `wrapColumns`, split into
// triangles (a, b, c), (a, c, d) with a = (i, j), b = (i + 1, j), c = (i + 1, j + 1), d = (i, j + 1).
struct Grid {
    int columns, rows;
    bool wrapColumns;
    std::uint32_t index(int i, int j) const {
        if (wrapColumns) i %= columns;
        return static_cast<std::uint32_t>(j * columns + i);
    }
};

void addGridTriangles(Mesh& mesh, const Grid& g, std::uint32_t offset = 0) {
    const int quadColumns = g.wrapColumns ? g.columns : g.columns - 1;
    for (int j = 0; j + 1 < g.rows; ++j)
        for (int i = 0; i < quadColumns; ++i) {
            const std::uint32_t a = offset + g.index(i, j), b = offset + g.index(i + 1, j),
                                c = offset + g.index(i + 1, j + 1), d = offset + g.index(i, j + 1);
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
        }
}

void addVertex(Mesh& mesh, const glm::dvec3& p, const glm::dvec3& n) {
    mesh.positions.emplace_back(p);
    mesh.normals.emplace_back(glm::normalize(n));
}

// Sphere-like mesh: poles plus (rings - 1) latitude rings of `segments` vertices; `at` maps the
// unit-sphere point to the surface and gives the surface normal there.
template <class At>
Mesh latitudeMesh(int segments, int rings, At at) {
    Mesh mesh;
    auto emit = [&](double theta, double phi) {
        const glm::dvec3 s(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        const auto [p, n] = at(s);
        addVertex(mesh, p, n);
    };
    emit(0.0, 0.0);  // north pole: vertex 0
    for (int k = 1; k < rings; ++k)
        for (int j = 0; j < segments; ++j) emit(kPi * k / rings, 2.0 * kPi * j / segments);
    emit(kPi, 0.0);  // south pole: last vertex
    const auto south = static_cast<std::uint32_t>(mesh.positions.size() - 1);
    auto ring = [&](int k, int j) { return static_cast<std::uint32_t>(1 + (k - 1) * segments + j % segments); };
    for (int j = 0; j < segments; ++j) mesh.triangles.push_back({0u, ring(1, j), ring(1, j + 1)});
    for (int k = 1; k + 1 < rings; ++k)
        for (int j = 0; j < segments; ++j) {
            mesh.triangles.push_back({ring(k, j), ring(k + 1, j), ring(k + 1, j + 1)});
            mesh.triangles.push_back({ring(k, j), ring(k + 1, j + 1), ring(k, j + 1)});
        }
    for (int j = 0; j < segments; ++j) mesh.triangles.push_back({ring(rings - 1, j), south, ring(rings - 1, j + 1)});
    return mesh;
}

std::string dims(int a, int b) { return std::to_string(a) + "x" + std::to_string(b); }

// Closest point on the ellipsoid sum (x_i / e_i)^2 = 1 to y, after Eberly: x_i = e_i^2 y_i /
// (t + e_i^2) where t is the root of F(t) = sum (e_i y_i / (t + e_i^2))^2 - 1, F decreasing on
// t > -min e_i^2 (over the y_i != 0). Returns the normal there, grad = y_i / (t + e_i^2).
glm::dvec3 ellipsoidNormal(const glm::dvec3& y, const glm::dvec3& e) {
    double lo = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
        if (y[i] != 0.0) lo = std::max(lo, -e[i] * e[i]);
    double hi = glm::length(y) * std::max({e.x, e.y, e.z});
    auto F = [&](double t) {
        double s = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double q = e[i] * y[i] / (t + e[i] * e[i]);
            s += q * q;
        }
        return s - 1.0;
    };
    for (int iteration = 0; iteration < 200 && hi - lo > 1e-17 * std::max(1.0, std::abs(hi)); ++iteration) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) break;
        (F(mid) > 0.0 ? lo : hi) = mid;
    }
    const double t = 0.5 * (lo + hi);
    return glm::normalize(glm::dvec3(y.x / (t + e.x * e.x), y.y / (t + e.y * e.y), y.z / (t + e.z * e.z)));
}

}  // namespace

Surface uvSphere(int segments, int rings) {
    Surface s;
    s.name = "UV sphere " + dims(segments, rings);
    s.mesh = latitudeMesh(segments, rings, [](const glm::dvec3& p) { return std::pair(p, p); });
    s.trueNormal = [](const glm::dvec3& p) { return glm::normalize(p); };
    return s;
}

Surface icosphere(int level) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<glm::dvec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (auto& p : v) p = glm::normalize(p);
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto [it, inserted] = midpoints.try_emplace(key, static_cast<std::uint32_t>(v.size()));
            if (inserted) v.push_back(glm::normalize(v[a] + v[b]));
            return it->second;
        };
        std::vector<glm::uvec3> next;
        for (const auto& tri : f) {
            const std::uint32_t ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]),
                                ca = midpoint(tri[2], tri[0]);
            next.insert(next.end(), {{tri[0], ab, ca}, {tri[1], bc, ab}, {tri[2], ca, bc}, {ab, bc, ca}});
        }
        f = std::move(next);
    }
    Surface s;
    s.name = "icosphere " + std::to_string(f.size());
    for (const auto& p : v) addVertex(s.mesh, p, p);
    s.mesh.triangles = f;
    s.trueNormal = [](const glm::dvec3& p) { return glm::normalize(p); };
    return s;
}

Surface torus(int segments, int sides, double R, double r) {
    Surface s;
    s.name = "torus " + dims(segments, sides);
    for (int j = 0; j < sides; ++j)
        for (int i = 0; i < segments; ++i) {
            const double u = 2.0 * kPi * i / segments, v = 2.0 * kPi * j / sides;
            const glm::dvec3 n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
            addVertex(s.mesh, glm::dvec3(R * std::cos(u), R * std::sin(u), 0.0) + r * n, n);
        }
    // Rows wrap too: add the first row again as a virtual row by index arithmetic.
    for (int j = 0; j < sides; ++j)
        for (int i = 0; i < segments; ++i) {
            auto at = [&](int ii, int jj) {
                return static_cast<std::uint32_t>((jj % sides) * segments + ii % segments);
            };
            s.mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            s.mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    s.trueNormal = [R](const glm::dvec3& p) {
        const glm::dvec3 axis = R * glm::normalize(glm::dvec3(p.x, p.y, 0.0));
        return glm::normalize(p - axis);
    };
    return s;
}

Surface irregularTorus(int segments, int sides, std::uint64_t seed, double R, double r) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.25, 0.25);
    Surface s;
    s.name = "irregular torus " + dims(segments, sides);
    for (int j = 0; j < sides; ++j)
        for (int i = 0; i < segments; ++i) {
            const double u = 2.0 * kPi * (i + jitter(rng)) / segments, v = 2.0 * kPi * (j + jitter(rng)) / sides;
            const glm::dvec3 n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
            addVertex(s.mesh, glm::dvec3(R * std::cos(u), R * std::sin(u), 0.0) + r * n, n);
        }
    std::bernoulli_distribution flip(0.5);
    auto at = [&](int i, int j) { return static_cast<std::uint32_t>((j % sides) * segments + i % segments); };
    for (int j = 0; j < sides; ++j)
        for (int i = 0; i < segments; ++i) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (flip(rng)) {
                s.mesh.triangles.push_back({a, b, d});
                s.mesh.triangles.push_back({b, c, d});
            } else {
                s.mesh.triangles.push_back({a, b, c});
                s.mesh.triangles.push_back({a, c, d});
            }
        }
    s.trueNormal = [R](const glm::dvec3& p) {
        const glm::dvec3 axis = R * glm::normalize(glm::dvec3(p.x, p.y, 0.0));
        return glm::normalize(p - axis);
    };
    return s;
}

Surface jitteredIcosphere(int level, std::uint64_t seed) {
    Surface s = icosphere(level);
    s.name = "jittered icosphere " + std::to_string(s.mesh.triangles.size());
    // Shortest edge length of the regular icosphere bounds the move, so no triangle flips.
    double shortest = 1e9;
    for (const auto& t : s.mesh.triangles)
        for (int k = 0; k < 3; ++k)
            shortest = std::min(shortest, double(glm::length(s.mesh.positions[t[k]] - s.mesh.positions[t[(k + 1) % 3]])));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> jitter(-1.0, 1.0);
    for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
        const glm::dvec3 p(s.mesh.positions[v]);
        glm::dvec3 offset(jitter(rng), jitter(rng), jitter(rng));
        offset -= glm::dot(offset, p) * p;  // tangential
        if (glm::length(offset) > 1.0) offset = glm::normalize(offset);
        const glm::dvec3 q = glm::normalize(p + 0.25 * shortest * offset);
        s.mesh.positions[v] = glm::vec3(q);
        s.mesh.normals[v] = glm::vec3(q);
    }
    return s;
}

Surface ellipsoid(int segments, int rings, glm::dvec3 e) {
    Surface s;
    s.name = "ellipsoid " + dims(segments, rings);
    // Other semi-axes than the default's are named, so that each shape is its own suite surface.
    if (e != glm::dvec3(1.0, 0.6, 0.35)) {
        char axes[64];
        std::snprintf(axes, sizeof axes, " %g:%g:%g", e.x, e.y, e.z);  // no commas: a CSV field
        s.name += axes;
    }
    s.mesh = latitudeMesh(segments, rings, [e](const glm::dvec3& p) {
        const glm::dvec3 x = p * e;
        return std::pair(x, x / (e * e));
    });
    s.trueNormal = [e](const glm::dvec3& p) { return ellipsoidNormal(p, e); };
    return s;
}

Surface cylinder(int segments, int stacks) {
    Surface s;
    s.name = "cylinder " + dims(segments, stacks);
    for (int j = 0; j <= stacks; ++j)
        for (int i = 0; i < segments; ++i) {
            const double phi = 2.0 * kPi * i / segments;
            const glm::dvec3 n(std::cos(phi), std::sin(phi), 0.0);
            addVertex(s.mesh, n + glm::dvec3(0.0, 0.0, -1.0 + 2.0 * j / stacks), n);
        }
    addGridTriangles(s.mesh, {segments, stacks + 1, true});
    s.trueNormal = [](const glm::dvec3& p) { return glm::normalize(glm::dvec3(p.x, p.y, 0.0)); };
    return s;
}

Surface cone(int segments) {
    constexpr double height = 2.0, radius = 1.0;
    auto sideNormal = [](double phi) {
        return glm::normalize(glm::dvec3(height * std::cos(phi), height * std::sin(phi), radius));
    };
    Surface s;
    s.name = "cone " + std::to_string(segments);
    for (int j = 0; j < segments; ++j) {
        const double phi = 2.0 * kPi * j / segments;
        addVertex(s.mesh, radius * glm::dvec3(std::cos(phi), std::sin(phi), 0.0), sideNormal(phi));
    }
    // The apex is a crease: one apex vertex per side face, with the side's normal at the face's
    // middle direction (a single apex vertex would need one normal for every direction).
    for (int j = 0; j < segments; ++j)
        addVertex(s.mesh, {0.0, 0.0, height}, sideNormal(2.0 * kPi * (j + 0.5) / segments));
    auto rim = [&](int j) { return static_cast<std::uint32_t>(j % segments); };
    for (int j = 0; j < segments; ++j) {
        s.smoothFaces.push_back(static_cast<std::uint32_t>(s.mesh.triangles.size()));
        s.mesh.triangles.push_back({rim(j), rim(j + 1), static_cast<std::uint32_t>(segments + j)});
    }
    for (int j = 1; j + 1 < segments; ++j) s.mesh.triangles.push_back({rim(0), rim(j + 1), rim(j)});
    s.trueNormal = [sideNormal](const glm::dvec3& p) { return sideNormal(std::atan2(p.y, p.x)); };
    s.creaseAngleDegrees = 60.0f;
    return s;
}

Surface planarLattice(int n) {
    Surface s;
    s.name = "planar lattice " + dims(n, n);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) addVertex(s.mesh, {double(i), double(j), 0.0}, {0.0, 0.0, 1.0});
    addGridTriangles(s.mesh, {n + 1, n + 1, false});
    s.trueNormal = [](const glm::dvec3&) { return glm::dvec3(0.0, 0.0, 1.0); };
    return s;
}

Surface cube(int n) {
    Surface s;
    s.name = "cube " + dims(n, n);
    std::map<std::tuple<int, int, int>, std::uint32_t> welded;  // integer lattice coordinates
    std::vector<glm::dvec3> normalSum;
    for (int axis = 0; axis < 3; ++axis)
        for (int side : {-1, 1}) {
            glm::dvec3 normal(0.0);
            normal[axis] = side;
            // Tangent axes ordered so that (u, v, normal) is right-handed: CCW seen from outside.
            const int ua = (axis + (side > 0 ? 1 : 2)) % 3, va = (axis + (side > 0 ? 2 : 1)) % 3;
            std::vector<std::uint32_t> index((n + 1) * (n + 1));
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i <= n; ++i) {
                    int c[3];
                    c[axis] = side * n;
                    c[ua] = -n + 2 * i;
                    c[va] = -n + 2 * j;
                    auto [it, inserted] =
                        welded.try_emplace({c[0], c[1], c[2]}, static_cast<std::uint32_t>(s.mesh.positions.size()));
                    if (inserted) {
                        s.mesh.positions.emplace_back(glm::dvec3(c[0], c[1], c[2]) / double(n));
                        normalSum.emplace_back(0.0);
                    }
                    normalSum[it->second] += normal;
                    index[j * (n + 1) + i] = it->second;
                }
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const std::uint32_t a = index[j * (n + 1) + i], b = index[j * (n + 1) + i + 1],
                                        c = index[(j + 1) * (n + 1) + i + 1], d = index[(j + 1) * (n + 1) + i];
                    s.mesh.triangles.push_back({a, b, c});
                    s.mesh.triangles.push_back({a, c, d});
                }
        }
    for (const auto& sum : normalSum) s.mesh.normals.emplace_back(glm::normalize(sum));
    s.trueNormal = [](const glm::dvec3& p) {
        const glm::dvec3 a = glm::abs(p);
        const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
        glm::dvec3 n(0.0);
        n[axis] = p[axis] < 0.0 ? -1.0 : 1.0;
        return n;
    };
    s.creaseAngleDegrees = 45.0f;
    return s;
}

}  // namespace bsnormal::suite
