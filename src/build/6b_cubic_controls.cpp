#include "build/6b_cubic_controls.hpp"

#include "build/pn_mid_edge.hpp"
#include "common/indices.hpp"
#include "common/parallel.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

namespace bsnormal::detail {
namespace {

double angleDegrees(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

// Whether angleDegrees(a, b) is certainly below kCubicSpreadDegrees[0], without its atan2: the
// tangent's square below 0.0717, under tan^2(15 degrees) = 7 - 4 sqrt(3) = 0.07180 by a margin far
// above the roundings of the cross product, atan2 and the conversion to degrees.
static_assert(kCubicSpreadDegrees[0] == 15.0);
bool certainlyBelowSpread(const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 cross = glm::cross(a, b);
    const double cosine = glm::dot(a, b);
    return cosine > 0.0 && glm::dot(cross, cross) < 0.0717 * (cosine * cosine);
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// v, scaled down to length `limit` if longer; zero if not finite.
glm::dvec3 limited(const glm::dvec3& v, double limit) {
    if (!finite(v)) return glm::dvec3(0.0);
    const double l = glm::length(v);
    return l > limit ? v * (limit / l) : v;
}

// One face's cubic in double: controls in the order corners 0..2, edge k's controls [3 + 2 k]
// (next to corner k) and [4 + 2 k] (next to corner k + 1), centre [9]; exponents of the weights.
struct Cubic {
    std::array<glm::dvec3, 10> c;
};
struct Exponents {
    int e[3];
};
constexpr Exponents kExponents[10] = {{{3, 0, 0}}, {{0, 3, 0}}, {{0, 0, 3}}, {{2, 1, 0}}, {{1, 2, 0}},
                                      {{0, 2, 1}}, {{0, 1, 2}}, {{1, 0, 2}}, {{2, 0, 1}}, {{1, 1, 1}}};

// The degree-2 Bernstein polynomial of exponents b at weights w: 2! / (b_0! b_1! b_2!) times the
// powers, multiplied in that order; with the factors of 1 left out, which is exact: w_k w_k for
// an exponent 2, (2 w_i) w_j (i < j) for two exponents 1.
constexpr double bernstein2(const int b[3], const double w[3]) {
    for (int k = 0; k < 3; ++k)
        if (b[k] == 2) return w[k] * w[k];
    const int i = b[0] ? 0 : 1, j = b[2] ? 2 : 1;
    return 2.0 * w[i] * w[j];
}

// The derivative of the cubic in weight a (of the 3-variable polynomial) is 3 times the sum over
// the controls with a positive exponent of a of B^2_{e - 1_a}(w) c. A term with a positive power
// of a zero weight is an exact zero and is left out (the correction samples edges, where one or
// two weights are zero): the sum is bit for bit the full one's, for finite controls. The terms
// left, in the controls' order, each with its factor 3 B^2_{e - 1_a}(w): at most 3 on an edge.
struct PartialTerms {
    int count = 0;
    int control[3] = {};
    double factor[3] = {};
};
constexpr PartialTerms partialTerms(const double w[3], int a) {
    PartialTerms out;
    for (int i = 0; i < 10; ++i) {
        if (kExponents[i].e[a] == 0) continue;
        int b[3] = {kExponents[i].e[0], kExponents[i].e[1], kExponents[i].e[2]};
        --b[a];
        if ((b[0] > 0 && w[0] == 0.0) || (b[1] > 0 && w[1] == 0.0) || (b[2] > 0 && w[2] == 0.0)) continue;
        out.control[out.count] = i;
        out.factor[out.count] = 3.0 * bernstein2(b, w);
        ++out.count;
    }
    return out;
}

// The points of an edge the correction samples, t = 0, 1/2, 1 from corner k to corner k + 1:
// exact weights, so the terms of the three partials there are known when compiling
// (kEdgeTerms[k][s][a]), and their factors are the bits a product at run time would give.
constexpr double kEdgeTs[3] = {0.0, 0.5, 1.0};
using EdgeTerms = std::array<std::array<std::array<PartialTerms, 3>, 3>, 3>;
constexpr EdgeTerms kEdgeTerms = [] {
    EdgeTerms table{};
    for (int k = 0; k < 3; ++k)
        for (int s = 0; s < 3; ++s) {
            double w[3] = {0.0, 0.0, 0.0};
            w[k] = 1.0 - kEdgeTs[s];
            w[(k + 1) % 3] = kEdgeTs[s];
            for (int a = 0; a < 3; ++a) table[std::size_t(k)][std::size_t(s)][std::size_t(a)] = partialTerms(w, a);
        }
    return table;
}();

// The partial of the cubic with the terms `terms`.
glm::dvec3 partial(const Cubic& f, const PartialTerms& terms) {
    glm::dvec3 d(0.0);
    for (int t = 0; t < terms.count; ++t) d += terms.factor[t] * f.c[std::size_t(terms.control[t])];
    return d;
}

// The gradients, in a face's plane, of its three weights: what turns a direction into weight rates.
struct WeightGradients {
    glm::dvec3 g[3];
};
// Inlined: the correction's face loop is its hot caller (the cut edges' pass its other).
[[gnu::always_inline]] inline WeightGradients weightGradients(const glm::dvec3 p[3], const glm::dvec3& n) {
    const double twiceArea = glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
    WeightGradients out;
    for (int a = 0; a < 3; ++a) out.g[a] = glm::cross(n, p[(a + 2) % 3] - p[(a + 1) % 3]) / twiceArea;
    return out;
}

// The derivative of the cubic along an in-plane direction at point s of edge k, from the
// weights' rates along it (their gradients' dot products with it).
glm::dvec3 directional(const Cubic& f, const double rate[3], int k, int s) {
    const auto& terms = kEdgeTerms[std::size_t(k)][std::size_t(s)];
    glm::dvec3 d(0.0);
    for (int a = 0; a < 3; ++a) d += rate[a] * partial(f, terms[std::size_t(a)]);
    return d;
}

glm::dvec3 roundedToFloat(const glm::dvec3& v) {
    // Through a volatile: GCC 12.2 at -O2 and -O3 vectorizes glm::dvec3(glm::vec3(v)), and even
    // double(float(v.x)) for x and y, into a plain copy of the doubles, dropping the rounding
    // (seen in its assembly; clang keeps it), so the fit saw other normals than the records keep.
    volatile float r[3] = {float(v.x), float(v.y), float(v.z)};
    return {r[0], r[1], r[2]};
}

// The rule that keeps a joined edge continuous (docs/method.md, section 10, "Joined edges stay
// above both faces"). On an edge the cubic is the edge's curve alone (the centre control and the
// correction do not reach it), read by both faces from the same stored pair; a face whose blend
// points below its plane lifts it (eval/blend.hpp, finishClamped), so a curve below one face's
// plane and not the other's would be lifted by one face only: a gap. Both end normals lie above
// both faces (the fold rule), and a half-space is convex, so scaling the two offsets toward zero
// (toward Phong's chord) by the largest s in [0, 1] that keeps the four Bernstein coefficients of
// the curve's component along each face normal at least kJoinedEdgeMargin plus the int16 rounding
// keeps the curve above both planes: no lift touches the edge. Edges whose curve stays above are
// left alone (bit for bit), as are those with an end normal below the margin (no s helps there).
constexpr double kJoinedEdgeMargin = 1e-4;

template <class Computes, class Normal>
void keepJoinedEdgesAbove(CubicControls& out, const FaceGeometry& geometry, unsigned threads, std::size_t cornerCount,
                          const Computes& computes, const Buffer<std::uint32_t>& joined, const Normal& normal) {
    // The int16 rounding (step 7: units of the largest component / 32767, which scaling only
    // lowers) moves a stored offset by at most half a unit per component: at most sqrt(3) units
    // along a unit normal, with room for the float rounding of the scale.
    const double unit =
        largestComponent(threads, out.edgePairs.size(), [&](std::size_t i) { return out.edgePairs[i]; }) / double(kInt16Max);
    const double floor = kJoinedEdgeMargin + std::sqrt(3.0) * unit;
    forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t c = begin; c < end; ++c) {
            if (!computes(c) || joined[c] == kNone) continue;
            const glm::dvec3 ends[2] = {normal(c), normal(nextCorner(std::uint32_t(c)))};
            glm::dvec3* offsets = &out.edgePairs[2 * std::size_t(out.pairOf[c])];
            double s = 1.0;
            bool endsAbove = true;
            for (const glm::dvec3& ng : {geometry.normal[c / 3], geometry.normal[joined[c] / 3]})
                for (int side = 0; side < 2; ++side) {
                    const double base = glm::dot(ends[side], ng), along = glm::dot(offsets[side], ng);
                    endsAbove = endsAbove && base >= kJoinedEdgeMargin;
                    // s = 0 stores exact zeros: no rounding to allow for there.
                    if (along < 0.0 && base + along < floor) s = std::min(s, std::max(0.0, (base - floor) / -along));
                }
            if (!endsAbove || s >= 1.0) continue;
            offsets[0] *= s;
            offsets[1] *= s;
        }
    });
}

}  // namespace

glm::dvec3 cubicCornerNormal(const Fans& fans, std::size_t corner) {
    return roundedToFloat(fans.normal[fans.fanOfCorner[corner]]);
}

glm::dvec3 cubicCentreControl(const glm::dvec3 n[3], const glm::dvec3 edge[6], double s) {
    // The centroid's Bernstein weights: 1/27 per corner, 3/27 per edge control, 6/27 the centre.
    const glm::dvec3 corners = n[0] + n[1] + n[2];
    const glm::dvec3 edges = edge[0] + edge[1] + edge[2] + edge[3] + edge[4] + edge[5];
    return ((8.0 - 18.0 * s) * corners + (9.0 * s - 3.0) * edges) / 6.0;
}

CubicEdges findCubicEdges(std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry,
                          const EdgeTopology& topology, double creaseAngleRadians, unsigned threads) {
    // Two corners of one fan have its normal; corners of two fans compare their rounded normals.
    auto sameNormal = [&](std::uint32_t c, std::uint32_t d) {
        return fans.fanOfCorner[c] == fans.fanOfCorner[d] || cubicCornerNormal(fans, c) == cubicCornerNormal(fans, d);
    };
    // The other half-edge of a manifold, consistently wound edge; joined: both faces have the same
    // normal at both of its ends (the edges the field is continuous across). Degenerate faces
    // do not count: one on an edge would otherwise cut the join of the two faces that shade.
    CubicEdges out;
    parallelFill(threads, out.joined, 3 * triangles.size(), kNone);
    std::vector<std::vector<std::array<std::uint32_t, 2>>> cut(chunkCount(threads, topology.edgeCount()));
    forEachChunk(threads, topology.edgeCount(), [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (auto e = std::uint32_t(begin); e < end; ++e) {
            std::uint32_t h[2], count = 0;
            for (const std::uint32_t half : topology.halfEdgesOf(e)) {
                if (geometry.degenerate(half / 3)) continue;
                if (count < 2) h[count] = half;
                ++count;
            }
            if (count != 2) continue;
            const std::uint32_t a = h[0], b = h[1];
            if (vertexAt(triangles, a) != vertexAt(triangles, nextCorner(b)) ||
                vertexAt(triangles, nextCorner(a)) != vertexAt(triangles, b))
                continue;
            if (!sameNormal(a, nextCorner(b)) || !sameNormal(nextCorner(a), b)) {
                if (isSmoothEdge(topology, e, triangles, geometry, creaseAngleRadians))
                    cut[chunk].push_back({std::min(a, b), std::max(a, b)});
                continue;
            }
            out.joined[a] = b;
            out.joined[b] = a;
        }
    });
    for (const auto& part : cut) out.cut.insert(out.cut.end(), part.begin(), part.end());
    return out;
}

CubicControls computeCubicControls(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                                   const Fans& fans, const FaceGeometry& geometry, CubicEdges edges,
                                   unsigned threads) {
    const Buffer<std::uint32_t>& joined = edges.joined;
    // The loops whose every item writes its own elements run in parallel, the fit's and the
    // residual's sums per group too (below), and the grouping of the fans. The costliest loops (PN's
    // steps, the fit, the residual, the correction) take blocks in turn (forEachBlock), not
    // halves: a thread that meets more fresh pages, or shares its core, leaves blocks to the other.
    const std::size_t faceCount = triangles.size(), cornerCount = 3 * faceCount;
    auto position = [&](std::size_t corner) { return glm::dvec3(positions[vertexAt(triangles, std::uint32_t(corner))]); };
    // Read from the fans where needed, not copied: a per-corner array would be 72 bytes a face of
    // fresh pages, and on this build's scale their first touch costs more than the lookups.
    auto normal = [&](std::size_t corner) { return cubicCornerNormal(fans, corner); };

    // Groups: one vertex with one normal. A fan is one; fans of a vertex that got the same normal
    // (supplied normals across a crease) share one, so that the fit sees all their edges.
    // Numbered in the order of (vertex, normal's float bits), the order a sort of the fans by
    // that key gives: the fans grouped by vertex (a stable counting sort, in parallel), then each
    // vertex's few fans sorted by their normal's bits, ranges of vertices in parallel, each
    // numbering its groups from the count of the ranges before it (integer sums: the same numbers
    // for any thread count; and no sum depends on a group's number, only on its corners).
    Buffer<std::uint32_t> groupOfFan(fans.count());
    Buffer<glm::dvec3> groupNormal;
    {
        auto bits = [&](std::uint32_t fan) {
            const glm::vec3 n(fans.normal[fan]);
            std::array<std::uint32_t, 3> k{};
            std::memcpy(&k[0], &n.x, 4);
            std::memcpy(&k[1], &n.y, 4);
            std::memcpy(&k[2], &n.z, 4);
            return k;
        };
        const std::size_t vertexCount = positions.size();
        Buffer<std::uint32_t> fanStart;
        Buffer<std::uint32_t> byVertex = groupByKey(
            threads, fans.count(), vertexCount, [&](std::uint32_t fan) { return fans.vertexOfFan[fan]; }, fanStart);
        const std::size_t ranges = chunkCount(threads, vertexCount);
        Buffer<std::uint32_t> before(ranges + 1, 0);
        forEachChunk(threads, vertexCount, [&](std::size_t begin, std::size_t end, std::size_t range) {
            std::uint32_t count = 0;
            for (std::size_t v = begin; v < end; ++v) {
                const auto first = byVertex.begin() + std::ptrdiff_t(fanStart[v]),
                           last = byVertex.begin() + std::ptrdiff_t(fanStart[v + 1]);
                if (last - first > 1)
                    std::sort(first, last, [&](std::uint32_t a, std::uint32_t b) { return bits(a) < bits(b); });
                for (auto i = first; i != last; ++i) count += (i == first || bits(*i) != bits(*(i - 1))) ? 1u : 0u;
            }
            before[range + 1] = count;
        });
        for (std::size_t i = 1; i <= ranges; ++i) before[i] += before[i - 1];
        groupNormal.resize(before[ranges]);
        forEachChunk(threads, vertexCount, [&](std::size_t begin, std::size_t end, std::size_t range) {
            std::uint32_t group = before[range];
            for (std::size_t v = begin; v < end; ++v) {
                const auto first = byVertex.begin() + std::ptrdiff_t(fanStart[v]),
                           last = byVertex.begin() + std::ptrdiff_t(fanStart[v + 1]);
                for (auto i = first; i != last; ++i) {
                    if (i == first || bits(*i) != bits(*(i - 1))) groupNormal[group++] = roundedToFloat(fans.normal[*i]);
                    groupOfFan[*i] = group - 1;
                }
            }
        });
    }
    auto groupOf = [&](std::size_t corner) { return groupOfFan[fans.fanOfCorner[corner]]; };

    // PN's derivative along each half-edge at its start, d = 2 (m - n), m the mid-edge normal:
    // side 0 toward the corner's next, side 1 toward its previous (the fit, the residual and the
    // edge controls all read it; computed once, in parallel). Its array becomes the correction's
    // (9 vectors a face, the steps in the first 6): most of the correction's pages are then ones
    // the steps already touched, and a fresh page's first touch costs more than its filling.
    auto neighbour = [](std::size_t c, int side) {
        return side == 0 ? nextCorner(std::uint32_t(c)) : prevCorner(std::uint32_t(c));
    };
    Buffer<glm::dvec3> pnStep;
    pnStep.reserve(3 * cornerCount);
    pnStep.resize(2 * cornerCount);
    forEachBlock(threads, faceCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) {
            glm::dvec3 p[3], n[3];  // read once for the face's six steps
            for (int k = 0; k < 3; ++k) {
                p[k] = position(3 * f + k);
                n[k] = normal(3 * f + k);
            }
            for (int k = 0; k < 3; ++k)
                for (int side = 0; side < 2; ++side) {
                    const int j = side == 0 ? (k + 1) % 3 : (k + 2) % 3;  // neighbour(3 f + k, side)
                    pnStep[2 * (3 * f + std::size_t(k)) + std::size_t(side)] = 2.0 * (pnMidEdgeNormal(p[k], n[k], p[j], n[j]) - n[k]);
                }
        }
    });

    // The symmetric Jacobian fit (docs/method.md, "The cubic method"): per group, the symmetric
    // map S of its tangent plane that best takes each edge e from the vertex to PN's derivative
    // d = 2 (m - n) along it, weights 1 / (2 |e|^2) (each face gives both its edges at the corner).
    const std::size_t groups = groupNormal.size();
    Buffer<glm::dvec3> t1(groups), t2(groups);
    forEachChunk(threads, groups, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t g = begin; g < end; ++g) {
            const glm::dvec3& n = groupNormal[g];
            const glm::dvec3 helper = std::abs(n.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            t1[g] = glm::normalize(glm::cross(n, helper));
            t2[g] = glm::cross(n, t1[g]);
        }
    });
    // The fit's and the residual's sums per group are order-dependent in floating point: each
    // group adds its corners in increasing order. On one thread that is one loop over the corners;
    // on several the corners are grouped by group first (a stable counting sort keeps each group's
    // increasing) and the groups sum their own in parallel: the same additions in the same order
    // per group, so the same bits.
    const bool grouped = chunkCount(threads, cornerCount) > 1;
    Buffer<std::uint32_t> groupStart, groupCorners;
    if (grouped)
        groupCorners = groupByKey(threads, cornerCount, groups, [&](std::uint32_t c) { return groupOf(c); }, groupStart);
    // Corner c's two rows: the edge e toward its neighbour on `side`, and PN's step d along it;
    // false where the row does not count.
    auto row = [&](std::size_t c, int side, glm::dvec3& e, double& ee) {
        e = position(neighbour(c, side)) - position(c);
        ee = glm::dot(e, e);
        return ee > 0.0 && std::isfinite(0.5 / ee);  // else coincident ends: no direction
    };
    // The normal equations' matrix A is symmetric bit for bit (entries (i, j) and (j, i) add the
    // same products), so only its upper triangle is summed: a third fewer operations and a
    // smaller array per group on one thread.
    struct Sums {
        double a00 = 0.0, a01 = 0.0, a02 = 0.0, a11 = 0.0, a12 = 0.0, a22 = 0.0;
        glm::dvec3 B{0.0};
        double total = 0.0;

        glm::dmat3 A() const { return {a00, a01, a02, a01, a11, a12, a02, a12, a22}; }
    };
    auto addToFit = [&](std::size_t c, std::uint32_t g, Sums& sums) {
        if (geometry.degenerate(c / 3)) return;  // a face with no plane: its edges say nothing of the surface
        for (int side = 0; side < 2; ++side) {
            glm::dvec3 e;
            double ee;
            if (!row(c, side, e, ee)) continue;
            const glm::dvec3& d = pnStep[2 * c + std::size_t(side)];
            const double weight = 0.5 / ee;
            sums.total += weight * ee;
            const double x1 = glm::dot(e, t1[g]), x2 = glm::dot(e, t2[g]);
            const double y1 = glm::dot(d, t1[g]), y2 = glm::dot(d, t2[g]);
            const glm::dvec3 r1(x1, x2, 0.0), r2(0.0, x1, x2);
            // A += weight (r1 r1^T + r2 r2^T), entry by entry as glm's matrices would.
            auto add = [&](double& a, int i, int j) { a += weight * (r1[j] * r1[i] + r2[j] * r2[i]); };
            add(sums.a00, 0, 0);
            add(sums.a01, 0, 1);
            add(sums.a02, 0, 2);
            add(sums.a11, 1, 1);
            add(sums.a12, 1, 2);
            add(sums.a22, 2, 2);
            sums.B += weight * (y1 * r1 + y2 * r2);
        }
    };
    auto solve = [&](std::uint32_t g, const Sums& sums) {
        if (!(sums.total > 1e-9)) return glm::dmat3(0.0);  // no edge: S = 0, the edge controls follow PN alone
        const glm::dvec3 abc = glm::inverse(sums.A() + 1e-9 * glm::dmat3(1.0)) * sums.B;
        if (!finite(abc)) return glm::dmat3(0.0);
        return abc.x * glm::outerProduct(t1[g], t1[g]) +
               abc.y * (glm::outerProduct(t1[g], t2[g]) + glm::outerProduct(t2[g], t1[g])) +
               abc.z * glm::outerProduct(t2[g], t2[g]);
    };
    Buffer<glm::dmat3> jacobian(groups);
    if (grouped) {
        forEachBlock(threads, groups, [&](std::size_t begin, std::size_t end, std::size_t) {
            for (auto g = std::uint32_t(begin); g < end; ++g) {
                Sums sums;
                for (std::uint32_t i = groupStart[g]; i < groupStart[g + 1]; ++i) addToFit(groupCorners[i], g, sums);
                jacobian[g] = solve(g, sums);
            }
        });
    } else {
        Buffer<Sums> sums(groups, Sums{});
        for (std::size_t c = 0; c < cornerCount; ++c) addToFit(c, groupOf(c), sums[groupOf(c)]);
        for (auto g = std::uint32_t(0); g < groups; ++g) jacobian[g] = solve(g, sums[g]);
    }
    Buffer<glm::dvec3>().swap(t1);  // the fit's alone
    Buffer<glm::dvec3>().swap(t2);

    // Each group's fit residual: the root mean square over its edges of |S e - d| / |d|.
    auto rowSquare = [&](std::size_t c, int side) {  // -1: the row does not count
        glm::dvec3 e;
        double ee;
        if (!row(c, side, e, ee)) return -1.0;
        const glm::dvec3& d = pnStep[2 * c + std::size_t(side)];
        const double l = glm::length(d);
        if (!(l > kCubicSmallestStep)) return -1.0;
        const double rho = glm::length(jacobian[groupOf(c)] * e - d) / l;
        return std::isfinite(rho) ? rho * rho : -1.0;
    };
    // Corner c's rows that count, added to its group's sums (in the fit's order: sides 0, 1).
    auto addToResidual = [&](std::size_t c, double& squares, std::uint32_t& rows) {
        if (geometry.degenerate(c / 3)) return;  // as in the fit
        for (int side = 0; side < 2; ++side)
            if (const double square = rowSquare(c, side); square >= 0.0) {
                squares += square;
                ++rows;
            }
    };
    Buffer<double> residual(groups);
    auto rms = [](double squares, std::uint32_t rows) { return rows ? std::sqrt(squares / double(rows)) : 0.0; };
    if (grouped) {
        forEachBlock(threads, groups, [&](std::size_t begin, std::size_t end, std::size_t) {
            for (auto g = std::uint32_t(begin); g < end; ++g) {
                double squares = 0.0;
                std::uint32_t rows = 0;
                for (std::uint32_t i = groupStart[g]; i < groupStart[g + 1]; ++i) addToResidual(groupCorners[i], squares, rows);
                residual[g] = rms(squares, rows);
            }
        });
        Buffer<std::uint32_t>().swap(groupCorners);
        Buffer<std::uint32_t>().swap(groupStart);
    } else {
        Buffer<double> squares(groups, 0.0);
        Buffer<std::uint32_t> rows(groups, 0);
        for (std::size_t c = 0; c < cornerCount; ++c) addToResidual(c, squares[groupOf(c)], rows[groupOf(c)]);
        for (std::size_t g = 0; g < groups; ++g) residual[g] = rms(squares[g], rows[g]);
    }
    // The larger residual of an edge's two ends (the gates' rho, the same from either face).
    auto edgeResidual = [&](std::size_t a, std::size_t b) { return std::max(residual[groupOf(a)], residual[groupOf(b)]); };

    CubicControls out;
    // The edge controls: n + (S e (in n's tangent plane) + d) / 6, half the fit's step and half PN's,
    // then both controls of the edge moved by the same vector, toward PN's midpoint. Computed by
    // the half-edges that are not the higher of a joined edge, numbered in half-edge order.
    struct Step {
        glm::dvec3 pn, tangent;  // PN's step d and the fit's S e in n's tangent plane, both bounded
    };
    auto step = [&](std::size_t from, int side) {
        const glm::dvec3 e = position(neighbour(from, side)) - position(from);
        const glm::dvec3 n = normal(from);
        const glm::dvec3 je = jacobian[groupOf(from)] * e;
        return Step{limited(pnStep[2 * from + std::size_t(side)], kCubicLargestStep),
                    limited(je - glm::dot(je, n) * n, kCubicLargestStep)};
    };
    auto computes = [&](std::size_t c) { return joined[c] == kNone || joined[c] > c; };
    const Buffer<std::uint32_t> pairsBefore = keptBeforeChunks(threads, cornerCount, computes);
    out.edgePairs.resize(2 * std::size_t(pairsBefore.back()));
    out.pairOf.resize(cornerCount);
    out.reversed.resize(cornerCount);
    // Two passes: the half-edges that compute, then those that read the lower half-edge's pair.
    forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        std::uint32_t pair = pairsBefore[chunk];
        for (std::size_t c = begin; c < end; ++c) {
            if (!computes(c)) continue;
            const std::size_t next = nextCorner(std::uint32_t(c));
            const Step a = step(c, 0), b = step(next, 1);  // next's previous is c
            // The shift that makes the sum of the two steps PN's (the edge's midpoint PN's), gated.
            const glm::dvec3 shift = cubicGate(edgeResidual(c, next), kCubicMidpointGate) *
                                     ((a.pn - a.tangent) + (b.pn - b.tangent)) / 12.0;
            out.edgePairs[2 * std::size_t(pair)] = (0.5 * a.tangent + 0.5 * a.pn) / 3.0 + shift;
            out.edgePairs[2 * std::size_t(pair) + 1] = (0.5 * b.tangent + 0.5 * b.pn) / 3.0 + shift;
            out.pairOf[c] = pair++;
            out.reversed[c] = 0;
        }
    });
    forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t c = begin; c < end; ++c) {
            if (computes(c)) continue;
            out.pairOf[c] = out.pairOf[joined[c]];  // the lower half-edge's, the other way round
            out.reversed[c] = 1;
        }
    });
    keepJoinedEdgesAbove(out, geometry, threads, cornerCount, computes, joined, normal);
    out.correction = std::move(pnStep);  // the edge controls were the steps' last reader

    // The centre rule's fade: the largest angle between the face's corner normals.
    out.centre.resize(faceCount);
    forEachChunk(threads, faceCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) {
            const glm::dvec3 n[3] = {normal(3 * f), normal(3 * f + 1), normal(3 * f + 2)};
            // An angle below the fade's start is left out: it changes neither a largest angle at
            // or above the start nor the fade (0) where all are below. Most faces skip the atan2s.
            double spread = 0.0;
            for (int k = 0; k < 3; ++k)
                if (!certainlyBelowSpread(n[k], n[(k + 1) % 3])) spread = std::max(spread, angleDegrees(n[k], n[(k + 1) % 3]));
            out.centre[f] =
                std::clamp((spread - kCubicSpreadDegrees[0]) / (kCubicSpreadDegrees[1] - kCubicSpreadDegrees[0]), 0.0, 1.0);
        }
    });

    // Every face's cubic, for the correction.
    auto cubicOf = [&](std::size_t f) {
        Cubic q;
        glm::dvec3 n[3], edge[6];
        for (int k = 0; k < 3; ++k) {
            n[k] = normal(3 * f + k);
            q.c[std::size_t(k)] = n[k];
        }
        for (int k = 0; k < 3; ++k) {
            edge[2 * k] = n[k] + out.edge(3 * f + std::size_t(k), 0);
            edge[2 * k + 1] = n[(k + 1) % 3] + out.edge(3 * f + std::size_t(k), 1);
        }
        // Edge k's controls in the exponent table's order: (2,1,0) (1,2,0) (0,2,1) (0,1,2) (1,0,2) (2,0,1).
        q.c[3] = edge[0];
        q.c[4] = edge[1];
        q.c[5] = edge[2];
        q.c[6] = edge[3];
        q.c[7] = edge[4];
        q.c[8] = edge[5];
        q.c[9] = cubicCentreControl(n, edge, cubicCentreStep(out.centre[f]));
        return q;
    };

    // The correction (docs/method.md, "The cubic method"): per joined or cut edge, both faces take
    // the average of their two cross derivatives; V = (face height) x (the change face f needs).
    // The kink target: the sum of the two cross derivatives that the ends' fitted maps give for
    // u_f + u_g (the faces fold, so the truth's sum is not zero), gated; per half-edge, its ends'.
    struct Kink {
        double weight;
        glm::dvec3 atStart, atEnd;
    };
    auto kinkAlong = [&](std::size_t c, const glm::dvec3& both) {
        const std::size_t c1 = nextCorner(std::uint32_t(c));
        return Kink{cubicGate(edgeResidual(c, c1), kCubicKinkGate), jacobian[groupOf(c)] * both,
                    jacobian[groupOf(c1)] * both};
    };
    // One side's V at t = 0, 1/2, 1 from the two faces' cross derivatives there, its own first;
    // false when not finite.
    auto side = [&](const Kink& kink, const glm::dvec3 own[3], const glm::dvec3 other[3], double height, glm::dvec3 v[3]) {
        bool ok = true;
        for (int s = 0; s < 3; ++s) {
            const glm::dvec3 target = kink.weight * ((1.0 - kEdgeTs[s]) * kink.atStart + kEdgeTs[s] * kink.atEnd);
            v[s] = height * (0.5 * (own[s] - other[s]) - own[s] + 0.5 * target);
            ok = ok && finite(v[s]);
        }
        return ok;
    };
    // The face's height over its edge k; 0 where there is none.
    auto heightOver = [](const glm::dvec3 p[3], int k) {
        const glm::dvec3 chord = p[(k + 1) % 3] - p[k];
        const double height = glm::length(glm::cross(chord, p[(k + 2) % 3] - p[k])) / glm::length(chord);
        return height > 0.0 && std::isfinite(height) ? height : 0.0;
    };
    // The direction u across half-edge c, in its face's plane (p: that face's corners).
    auto across = [&](std::size_t c, const glm::dvec3 p[3]) {
        const int k = int(c % 3);
        return glm::normalize(glm::cross(geometry.normal[c / 3], p[(k + 1) % 3] - p[k]));
    };
    // Joined or cut edge c (its lower half-edge), cg: its two half-edges' derivatives, where the
    // passes below left them, turned into their V (zero where a side has none). g's derivatives at t
    // along f's direction of the edge are its own at 1 - t (exact for 0, 1/2 and 1): g runs the
    // edge the other way.
    auto finishEdge = [&](std::size_t c, std::size_t cg) {
        const std::size_t f = c / 3, g = cg / 3;
        const int k = int(c % 3), kg = int(cg % 3);
        glm::dvec3* atC = &out.correction[3 * c];
        glm::dvec3* atG = &out.correction[3 * cg];
        const glm::dvec3 df[3] = {atC[0], atC[1], atC[2]}, dg[3] = {atG[2], atG[1], atG[0]};
        std::fill(atC, atC + 3, glm::dvec3(0.0));
        std::fill(atG, atG + 3, glm::dvec3(0.0));
        if (geometry.degenerate(f) || geometry.degenerate(g)) return;
        glm::dvec3 pf[3], pg[3];
        for (int i = 0; i < 3; ++i) {
            pf[i] = position(3 * f + std::size_t(i));
            pg[i] = position(3 * g + std::size_t(i));
        }
        const double heightF = heightOver(pf, k), heightG = heightOver(pg, kg);
        if (heightF == 0.0 && heightG == 0.0) return;
        const glm::dvec3 uf = across(c, pf), ug = across(cg, pg);
        const Kink kinkF = kinkAlong(c, uf + ug);
        glm::dvec3 v[3];
        if (heightF > 0.0 && side(kinkF, df, dg, heightF, v)) std::copy(v, v + 3, atC);
        if (!(heightG > 0.0)) return;
        // g's side, in g's direction. Its ends are f's the other way round, and in the same
        // groups (a joined edge's ends have one normal; a cut edge's never do) unless two fans'
        // normals differ only in the sign of a zero: then its kink is f's reversed, the same bits.
        const bool sameGroups = groupOf(c) == groupOf(nextCorner(std::uint32_t(cg))) &&
                                groupOf(nextCorner(std::uint32_t(c))) == groupOf(cg);
        const Kink kinkG = sameGroups ? Kink{kinkF.weight, kinkF.atEnd, kinkF.atStart} : kinkAlong(cg, ug + uf);
        const glm::dvec3 dgReversed[3] = {dg[2], dg[1], dg[0]}, dfReversed[3] = {df[2], df[1], df[0]};
        if (side(kinkG, dgReversed, dfReversed, heightG, v)) std::copy(v, v + 3, atG);
    };
    // Face F's derivatives across its half-edge c at t = 0, 1/2, 1 along it (p: F's corners).
    auto crossDerivatives = [&](const Cubic& F, const WeightGradients& gradients, const glm::dvec3 p[3], std::size_t c,
                                glm::dvec3 at[3]) {
        const glm::dvec3 u = across(c, p);
        double rate[3];
        for (int a = 0; a < 3; ++a) rate[a] = glm::dot(gradients.g[a], u);
        for (int s = 0; s < 3; ++s) at[s] = directional(F, rate, int(c % 3), s);
    };
    // The correction's array holds, per joined half-edge, first its own face's derivative across
    // it at t = 0, 1/2, 1 along it (each face's cubic made once, not again for each neighbour),
    // then its V; every element is written (no fill), zeros on the other half-edges (the cut
    // edges' pass below overwrites theirs). One pass over the faces, block by block:
    // an edge whose two faces are in one block is finished by the later of them (the other's
    // derivatives still in cache), the others after all blocks. Which edges wait depends on the
    // blocks, but each is computed the same way: the same bits for any thread count.
    out.correction.resize(3 * cornerCount);  // within the steps' capacity
    forEachBlock(threads, faceCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) {
            glm::dvec3* derivatives = &out.correction[9 * f];
            const bool any = joined[3 * f] != kNone || joined[3 * f + 1] != kNone || joined[3 * f + 2] != kNone;
            if (!any || geometry.degenerate(f)) {  // (findCubicEdges joins no degenerate face)
                std::fill(derivatives, derivatives + 9, glm::dvec3(0.0));
            } else {
                glm::dvec3 p[3];
                for (int k = 0; k < 3; ++k) p[k] = position(3 * f + k);
                const Cubic F = cubicOf(f);
                const WeightGradients gradients = weightGradients(p, geometry.normal[f]);
                for (int k = 0; k < 3; ++k) {
                    const std::size_t c = 3 * f + std::size_t(k);
                    glm::dvec3* atC = derivatives + 3 * k;
                    if (joined[c] == kNone) std::fill(atC, atC + 3, glm::dvec3(0.0));
                    else crossDerivatives(F, gradients, p, c, atC);
                }
            }
            for (int k = 0; k < 3; ++k) {
                const std::size_t c = 3 * f + std::size_t(k), cg = joined[c], g = cg / 3;
                if (cg != kNone && g >= begin && (g < f || (g == f && c < cg))) finishEdge(std::min(c, cg), std::max(c, cg));
            }
        }
    });
    forEachBlock(threads, faceCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t c = 3 * begin; c < 3 * end; ++c) {
            const std::size_t cg = joined[c], g = cg / 3;
            if (cg != kNone && c < cg && (g < begin || g >= end)) finishEdge(c, cg);
        }
    });
    // The cut edges (docs/method.md, section 10, "Cut edges"): the same correction, so both faces'
    // cross derivatives meet although their normals differ at an end. Rare: each edge on its own,
    // its two faces' cubics made again, in chunks of 64 edges (each costs thousands of
    // instructions: even a few hundred are spread over the threads).
    constexpr std::size_t kCutEdgeGrain = 64;
    forEachChunk(threads, edges.cut.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t i = begin; i < end; ++i) {
            for (const std::uint32_t c : edges.cut[i]) {
                const std::size_t f = c / 3;
                glm::dvec3 p[3];
                for (int k = 0; k < 3; ++k) p[k] = position(3 * f + k);
                crossDerivatives(cubicOf(f), weightGradients(p, geometry.normal[f]), p, c, &out.correction[3 * std::size_t(c)]);
            }
            finishEdge(edges.cut[i][0], edges.cut[i][1]);
        }
    }, kCutEdgeGrain);
    return out;
}

}  // namespace bsnormal::detail
