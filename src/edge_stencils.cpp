#include "edge_stencils.hpp"

#include "face_geometry.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace bsnormal::detail {
namespace {

// A continuation must leave the vertex within this angle of straight on (measured in the
// vertex's tangent plane) and at a spacing within [1/4, 4] of the edge's own length; otherwise
// the end has none and borrows the other end's second difference.
constexpr double kMaxTurn = 30.0 * std::numbers::pi / 180.0;
constexpr double kMinSpacingRatio = 0.25;
constexpr double kMaxSpacingRatio = 4.0;

struct Frame {
    glm::dvec3 t1, t2;
};

// Orthonormal tangent basis of a unit normal, continuous except at n.z = 0 sign changes
// (Duff et al. 2017, "Building an Orthonormal Basis, Revisited", JCGT 6(1)).
Frame tangentFrame(const glm::dvec3& n) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    return {{1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x}, {b, sign + n.y * n.y * a, -n.y}};
}

struct Neighbour {
    std::uint32_t vertex;
    double angle;       // direction in the fan's tangent frame, in [-pi, pi]; NaN when undefined
    glm::dvec3 normal;  // the neighbour's normal as the fan's faces see it
};

// Per fan: its neighbours, sorted by tangent-plane angle, and the least-squares Jacobian of the
// normal with respect to position over them.
class FanNeighbourhoods {
public:
    FanNeighbourhoods(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                      const Fans& fans, const FaceGeometry& geometry)
        : positions_(positions), fans_(fans) {
        const std::size_t fanCount = fans.count();
        // Straightness is a question about the surface, so it is measured in the plane of the
        // fan's faces (their normals summed), not in that of a supplied vertex normal, which may
        // be tilted far from the geometry.
        std::vector<glm::dvec3> planeNormal(fanCount, glm::dvec3(0.0));
        for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c)
            planeNormal[fans.fanOfCorner[c]] += geometry.normal[c / 3];
        start_.assign(fanCount + 1, 0);
        for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c) start_[fans.fanOfCorner[c] + 1] += 2;
        for (std::size_t f = 0; f < fanCount; ++f) start_[f + 1] += start_[f];

        struct Raw {
            std::uint32_t vertex, fan;
        };
        std::vector<Raw> raw(start_[fanCount]);
        {
            std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
            for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c) {
                const std::uint32_t fan = fans.fanOfCorner[c];
                for (std::uint32_t other : {nextCorner(c), prevCorner(c)})
                    raw[fill[fan]++] = {triangles[other / 3][other % 3], fans.fanOfCorner[other]};
            }
        }

        neighbours_.reserve(raw.size() / 2 + fanCount);
        angularCount_.resize(fanCount);
        jacobian_.resize(fanCount);
        frame_.resize(fanCount);
        std::vector<std::uint32_t> compactStart(fanCount + 1, 0);
        for (std::uint32_t fan = 0; fan < fanCount; ++fan) {
            compactStart[fan] = static_cast<std::uint32_t>(neighbours_.size());
            auto first = raw.begin() + start_[fan], last = raw.begin() + start_[fan + 1];
            std::sort(first, last, [](const Raw& a, const Raw& b) {
                return a.vertex != b.vertex ? a.vertex < b.vertex : a.fan < b.fan;
            });
            for (auto it = first; it != last;) {
                // A vertex seen through several fans (a crease that ends here) gets the mean of
                // its normals: a linear combination, like everything else in the stencil.
                auto runEnd = it;
                glm::dvec3 sum(0.0);
                int distinct = 0;
                for (; runEnd != last && runEnd->vertex == it->vertex; ++runEnd)
                    if (runEnd == it || runEnd->fan != (runEnd - 1)->fan) {
                        sum += fans.normal[runEnd->fan];
                        ++distinct;
                    }
                neighbours_.push_back({it->vertex, 0.0, sum / double(distinct)});
                it = runEnd;
            }
            const double length = glm::length(planeNormal[fan]);
            prepareFan(fan, compactStart[fan], static_cast<std::uint32_t>(neighbours_.size()),
                       length > 1e-9 ? planeNormal[fan] / length : glm::normalize(fans.normal[fan]));
        }
        compactStart[fanCount] = static_cast<std::uint32_t>(neighbours_.size());
        start_ = std::move(compactStart);
    }

    // The neighbour of the fan's vertex that continues the direction towards `towards` most
    // straightly, if one does within kMaxTurn.
    const Neighbour* continuation(std::uint32_t fan, const glm::dvec3& towards) const {
        const glm::dvec3 p = position(fans_.vertexOfFan[fan]);
        const glm::dvec3 u = towards - p;
        const double x = glm::dot(u, frame_[fan].t1), y = glm::dot(u, frame_[fan].t2);
        if (!(x * x + y * y > 1e-12 * glm::dot(u, u))) return nullptr;
        double target = std::atan2(y, x) + std::numbers::pi;
        if (target > std::numbers::pi) target -= 2.0 * std::numbers::pi;

        const Neighbour* first = neighbours_.data() + start_[fan];
        const Neighbour* last = first + angularCount_[fan];
        if (first == last) return nullptr;
        const Neighbour* at = std::lower_bound(first, last, target,
                                               [](const Neighbour& n, double a) { return n.angle < a; });
        const Neighbour* candidates[2] = {at == last ? first : at, at == first ? last - 1 : at - 1};
        const Neighbour* best = nullptr;
        double bestTurn = kMaxTurn;
        for (const Neighbour* n : candidates) {
            double turn = std::abs(n->angle - target);
            turn = std::min(turn, 2.0 * std::numbers::pi - turn);
            if (turn <= bestTurn) {
                best = n;
                bestTurn = turn;
            }
        }
        return best;
    }

    const glm::dmat3& jacobian(std::uint32_t fan) const { return jacobian_[fan]; }
    glm::dvec3 position(std::uint32_t vertex) const { return glm::dvec3(positions_[vertex]); }

private:
    void prepareFan(std::uint32_t fan, std::uint32_t first, std::uint32_t last, const glm::dvec3& plane) {
        const glm::dvec3 p = position(fans_.vertexOfFan[fan]);
        const glm::dvec3& n = fans_.normal[fan];
        frame_[fan] = tangentFrame(plane);

        // Least squares n_m - n ~= J (P_m - P), weights 1/|P_m - P|^2 so that every neighbour
        // counts the same whatever its distance. The ridge (1e-8 of the trace) only decides the
        // directions the neighbours do not span, which it maps to zero: on a flat fan, J keeps
        // nothing along the normal.
        glm::dmat3 moments(0.0), cross(0.0);
        for (std::uint32_t k = first; k < last; ++k) {
            Neighbour& m = neighbours_[k];
            const glm::dvec3 dp = position(m.vertex) - p;
            const double w = 1.0 / glm::dot(dp, dp);
            moments += w * glm::outerProduct(dp, dp);
            cross += w * glm::outerProduct(m.normal - n, dp);
            const double x = glm::dot(dp, frame_[fan].t1), y = glm::dot(dp, frame_[fan].t2);
            m.angle = x * x + y * y > 1e-12 * glm::dot(dp, dp) ? std::atan2(y, x) : std::nan("");
        }
        const double trace = moments[0][0] + moments[1][1] + moments[2][2];
        jacobian_[fan] = trace > 0.0 ? cross * glm::inverse(moments + glm::dmat3(1e-8 * trace))
                                     : glm::dmat3(0.0);

        auto begin = neighbours_.begin() + first, end = neighbours_.begin() + last;
        auto angular = std::partition(begin, end, [](const Neighbour& m) { return !std::isnan(m.angle); });
        std::sort(begin, angular, [](const Neighbour& a, const Neighbour& b) {
            return a.angle != b.angle ? a.angle < b.angle : a.vertex < b.vertex;
        });
        angularCount_[fan] = static_cast<std::uint32_t>(angular - begin);
    }

    std::span<const glm::vec3> positions_;
    const Fans& fans_;
    std::vector<std::uint32_t> start_;
    std::vector<Neighbour> neighbours_;
    std::vector<std::uint32_t> angularCount_;
    std::vector<glm::dmat3> jacobian_;
    std::vector<Frame> frame_;
};

// Second difference of the normal at end a of edge a-b, scaled to the edge's own length h:
// D_a ~= h^2 n''. The continuation k beyond a is first moved onto the edge's line with the fan's
// Jacobian, so that its offset from the line is not mistaken for curvature, and the difference
// quotient allows k's spacing to differ from h (docs/method.md, section 4).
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
    const glm::dvec3 nk = k->normal - hoods.jacobian(fanA) * (pk - (pa - sk * d));
    return (2.0 * h * h / (sk + h)) * ((nk - na) / sk + (nb - na) / h);
}

}  // namespace

std::vector<EdgeDetail> computeEdgeDetails(std::span<const glm::vec3> positions,
                                           std::span<const glm::uvec3> triangles, const Fans& fans,
                                           const FaceGeometry& geometry) {
    const FanNeighbourhoods hoods(positions, triangles, fans, geometry);
    std::vector<EdgeDetail> details(triangles.size() * 3);
    for (std::uint32_t c = 0; c < details.size(); ++c) {
        if (geometry.degenerate(c / 3)) continue;  // its corners are flat fans: no detail
        const std::uint32_t n = nextCorner(c);
        std::uint32_t vi = triangles[c / 3][c % 3], vj = triangles[n / 3][n % 3];
        std::uint32_t fi = fans.fanOfCorner[c], fj = fans.fanOfCorner[n];
        // Both faces of a smooth edge must compute bit-identical curves: work in one canonical
        // direction, from the smaller vertex index to the larger.
        const bool forward = vi < vj;
        if (!forward) {
            std::swap(vi, vj);
            std::swap(fi, fj);
        }
        const glm::dvec3 pi = hoods.position(vi), pj = hoods.position(vj);
        const glm::dvec3 &ni = fans.normal[fi], &nj = fans.normal[fj];
        std::optional<glm::dvec3> di = secondDifference(hoods, fi, pi, ni, pj, nj);
        std::optional<glm::dvec3> dj = secondDifference(hoods, fj, pj, nj, pi, ni);
        // An end without a continuation borrows the other end's: exact for a quadratic field.
        if (!di && !dj) continue;
        if (!di) di = dj;
        if (!dj) dj = di;
        details[c].mid = -(*di + *dj) / 4.0;
        details[c].skew = (forward ? 1.0 : -1.0) * (*di - *dj) / 12.0;
    }
    return details;
}

}  // namespace bsnormal::detail
