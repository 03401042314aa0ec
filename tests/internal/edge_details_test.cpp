// The B-spline edge detail on its own, on unnormalized fields: what it reproduces exactly and
// where it vanishes. Computed in double, stored in float: "exact" here means to float precision.

#include "build/4_fans.hpp"
#include "build/6_edge_details.hpp"
#include "build/3_face_geometry.hpp"
#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"
#include "build/2_topology.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <functional>
#include <numbers>
#include <random>

using namespace bsnormal;
using namespace bsnormal::detail;

namespace {

// The pipeline up to the edge details, with each fan's normal set by `field` at its vertex
// (unnormalized: the stencils are linear in the normals).
struct Prepared {
    Mesh mesh;
    Fans fans;
    Buffer<EdgeDetail> details;

    // The unnormalized field at barycentric (b, c) of face f.
    glm::dvec3 evaluate(std::uint32_t f, double b, double c) const {
        const double w[3] = {1.0 - b - c, b, c};
        glm::dvec3 n(0.0);
        for (int k = 0; k < 3; ++k) {
            n += w[k] * fans.normal[fans.fanOfCorner[3 * f + k]];
            const double ws = w[k], we = w[(k + 1) % 3];
            const EdgeDetail& d = details[3 * f + k];
            n += ws * we * (glm::dvec3(d.mid) + (we - ws) * glm::dvec3(d.skew));
        }
        return n;
    }
    glm::dvec3 point(std::uint32_t f, double b, double c) const {
        const auto& t = mesh.triangles[f];
        return (1.0 - b - c) * glm::dvec3(mesh.positions[t[0]]) + b * glm::dvec3(mesh.positions[t[1]]) +
               c * glm::dvec3(mesh.positions[t[2]]);
    }
};

Prepared prepare(Mesh mesh, const std::function<glm::dvec3(const glm::dvec3&)>& field) {
    Prepared p{std::move(mesh), {}, {}};
    const EdgeTopology topology = buildEdgeTopology(p.mesh.triangles, p.mesh.positions.size());
    const FaceGeometry geometry = computeFaceGeometry(p.mesh.positions, p.mesh.triangles);
    p.fans = findFans(p.mesh.triangles, topology, geometry, std::numbers::pi);
    p.fans.normal.resize(p.fans.count());
    for (std::size_t fan = 0; fan < p.fans.count(); ++fan)
        p.fans.normal[fan] = field(glm::dvec3(p.mesh.positions[p.fans.vertexOfFan[fan]]));
    p.details = computeEdgeDetails(p.mesh.positions, p.mesh.triangles, p.fans, geometry, firstHalfEdgeOfEdges(topology), false);
    return p;
}

// The lattice's diagonals run (i, j) -> (i + 1, j + 1); the two corner squares at (n, 0) and
// (0, n) have a diagonal with no straight continuation at either end, which therefore gets no
// detail (docs/method.md, section 4).
bool inCornerSquareWithoutContinuation(const Mesh& lattice, std::uint32_t f, int n) {
    bool lowerRight = true, upperLeft = true;
    for (int k = 0; k < 3; ++k) {
        const glm::vec3 q = lattice.positions[lattice.triangles[f][k]];
        lowerRight = lowerRight && q.x >= float(n - 1) && q.y <= 1.0f;
        upperLeft = upperLeft && q.x <= 1.0f && q.y >= float(n - 1);
    }
    return lowerRight || upperLeft;
}

}  // namespace

TEST_CASE("Edge detail: any quadratic field on a regular planar lattice is reproduced exactly", "[stencils]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
    glm::dvec3 c[6];
    for (auto& v : c) v = {coefficient(rng), coefficient(rng), coefficient(rng)};
    c[0].z += 3.0;  // mostly +z, as a normal field would be
    auto q = [&](const glm::dvec3& p) {
        const double x = p.x / 8.0, y = p.y / 8.0;
        return c[0] + x * c[1] + y * c[2] + x * x * c[3] + x * y * c[4] + y * y * c[5];
    };
    const Prepared p = prepare(suite::planarLattice(8).mesh, q);
    double worst = 0.0;
    for (std::uint32_t f = 0; f < p.mesh.triangles.size(); ++f) {
        if (inCornerSquareWithoutContinuation(p.mesh, f, 8)) continue;
        for (double b = 0.0; b <= 1.0; b += 0.125)
            for (double cc = 0.0; b + cc <= 1.0; cc += 0.125) {
                const glm::dvec3 expected = q(p.point(f, b, cc));
                worst = std::max(worst, glm::length(p.evaluate(f, b, cc) - expected) / glm::length(expected));
            }
    }
    CHECK(worst <= 1e-6);
}

TEST_CASE("Edge detail: a cubic field is reproduced exactly along every edge", "[stencils]") {
    // A cubic in x and y: along any straight line it is a cubic in the line's parameter.
    auto f = [](const glm::dvec3& p) {
        const double x = p.x / 6.0, y = p.y / 6.0;
        return glm::dvec3(x * x * x - 0.5 * x + 0.4 * x * y * y, 0.3 * x * x - 0.7 * y * y * y + 0.2 * x * x * y,
                          1.0 + 0.1 * x * y);
    };
    const Prepared p = prepare(suite::planarLattice(6).mesh, f);
    double worst = 0.0;
    std::size_t edges = 0;
    for (std::uint32_t face = 0; face < p.mesh.triangles.size(); ++face) {
        // A cubic's second difference changes along the line, so only edges with a continuation
        // at both ends are exact: those of faces inside the lattice's outer ring.
        bool inner = true;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 q = p.mesh.positions[p.mesh.triangles[face][k]];
            inner = inner && q.x >= 1.0f && q.x <= 5.0f && q.y >= 1.0f && q.y <= 5.0f;
        }
        if (!inner) continue;
        // All three edges: 0 -> 1 at (t, 0), 1 -> 2 at (1 - t, t), 2 -> 0 at (0, 1 - t), which on
        // this lattice run horizontally, vertically and diagonally.
        for (double t = 0.0; t <= 1.0; t += 0.125) {
            const double at[3][2] = {{t, 0.0}, {1.0 - t, t}, {0.0, 1.0 - t}};
            for (const auto& bc : at)
                worst = std::max(worst, glm::length(p.evaluate(face, bc[0], bc[1]) - f(p.point(face, bc[0], bc[1]))));
        }
        edges += 3;
    }
    REQUIRE(edges >= 48);
    CHECK(worst <= 1e-6);  // the details are stored in float (docs/method.md, property 4)
}

TEST_CASE("Edge detail: vanishes on spheres and cylinders with exact normals", "[stencils]") {
    for (const auto& surface : {suite::uvSphere(32, 16), suite::icosphere(2), suite::cylinder(24, 8)}) {
        INFO(surface.name);
        const Prepared p = prepare(surface.mesh, surface.trueNormal);
        double largest = 0.0;
        for (const EdgeDetail& d : p.details)
            largest = std::max({largest, double(glm::length(d.mid)), double(glm::length(d.skew))});
        CHECK(largest <= 1e-6);
    }
}

TEST_CASE("Edge detail: the two faces of an edge store bit-identical curves", "[stencils]") {
    const suite::Surface torus = suite::torus(24, 8);
    const Prepared p = prepare(torus.mesh, torus.trueNormal);
    std::size_t differing = 0;
    for (const auto& e : suite::sharedEdges(p.mesh)) {
        // Corner index of each side's half-edge, and whether it runs the edge from `from` to `to`.
        const bool forward0 = e.to[0] == (e.from[0] + 1) % 3, forward1 = e.to[1] == (e.from[1] + 1) % 3;
        const EdgeDetail& d0 = p.details[3 * e.face[0] + (forward0 ? e.from[0] : e.to[0])];
        const EdgeDetail& d1 = p.details[3 * e.face[1] + (forward1 ? e.from[1] : e.to[1])];
        const float sign = forward0 == forward1 ? 1.0f : -1.0f;
        if (d0.mid != d1.mid || d0.skew != sign * d1.skew) ++differing;
    }
    double largestMid = 0.0;
    for (const EdgeDetail& d : p.details) largestMid = std::max(largestMid, double(glm::length(d.mid)));
    CHECK(differing == 0);
    CHECK(largestMid > 1e-3);  // and the detail is not trivially zero on a torus
}

TEST_CASE("Edge detail: computed once per edge, it is what each face would compute for itself", "[stencils]") {
    // With creases (the cone's rim at 60 degrees) the two sides of a hard edge have different
    // fans and compute their own details, unless both faces store the same normals at both ends
    // (here where the perturbation below repeats, every 35 fans): joined, they take the first
    // half-edge's. Smooth edges are shared. Each must equal a detail computed independently per
    // half-edge, bit for bit: its own, or the first half-edge's with the skew for its direction.
    for (const auto& [surface, creaseDegrees] : {std::pair{suite::cone(32), 60.0}, std::pair{suite::torus(24, 8), 180.0}}) {
        INFO(surface.name);
        const EdgeTopology topology = buildEdgeTopology(surface.mesh.triangles, surface.mesh.positions.size());
        FaceGeometry geometry = computeFaceGeometry(surface.mesh.positions, surface.mesh.triangles);
        Fans fans = findFans(surface.mesh.triangles, topology, geometry, creaseDegrees * std::numbers::pi / 180.0);
        fans.normal.resize(fans.count());
        for (std::size_t fan = 0; fan < fans.count(); ++fan)
            fans.normal[fan] = surface.trueNormal(glm::dvec3(surface.mesh.positions[fans.vertexOfFan[fan]])) +
                               glm::dvec3(0.01 * double(fan % 7), 0.0, -0.01 * double(fan % 5));  // not exact
        const Buffer<std::uint32_t> first = firstHalfEdgeOfEdges(topology);
        const std::vector<std::uint32_t> none(first.size(), kNone);
        const auto shared = computeEdgeDetails(surface.mesh.positions, surface.mesh.triangles, fans, geometry, first, true);
        const auto alone = computeEdgeDetails(surface.mesh.positions, surface.mesh.triangles, fans, geometry, none, true);
        const auto stored = [&](std::uint32_t corner) { return glm::vec3(fans.normal[fans.fanOfCorner[corner]]); };
        std::size_t differing = 0, copied = 0, joinedAcrossFans = 0;
        for (std::uint32_t c = 0; c < shared.size(); ++c) {
            const std::uint32_t h = first[c];
            bool joined = false, same = true;
            if (h < c) {
                same = vertexAt(surface.mesh.triangles, h) == vertexAt(surface.mesh.triangles, c);
                const std::uint32_t hStart = same ? h : nextCorner(h), hEnd = same ? nextCorner(h) : h;
                joined = stored(c) == stored(hStart) && stored(nextCorner(c)) == stored(hEnd);
                joinedAcrossFans += joined && (fans.fanOfCorner[c] != fans.fanOfCorner[hStart] ||
                                               fans.fanOfCorner[nextCorner(c)] != fans.fanOfCorner[hEnd]);
            }
            const EdgeDetail expected = joined ? EdgeDetail{alone[h].mid, same ? alone[h].skew : -alone[h].skew} : alone[c];
            differing += shared[c].mid != expected.mid || shared[c].skew != expected.skew;
            copied += joined;
        }
        CHECK(differing == 0);
        CHECK(copied > 0);
        if (creaseDegrees < 180.0) CHECK(joinedAcrossFans > 0);  // the case the rule is for is present
    }
}
