// Edge topology and smooth fans on small meshes whose answer is known.

#include "build/4_fans.hpp"
#include "build/3_face_geometry.hpp"
#include "build/2_topology.hpp"

#include <catch2/catch.hpp>

#include <numbers>
#include <set>

using namespace bsnormal::detail;

namespace {

std::vector<std::size_t> halfEdgeCounts(const EdgeTopology& t) {
    std::vector<std::size_t> counts;
    for (std::uint32_t e = 0; e < t.edgeCount(); ++e) counts.push_back(t.halfEdgesOf(e).size());
    return counts;
}

}  // namespace

TEST_CASE("buildEdgeTopology: two triangles share one edge, the other four are boundaries", "[topology]") {
    const std::vector<glm::uvec3> tris = {{0, 1, 2}, {2, 1, 3}};
    const EdgeTopology t = buildEdgeTopology(tris, 4);
    CHECK(t.edgeCount() == 5);
    const auto counts = halfEdgeCounts(t);
    CHECK(std::count(counts.begin(), counts.end(), 2u) == 1);
    CHECK(std::count(counts.begin(), counts.end(), 1u) == 4);
    // Half-edge 1 (1 -> 2 in face 0) and half-edge 3 (2 -> 1 in face 1) share an edge.
    CHECK(t.edgeOfHalfEdge[1] == t.edgeOfHalfEdge[3]);
}

TEST_CASE("buildEdgeTopology: non-manifold edges and degenerate half-edges", "[topology]") {
    const std::vector<glm::uvec3> tris = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {5, 5, 6}};
    const EdgeTopology t = buildEdgeTopology(tris, 7);
    CHECK(t.halfEdgesOf(t.edgeOfHalfEdge[0]).size() == 3);
    CHECK(t.edgeOfHalfEdge[9] == kNone);  // 5 -> 5
    CHECK(t.halfEdgesOf(t.edgeOfHalfEdge[10]).size() == 2);  // 5 -> 6 and 6 -> 5 of the same face
    std::size_t total = 0;
    for (std::uint32_t e = 0; e < t.edgeCount(); ++e) {
        const auto h = t.halfEdgesOf(e);
        CHECK(std::is_sorted(h.begin(), h.end()));
        total += h.size();
    }
    CHECK(total == 11);
}

TEST_CASE("findFans: a crease splits the corners around a vertex into two fans", "[topology]") {
    // A roof: two triangles meeting at a 90 degree ridge along 1-2.
    const std::vector<glm::vec3> p = {{0, -1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 0}};
    const std::vector<glm::uvec3> tris = {{0, 2, 1}, {1, 2, 3}};
    const EdgeTopology t = buildEdgeTopology(tris, 4);
    const FaceGeometry g = computeFaceGeometry(p, tris);
    const Fans smooth = findFans(tris, t, g, std::numbers::pi);
    CHECK(smooth.count() == 4);  // 1 and 2 shared across the ridge
    const Fans creased = findFans(tris, t, g, 45.0 * std::numbers::pi / 180.0);
    CHECK(creased.count() == 6);
    CHECK(creased.fanOfCorner[1] != creased.fanOfCorner[4]);  // vertex 2 in each face
}

TEST_CASE("findFans: inconsistent winding is a hard edge", "[topology]") {
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    const std::vector<glm::uvec3> tris = {{0, 1, 2}, {1, 2, 3}};  // both run 1 -> 2
    const EdgeTopology t = buildEdgeTopology(tris, 4);
    const FaceGeometry g = computeFaceGeometry(p, tris);
    CHECK(findFans(tris, t, g, std::numbers::pi).count() == 6);
}
