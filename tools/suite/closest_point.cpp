#include "closest_point.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <numeric>

namespace bsnormal::suite {

TrianglePoint closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    // The Voronoi regions of the triangle's features, tested in turn (Ericson 2005, 5.1.5): each
    // vertex, each edge, then the face. d1..d6 are the projections of p - a, p - b, p - c on the
    // edge vectors ab and ac.
    const glm::dvec3 ab = b - a, ac = c - a;
    auto result = [&](double wa, double wb, double wc) {
        const glm::dvec3 q = wa * a + wb * b + wc * c;
        const glm::dvec3 d = p - q;
        return TrianglePoint{q, {wa, wb, wc}, glm::dot(d, d)};
    };
    const glm::dvec3 ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return result(1.0, 0.0, 0.0);  // vertex a
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return result(0.0, 1.0, 0.0);  // vertex b
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {  // edge ab
        const double t = d1 / (d1 - d3);
        return result(1.0 - t, t, 0.0);
    }
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return result(0.0, 0.0, 1.0);  // vertex c
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {  // edge ac
        const double t = d2 / (d2 - d6);
        return result(1.0 - t, 0.0, t);
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {  // edge bc
        const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return result(0.0, 1.0 - t, t);
    }
    // Inside the face: va, vb, vc are proportional to the barycentric weights.
    const double sum = va + vb + vc;
    if (!(sum > 0.0)) {
        // A degenerate (collinear) triangle that no region above took: the nearest of its edges.
        TrianglePoint best{};
        best.distanceSquared = std::numeric_limits<double>::infinity();
        const glm::dvec3* corners[3] = {&a, &b, &c};
        for (int e = 0; e < 3; ++e) {
            const glm::dvec3 &s = *corners[e], &t = *corners[(e + 1) % 3];
            const double length2 = glm::dot(t - s, t - s);
            const double u = length2 > 0.0 ? std::clamp(glm::dot(p - s, t - s) / length2, 0.0, 1.0) : 0.0;
            glm::dvec3 w(0.0);
            w[e] = 1.0 - u;
            w[(e + 1) % 3] = u;
            const TrianglePoint q = result(w[0], w[1], w[2]);
            if (q.distanceSquared < best.distanceSquared) best = q;
        }
        return best;
    }
    const double v = vb / sum, w = vc / sum;
    return result(1.0 - v - w, v, w);
}

double segmentDistanceSquared(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 ab = b - a;
    const double length2 = glm::dot(ab, ab);
    const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
    const glm::dvec3 d = p - (a + t * ab);
    return glm::dot(d, d);
}

void BoxTree::Box::add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

void BoxTree::Box::add(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
}

double BoxTree::Box::distanceSquared(const glm::dvec3& p) const {
    const glm::dvec3 d = glm::max(glm::max(lo - p, p - hi), glm::dvec3(0.0));
    return glm::dot(d, d);
}

BoxTree::BoxTree(std::span<const Box> boxes) {
    order_.resize(boxes.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (!boxes.empty()) {
        nodes_.reserve(2 * boxes.size());
        buildNode(boxes, 0, std::uint32_t(boxes.size()));
    }
}

std::uint32_t BoxTree::buildNode(std::span<const Box> boxes, std::uint32_t first, std::uint32_t count) {
    constexpr std::uint32_t kLeaf = 4;
    const std::uint32_t index = std::uint32_t(nodes_.size());
    nodes_.push_back({});
    Box box, centres;
    for (std::uint32_t i = first; i < first + count; ++i) {
        box.add(boxes[order_[i]]);
        centres.add(0.5 * (boxes[order_[i]].lo + boxes[order_[i]].hi));
    }
    nodes_[index].box = box;
    if (count <= kLeaf) {
        nodes_[index].first = first;
        nodes_[index].count = count;
        return index;
    }
    // Median split of the centres along the longest axis of their box.
    const glm::dvec3 extent = centres.hi - centres.lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const std::uint32_t half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](std::uint32_t l, std::uint32_t r) {
                         return boxes[l].lo[axis] + boxes[l].hi[axis] < boxes[r].lo[axis] + boxes[r].hi[axis];
                     });
    const std::uint32_t left = buildNode(boxes, first, half);
    const std::uint32_t right = buildNode(boxes, first + half, count - half);
    nodes_[index].count = 0;
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
}

TriangleTree::TriangleTree(std::vector<glm::dvec3> positions, std::vector<glm::uvec3> triangles)
    : positions_(std::move(positions)), triangles_(std::move(triangles)) {
    std::vector<BoxTree::Box> boxes(triangles_.size());
    for (std::size_t t = 0; t < triangles_.size(); ++t)
        for (int k = 0; k < 3; ++k) boxes[t].add(positions_[triangles_[t][k]]);
    tree_ = BoxTree(boxes);
}

TrianglePoint TriangleTree::at(std::uint32_t t, const glm::dvec3& p) const {
    const glm::uvec3& tri = triangles_[t];
    return closestPointOnTriangle(p, positions_[tri[0]], positions_[tri[1]], positions_[tri[2]]);
}

TriangleTree::Nearest TriangleTree::nearest(const glm::dvec3& p) const {
    Nearest n;
    double best = 0.0;
    n.triangle = tree_.nearest(p, [&](std::uint32_t t) { return at(t, p).distanceSquared; }, best);
    if (n.triangle != UINT32_MAX) n.at = at(n.triangle, p);
    return n;
}

TriangleTree::Nearest TriangleTree::bruteForce(const glm::dvec3& p) const {
    Nearest n;
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
        const TrianglePoint q = at(t, p);
        if (n.triangle == UINT32_MAX || q.distanceSquared < n.at.distanceSquared) n.triangle = t, n.at = q;
    }
    return n;
}

}  // namespace bsnormal::suite
