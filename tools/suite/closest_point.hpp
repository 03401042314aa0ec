#pragma once
// Closest points in double precision, for the real-asset truth (docs/evaluation.md, section 4):
// the exact closest point of a triangle or a segment to a point, and a bounding-volume hierarchy
// (axis-aligned boxes, median splits) that finds the nearest of many primitives.

#include <glm/vec3.hpp>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace bsnormal::suite {

/// The point of triangle (a, b, c) closest to p, with its barycentric weights (of a, b, c; they
/// sum to 1 and are all >= 0) and its squared distance to p.
struct TrianglePoint {
    glm::dvec3 point;
    glm::dvec3 weights;
    double distanceSquared;
};

/// Exact closest point of a non-degenerate triangle, by the Voronoi regions of its vertices,
/// edges and face (C. Ericson, "Real-Time Collision Detection", 2005, section 5.1.5).
TrianglePoint closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

/// Squared distance from p to the segment [a, b] (a point when a == b).
double segmentDistanceSquared(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b);

/// A box hierarchy over primitives given by their bounding boxes. nearest() visits the boxes
/// nearest first and skips every box farther than the best primitive found, so it returns what a
/// loop over all primitives returns; among primitives at the same distance, the lowest index.
class BoxTree {
public:
    struct Box {
        glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
        void add(const glm::dvec3& p);
        void add(const Box& b);
        double distanceSquared(const glm::dvec3& p) const;
    };

    BoxTree() = default;
    explicit BoxTree(std::span<const Box> boxes);

    /// The primitive nearest to p: `distanceSquared(index)` gives a primitive's squared distance
    /// to p. Returns the index (or UINT32_MAX when there is none) and sets `best` to its distance.
    template <class DistanceSquared>
    std::uint32_t nearest(const glm::dvec3& p, DistanceSquared&& distanceSquared, double& best) const;

private:
    struct Node {
        Box box;
        std::uint32_t first, count;  // leaf: primitives order_[first, first + count); inner: count 0
        std::uint32_t left, right;   // inner: children
    };
    std::uint32_t buildNode(std::span<const Box> boxes, std::uint32_t first, std::uint32_t count);

    std::vector<Node> nodes_;
    std::vector<std::uint32_t> order_;
};

/// The nearest point of a triangle mesh (double positions), by a BoxTree over its triangles.
class TriangleTree {
public:
    struct Nearest {
        std::uint32_t triangle = UINT32_MAX;
        TrianglePoint at{};
    };

    TriangleTree(std::vector<glm::dvec3> positions, std::vector<glm::uvec3> triangles);
    Nearest nearest(const glm::dvec3& p) const;
    /// The same answer by a loop over every triangle (for tests).
    Nearest bruteForce(const glm::dvec3& p) const;

    const std::vector<glm::dvec3>& positions() const { return positions_; }
    const std::vector<glm::uvec3>& triangles() const { return triangles_; }

private:
    TrianglePoint at(std::uint32_t t, const glm::dvec3& p) const;

    std::vector<glm::dvec3> positions_;
    std::vector<glm::uvec3> triangles_;
    BoxTree tree_;
};

template <class DistanceSquared>
std::uint32_t BoxTree::nearest(const glm::dvec3& p, DistanceSquared&& distanceSquared, double& best) const {
    best = std::numeric_limits<double>::infinity();
    std::uint32_t bestIndex = UINT32_MAX;
    if (nodes_.empty()) return bestIndex;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (node.box.distanceSquared(p) > best) continue;  // ">": ties are still visited
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                const std::uint32_t index = order_[i];
                const double d = distanceSquared(index);
                if (d < best || (d == best && index < bestIndex)) best = d, bestIndex = index;
            }
            continue;
        }
        // The nearer child is popped first.
        const double dl = nodes_[node.left].box.distanceSquared(p), dr = nodes_[node.right].box.distanceSquared(p);
        if (dl <= dr) stack[top++] = node.right, stack[top++] = node.left;
        else stack[top++] = node.left, stack[top++] = node.right;
    }
    return bestIndex;
}

}  // namespace bsnormal::suite
