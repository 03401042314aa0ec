#include "build/6_edge_details.hpp"

#include "build/3_face_geometry.hpp"
#include "common/parallel.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace bsnormal::detail {
namespace {

// A continuation must leave the vertex within this angle of straight on (measured in the plane
// of the fan's faces) and at a spacing within [1/4, 4] of the edge's own length; otherwise that
// end has none (docs/method.md, "Second differences that measure the surface").
constexpr double kMaxTurn = 30.0 * std::numbers::pi / 180.0;
constexpr double kMinSpacingRatio = 0.25;
constexpr double kMaxSpacingRatio = 4.0;
// Below this bend of the positions (radians per edge) the normal part of a second difference is
// kept rather than removed: there the normals, not the positions, carry the curvature.
constexpr double kStraightBend = 1e-3;
// Relative residual of the Jacobian fit at which the midpoint pull reaches full weight.
constexpr double kNoisyResidual = 0.3;

struct Frame {
    glm::dvec3 t1, t2;
};

// Orthonormal tangent basis of a unit normal (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited", JCGT 6(1)).
Frame tangentFrame(const glm::dvec3& n) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    return {{1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x}, {b, sign + n.y * n.y * a, -n.y}};
}

glm::dmat3 tangentProjector(const glm::dvec3& unitNormal) {
    return glm::dmat3(1.0) - glm::outerProduct(unitNormal, unitNormal);
}

// A direction (x, y) of the plane as a number in [0, 4) that grows with its angle from +x,
// counter-clockwise: the "diamond angle", |x| + |y| = 1 walked from (1, 0). Monotonic like the
// angle, so it sorts and searches directions as well, at a division instead of an atan2 (which
// took an eighth of a B-spline build).
double diamondAngle(double x, double y) {
    if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
    return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// 20 bytes: a build holds about three per face. Single precision is enough: the records keep
// the normals in float too.
struct Neighbour {
    std::uint32_t vertex;
    float angle;       // direction in the fan's plane, a diamondAngle; NaN when it has none
    glm::vec3 normal;  // the neighbour's normal as the fan's faces see it
};

// What the stencils need to know about one fan.
struct FanStats {
    Frame frame;          // of the plane of the fan's faces
    glm::dmat3 jacobian;  // tangential normal Jacobian: d n ~= J d P
    double umbilicity;    // 1 where the fitted curvatures are equal (sphere-like), 0 on a cylinder
    double residual;      // share of the normals' variation the Jacobian does not explain
    bool open;            // bounded by a boundary or hard edge
};

// Per fan: its neighbours sorted by angle in the fan's plane, and FanStats.
class FanNeighbourhoods {
public:
    FanNeighbourhoods(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                      const Fans& fans, const FaceGeometry& geometry, unsigned threads,
                      std::shared_ptr<const CornerGroups> grouped)
        : positions_(positions), fans_(fans) {
        const std::size_t fanCount = fans.count();
        // The corners of each fan, increasing: each fan is then prepared on its own, in parallel.
        // Step 5's groups where it split no fan.
        if (!grouped || grouped->start.size() != fanCount + 1)
            grouped = fans.hasCornerGroups() ? fans.byFan : groupCornersByFan(fans, threads);
        const CornerGroups& groups = *grouped;
        const Buffer<std::uint32_t>& cornerStart = groups.start;
        const Buffer<std::uint32_t>& cornersByFan = groups.corners;

        // Each corner of a fan contributes its face's two other corners; straightness is a
        // question about the surface, so it is measured in the plane of the fan's faces (their
        // normals summed in corner order), not in that of a supplied normal, which may be tilted
        // far from it. Pass 1 sorts each fan's raw neighbours in place and counts the distinct
        // ones; pass 2 writes them at their places and fits the fan's statistics.
        struct Raw {
            std::uint32_t vertex, fan;
        };
        Buffer<Raw> raw(2 * fans.fanOfCorner.size());
        Buffer<glm::dvec3> plane(fanCount);  // each fan's own chunk zeroes it first
        start_.resize(fanCount + 1);
        forEachChunk(threads, fanCount, [&](std::size_t begin, std::size_t end, std::size_t) {
            for (std::size_t fan = begin; fan < end; ++fan) {
                const auto first = raw.begin() + 2 * std::ptrdiff_t(cornerStart[fan]);
                auto fill = first;
                plane[fan] = glm::dvec3(0.0);
                for (std::uint32_t i = cornerStart[fan]; i < cornerStart[fan + 1]; ++i) {
                    const std::uint32_t c = cornersByFan[i];
                    plane[fan] += geometry.normal[c / 3];
                    for (std::uint32_t other : {nextCorner(c), prevCorner(c)})
                        *fill++ = {vertexAt(triangles, other), fans.fanOfCorner[other]};
                }
                std::sort(first, fill, [](const Raw& x, const Raw& y) {
                    return x.vertex != y.vertex ? x.vertex < y.vertex : x.fan < y.fan;
                });
                std::uint32_t distinct = 0;
                for (auto it = first; it != fill; ++it) distinct += it == first || it->vertex != (it - 1)->vertex;
                start_[fan + 1] = distinct;
            }
        });
        start_[0] = 0;
        for (std::size_t fan = 0; fan < fanCount; ++fan) start_[fan + 1] += start_[fan];

        neighbours_.resize(start_[fanCount]);
        angularCount_.resize(fanCount);
        stats_.resize(fanCount);
        forEachChunk(threads, fanCount, [&](std::size_t begin, std::size_t end, std::size_t) {
            for (auto fan = std::uint32_t(begin); fan < end; ++fan) {
                auto first = raw.begin() + 2 * std::ptrdiff_t(cornerStart[fan]),
                     last = raw.begin() + 2 * std::ptrdiff_t(cornerStart[fan + 1]);
                bool open = false;
                std::uint32_t out = start_[fan];
                for (auto it = first; it != last;) {
                    // A neighbour seen from one face only lies on the fan's border. One seen through
                    // several fans (a crease ending here) gets the mean of its normals: a linear
                    // combination, like everything else in the stencil.
                    auto runEnd = it;
                    glm::dvec3 sum(0.0);
                    int distinct = 0;
                    for (; runEnd != last && runEnd->vertex == it->vertex; ++runEnd)
                        if (runEnd == it || runEnd->fan != (runEnd - 1)->fan) {
                            sum += fans.normal[runEnd->fan];
                            ++distinct;
                        }
                    open = open || runEnd - it == 1;
                    neighbours_[out++] = {it->vertex, 0.0f, glm::vec3(sum / double(distinct))};
                    it = runEnd;
                }
                const double length = glm::length(plane[fan]);
                stats_[fan].open = open;
                prepareFan(fan, out, length > 1e-9 ? plane[fan] / length : glm::normalize(fans.normal[fan]));
            }
        });
    }

    // The neighbour of the fan's vertex that continues the direction towards `towards` most
    // straightly, if one does within kMaxTurn.
    const Neighbour* continuation(std::uint32_t fan, const glm::dvec3& towards) const {
        const glm::dvec3 p = position(fans_.vertexOfFan[fan]);
        const glm::dvec3 u = towards - p;
        const Frame& frame = stats_[fan].frame;
        // The straight continuation lies opposite `towards`: in direction (x, y) of the plane.
        const double x = -glm::dot(u, frame.t1), y = -glm::dot(u, frame.t2);
        if (!(x * x + y * y > 1e-12 * glm::dot(u, u))) return nullptr;
        const double target = diamondAngle(x, y);

        const Neighbour* first = neighbours_.data() + start_[fan];
        const Neighbour* last = first + angularCount_[fan];
        if (first == last) return nullptr;
        const Neighbour* at = std::lower_bound(first, last, target,
                                               [](const Neighbour& n, double a) { return double(n.angle) < a; });
        // The nearer in angle of the neighbours on either side of the target, within kMaxTurn:
        // compared by the cosine of the turn, which the diamond angle does not give.
        const Neighbour* best = nullptr;
        double bestCos = std::cos(kMaxTurn);
        for (const Neighbour* n : {at == last ? first : at, at == first ? last - 1 : at - 1}) {
            const glm::dvec3 dp = position(n->vertex) - p;
            const double nx = glm::dot(dp, frame.t1), ny = glm::dot(dp, frame.t2);
            const double cosTurn = (nx * x + ny * y) / std::sqrt((nx * nx + ny * ny) * (x * x + y * y));
            if (cosTurn >= bestCos) {
                best = n;
                bestCos = cosTurn;
            }
        }
        return best;
    }

    const FanStats& stats(std::uint32_t fan) const { return stats_[fan]; }
    glm::dvec3 position(std::uint32_t vertex) const { return glm::dvec3(positions_[vertex]); }

private:
    void prepareFan(std::uint32_t fan, std::uint32_t last, const glm::dvec3& plane) {
        FanStats& stats = stats_[fan];
        const std::uint32_t first = start_[fan];
        const glm::dvec3 p = position(fans_.vertexOfFan[fan]);
        const glm::dvec3& n = fans_.normal[fan];
        stats.frame = tangentFrame(plane);

        // Least squares n_m - n ~= J (P_m - P), weights 1/|P_m - P|^2 so that every neighbour
        // counts the same whatever its distance. The ridge (1e-8 of the trace) only decides the
        // directions the neighbours do not span, which it maps to zero. J is then restricted to
        // the tangent plane on both sides: moving along the normal does not turn the normal (the
        // normal field is the gradient of the distance to the surface), and a unit normal only
        // turns tangentially.
        glm::dmat3 moments(0.0), cross(0.0);
        for (std::uint32_t k = first; k < last; ++k) {
            Neighbour& m = neighbours_[k];
            const glm::dvec3 dp = position(m.vertex) - p;
            m.angle = std::nanf("");
            // A neighbour on the vertex itself (only in the fans of degenerate faces) says nothing.
            if (glm::dot(dp, dp) == 0.0) continue;
            const double w = 1.0 / glm::dot(dp, dp);
            moments += w * glm::outerProduct(dp, dp);
            cross += w * glm::outerProduct(glm::dvec3(m.normal) - n, dp);
            const double x = glm::dot(dp, stats.frame.t1), y = glm::dot(dp, stats.frame.t2);
            m.angle = x * x + y * y > 1e-12 * glm::dot(dp, dp) ? float(diamondAngle(x, y)) : std::nanf("");
        }
        const double trace = moments[0][0] + moments[1][1] + moments[2][2];
        const glm::dvec3 unit = glm::normalize(n);
        const glm::dmat3 project = tangentProjector(unit);
        stats.jacobian = trace > 0.0 ? project * (cross * glm::inverse(moments + glm::dmat3(1e-8 * trace))) * project
                                     : glm::dmat3(0.0);

        // Umbilicity 1 - |k1 - k2| / (|k1| + |k2|) of the symmetric part, frame-free:
        // k1 + k2 = trace, (k1 - k2)^2 = 2 |S|^2 - trace^2.
        const glm::dmat3 s = 0.5 * (stats.jacobian + glm::transpose(stats.jacobian));
        double norm2 = 0.0;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) norm2 += s[i][j] * s[i][j];
        const double sum = s[0][0] + s[1][1] + s[2][2];
        const double difference = std::sqrt(std::max(0.0, 2.0 * norm2 - sum * sum));
        const double magnitude = std::max(std::abs(sum), difference);
        stats.umbilicity = magnitude > 0.0 ? 1.0 - difference / magnitude : 1.0;

        double unexplained = 0.0, total = 0.0;
        for (std::uint32_t k = first; k < last; ++k) {
            const glm::dvec3 dp = position(neighbours_[k].vertex) - p;
            if (glm::dot(dp, dp) == 0.0) continue;
            const double w = 1.0 / glm::dot(dp, dp);
            const glm::dvec3 dn = project * (glm::dvec3(neighbours_[k].normal) - n);
            const glm::dvec3 r = dn - stats.jacobian * dp;
            unexplained += w * glm::dot(r, r);
            total += w * glm::dot(dn, dn);
        }
        stats.residual = total > 0.0 ? std::sqrt(unexplained / total) : 0.0;

        auto begin = neighbours_.begin() + first, end = neighbours_.begin() + last;
        auto angular = std::partition(begin, end, [](const Neighbour& m) { return !std::isnan(m.angle); });
        std::sort(begin, angular, [](const Neighbour& a, const Neighbour& b) {
            return a.angle != b.angle ? a.angle < b.angle : a.vertex < b.vertex;
        });
        angularCount_[fan] = static_cast<std::uint32_t>(angular - begin);
    }

    std::span<const glm::vec3> positions_;
    const Fans& fans_;
    Buffer<std::uint32_t> start_;
    Buffer<Neighbour> neighbours_;
    Buffer<std::uint32_t> angularCount_;
    Buffer<FanStats> stats_;
};

// Second difference of the normal at end a of edge a-b, scaled to the edge's own length h:
// D_a ~= h^2 n'' along the edge's line (docs/method.md, "Second differences that measure the
// surface"). The continuation k beyond a
// is moved onto that line with the fan's Jacobian, the difference quotient allows k's spacing to
// differ from h, and the part along n_a, which a sampled circle produces and the final
// normalization already reproduces, is removed where the positions bend.
std::optional<glm::dvec3> secondDifference(const FanNeighbourhoods& hoods, std::uint32_t fanA,
                                           const glm::dvec3& pa, const glm::dvec3& na,
                                           const glm::dvec3& pb, const glm::dvec3& nb) {
    const Neighbour* k = hoods.continuation(fanA, pb);
    if (k == nullptr) return std::nullopt;
    const glm::dvec3 ab = pb - pa;
    const double h = glm::length(ab);
    const glm::dvec3 d = ab / h;
    const glm::dvec3 pk = hoods.position(k->vertex);
    const double sk = -glm::dot(pk - pa, d);  // k's distance behind a along the line
    if (!(sk >= kMinSpacingRatio * h && sk <= kMaxSpacingRatio * h)) return std::nullopt;
    const glm::dvec3 nk = glm::dvec3(k->normal) - hoods.stats(fanA).jacobian * (pk - (pa - sk * d));
    glm::dvec3 D = (2.0 * h * h / (sk + h)) * ((nk - na) / sk + (nb - na) / h);

    const glm::dvec3 unit = glm::normalize(na);
    const double bend = std::abs(glm::dot(unit, pk - 2.0 * pa + pb)) / (0.5 * (sk + h));
    D -= std::min(1.0, bend / kStraightBend) * glm::dot(D, unit) * unit;
    return D;
}

}  // namespace

namespace {

// A half-edge's ends in the canonical direction, from the smaller vertex index to the larger.
struct CanonicalEdge {
    std::uint32_t vi, vj, fi, fj;
    bool forward;  // the half-edge runs from vi to vj
};

CanonicalEdge canonicalEdge(std::uint32_t c, std::span<const glm::uvec3> triangles, const Fans& fans) {
    const std::uint32_t n = nextCorner(c);
    CanonicalEdge e{vertexAt(triangles, c), vertexAt(triangles, n), fans.fanOfCorner[c], fans.fanOfCorner[n], true};
    if (e.vi > e.vj) {
        std::swap(e.vi, e.vj);
        std::swap(e.fi, e.fj);
        e.forward = false;
    }
    return e;
}

// The detail of one half-edge, computed (not copied): its ends in the canonical direction.
EdgeDetail edgeDetail(const FanNeighbourhoods& hoods, const CanonicalEdge& edge, const Fans& fans,
                      bool normalsFromPositions) {
    const auto [vi, vj, fi, fj, forward] = edge;
    const glm::dvec3 pi = hoods.position(vi), pj = hoods.position(vj);
    const glm::dvec3 &ni = fans.normal[fi], &nj = fans.normal[fj];
    std::optional<glm::dvec3> di = secondDifference(hoods, fi, pi, ni, pj, nj);
    std::optional<glm::dvec3> dj = secondDifference(hoods, fj, pj, nj, pi, ni);
    // An end without a continuation borrows the other end's: exact for a quadratic field.
    if (!di && !dj) return EdgeDetail{};
    if (!di) di = dj;
    if (!dj) dj = di;
    glm::dvec3 mid = -(*di + *dj) / 4.0;

    if (normalsFromPositions) {
        // Pull the edge's midpoint normal towards perpendicular to the chord, the condition
        // of curved PN triangles, where estimated normals are least to be trusted: on
        // sphere-like regions (where the condition is exact), where the Jacobian leaves the
        // normals' variation unexplained (estimation noise), and on fans cut open by a
        // boundary or hard edge (one-sided averages): docs/method.md, "The midpoint pull".
        const FanStats &si = hoods.stats(fi), &sj = hoods.stats(fj);
        const double u = 0.5 * (si.umbilicity + sj.umbilicity);
        const double noise = std::min(1.0, 0.5 * (si.residual + sj.residual) / kNoisyResidual);
        const double weight = si.open || sj.open ? 1.0 : std::max(u * u * u * u, noise);
        const glm::dvec3 d = glm::normalize(pj - pi);
        const double along = glm::dot(d, ni + nj) / 2.0 + glm::dot(d, mid) / 4.0;
        mid -= 4.0 * weight * along * d;
    }
    EdgeDetail detail;
    detail.mid = glm::vec3(mid);
    detail.skew = glm::vec3((forward ? 1.0 : -1.0) * (*di - *dj) / 12.0);
    return detail;
}

}  // namespace

Buffer<EdgeDetail> computeEdgeDetails(std::span<const glm::vec3> positions,
                                      std::span<const glm::uvec3> triangles, const Fans& fans,
                                      const FaceGeometry& geometry, std::span<const std::uint32_t> firstHalfEdge,
                                      bool normalsFromPositions, unsigned threads,
                                      std::shared_ptr<const CornerGroups> groups) {
    const FanNeighbourhoods hoods(positions, triangles, fans, geometry, threads, std::move(groups));
    Buffer<EdgeDetail> details(triangles.size() * 3);
    // Both faces of a joined edge must compute bit-identical curves: work in one canonical
    // direction, and copy what the edge's first half-edge computed wherever the two faces store
    // the same vertex normals at both ends, whether or not they are the same fans (two fans can
    // end with one normal: corners the fold rule detaches onto coplanar faces, a supplied normal
    // on both sides of a crease). Comparing fans only left such edges with two curves from two
    // neighbourhoods: gaps of up to a degree. Two parallel passes: the half-edges that compute,
    // then the ones that copy.
    const auto stored = [&](std::uint32_t fan) { return glm::vec3(fans.normal[fan]); };
    const auto copiesFrom = [&](std::uint32_t c) {
        const std::uint32_t h = firstHalfEdge[c];
        if (!(h < c) || geometry.degenerate(h / 3)) return kNone;
        const CanonicalEdge first = canonicalEdge(h, triangles, fans), own = canonicalEdge(c, triangles, fans);
        const bool sameStart = first.fi == own.fi || stored(first.fi) == stored(own.fi);
        const bool sameEnd = first.fj == own.fj || stored(first.fj) == stored(own.fj);
        return sameStart && sameEnd ? h : kNone;
    };
    const auto copy = [&](std::uint32_t c, std::uint32_t h) {
        const bool same = canonicalEdge(h, triangles, fans).forward == canonicalEdge(c, triangles, fans).forward;
        details[c].mid = details[h].mid;
        details[c].skew = same ? details[h].skew : -details[h].skew;
    };
    if (chunkCount(threads, details.size()) == 1) {
        // On one thread, one pass: a half-edge copies from a lower one, already computed.
        for (std::uint32_t c = 0; c < details.size(); ++c) {
            if (geometry.degenerate(c / 3)) {
                details[c] = EdgeDetail{};  // flat fans, no detail
                continue;
            }
            if (const std::uint32_t h = copiesFrom(c); h != kNone) copy(c, h);
            else details[c] = edgeDetail(hoods, canonicalEdge(c, triangles, fans), fans, normalsFromPositions);
        }
        return details;
    }
    forEachChunk(threads, details.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto c = std::uint32_t(begin); c < end; ++c) {
            if (geometry.degenerate(c / 3)) {
                details[c] = EdgeDetail{};  // flat fans, no detail
                continue;
            }
            if (copiesFrom(c) != kNone) continue;
            details[c] = edgeDetail(hoods, canonicalEdge(c, triangles, fans), fans, normalsFromPositions);
        }
    });
    forEachChunk(threads, details.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto c = std::uint32_t(begin); c < end; ++c) {
            if (geometry.degenerate(c / 3)) continue;
            if (const std::uint32_t h = copiesFrom(c); h != kNone) copy(c, h);
        }
    });
    return details;
}

}  // namespace bsnormal::detail
