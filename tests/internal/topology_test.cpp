// Edge topology and smooth fans on small meshes whose answer is known.

#include "build/4_fans.hpp"
#include "build/3_face_geometry.hpp"
#include "build/2_topology.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <vector>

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

namespace {

// The edge table by definition: edges in increasing (smaller end, larger end), each with its
// half-edges in increasing order; half-edges whose ends are one vertex in none.
void checkAgainstDefinition(const std::vector<glm::uvec3>& tris, const EdgeTopology& t) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edges;
    for (std::uint32_t h = 0; h < 3 * tris.size(); ++h) {
        const std::uint32_t a = vertexAt(tris, h), b = vertexAt(tris, nextCorner(h));
        if (a != b) edges[{std::min(a, b), std::max(a, b)}].push_back(h);
    }
    std::vector<std::uint32_t> edgeOfHalfEdge(3 * tris.size(), kNone), first, halfEdges;
    for (const auto& [ends, of] : edges) {
        first.push_back(std::uint32_t(halfEdges.size()));
        for (std::uint32_t h : of) edgeOfHalfEdge[h] = std::uint32_t(first.size() - 1);
        halfEdges.insert(halfEdges.end(), of.begin(), of.end());
    }
    first.push_back(std::uint32_t(halfEdges.size()));
    CHECK(std::vector<std::uint32_t>(t.first.begin(), t.first.end()) == first);
    CHECK(std::vector<std::uint32_t>(t.halfEdges.begin(), t.halfEdges.end()) == halfEdges);
    CHECK(std::vector<std::uint32_t>(t.edgeOfHalfEdge.begin(), t.edgeOfHalfEdge.end()) == edgeOfHalfEdge);
}

}  // namespace

TEST_CASE("buildEdgeTopology: a hub vertex of 300 faces, repeated faces and degenerate half-edges give the edges by definition", "[topology]") {
    // Vertex 0 is the smaller end of 600 half-edges (the sort of a hub's group), vertex 1000 the
    // larger end of 300; faces repeat (non-manifold edges) and some repeat a vertex.
    std::vector<glm::uvec3> tris;
    for (std::uint32_t i = 0; i < 300; ++i) tris.push_back({0, 1 + (i * 7) % 300, 1 + (i * 7 + 1) % 300});
    for (std::uint32_t i = 0; i < 300; ++i) tris.push_back({1 + (i * 11) % 300, 1000, 1 + (i * 11 + 5) % 300});
    for (std::uint32_t i = 0; i < 40; ++i) tris.push_back(tris[(i * 37) % tris.size()]);
    for (std::uint32_t i = 0; i < 20; ++i) tris.push_back({500 + i, 500 + i, 0});
    checkAgainstDefinition(tris, buildEdgeTopology(tris, 1001));
}

TEST_CASE("buildEdgeTopology: any thread count gives the edges by definition on a random soup of 30000 vertices", "[topology]") {
    // Enough vertices for several ranges of groups; random triangles give groups of every size.
    std::vector<glm::uvec3> tris;
    std::uint32_t x = 12345;
    const auto next = [&] { return (x = x * 1664525u + 1013904223u) >> 8; };
    for (int i = 0; i < 40000; ++i) {
        const std::uint32_t a = next() % 30000, b = i % 50 == 0 ? a : next() % 30000, c = next() % 30000;
        tris.push_back({a, b, i % 3 == 0 ? c % 64 : c});  // vertices below 64 are hubs
    }
    for (unsigned threads : {1u, 2u, 3u, 8u}) {
        INFO("threads " << threads);
        checkAgainstDefinition(tris, buildEdgeTopology(tris, 30000, threads));
    }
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

namespace {

// An 80 x 80 grid of quads (two triangles each) over z = height(x, y), with what the fans must
// survive: its boundary, a face wound the other way, and a face repeated (three faces on each of
// its edges, non-manifold). 12.8K faces: several chunks for 3 threads.
struct Grid {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
};

template <class Height>
Grid grid(Height height) {
    constexpr std::uint32_t n = 80;
    Grid g;
    for (std::uint32_t j = 0; j <= n; ++j)
        for (std::uint32_t i = 0; i <= n; ++i) {
            const float x = float(i) / n - 0.5f, y = float(j) / n - 0.5f;
            g.positions.emplace_back(x, y, height(x, y));
        }
    for (std::uint32_t j = 0; j < n; ++j)
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            g.triangles.push_back({a, b, d});
            g.triangles.push_back({a, d, c});
        }
    std::swap(g.triangles[3001][1], g.triangles[3001][2]);
    g.triangles.push_back(g.triangles[7000]);
    return g;
}

bool sameFans(const Fans& a, const Fans& b) { return a.fanOfCorner == b.fanOfCorner && a.vertexOfFan == b.vertexOfFan; }

}  // namespace

TEST_CASE("findFans: the joinable fans are reused where every joinable edge is smooth, and only there", "[topology]") {
    const auto wave = [](float x, float y) { return 0.05f * std::sin(6.0f * x) * std::cos(5.0f * y); };
    const Grid rest = grid(wave);
    const EdgeTopology t = buildEdgeTopology(rest.triangles, rest.positions.size());
    for (const unsigned threads : {1u, 3u}) {
        INFO("threads " << threads);
        const Fans joinable = findJoinableFans(rest.triangles, t, threads);
        REQUIRE(joinable.hasCornerGroups());
        const auto groups = groupCornersByFan(joinable);
        CHECK(joinable.byFan->corners == groups->corners);
        CHECK(joinable.byFan->start == groups->start);
        CHECK(sameFans(joinable, findJoinableFans(rest.triangles, t, 1)));

        // The poses: smooth everywhere; a ridge sharper than 30 degrees along x = 0; a face
        // collapsed onto one of its edges (degenerate, so its edges are not smooth).
        const Grid ridge = grid([&](float x, float y) { return wave(x, y) + 2.0f * std::abs(x); });
        Grid collapsed = rest;
        collapsed.positions[rest.triangles[4321][2]] = collapsed.positions[rest.triangles[4321][0]];
        struct Pose {
            const char* name;
            const Grid* mesh;
            double crease;
            bool reused;
        };
        const double pi = std::numbers::pi;
        for (const Pose& pose : {Pose{"rest, crease 180", &rest, pi, true}, Pose{"rest, crease 30", &rest, pi / 6, true},
                                 Pose{"ridge, crease 180", &ridge, pi, true}, Pose{"ridge, crease 30", &ridge, pi / 6, false},
                                 Pose{"collapsed face, crease 180", &collapsed, pi, false}}) {
            INFO(pose.name);
            FaceGeometry g = computeFaceGeometry(pose.mesh->positions, pose.mesh->triangles, threads);
            assignDegenerateNormals(g, pose.mesh->triangles, t, threads);
            const Fans fresh = findFans(pose.mesh->triangles, t, g, pose.crease, 1);
            const Fans refit = findFans(pose.mesh->triangles, t, g, pose.crease, threads, &joinable);
            CHECK(sameFans(fresh, refit));
            CHECK(refit.hasCornerGroups() == pose.reused);  // the joinable fans come with their groups
            CHECK(sameFans(fresh, joinable) == pose.reused);
        }
    }
}

TEST_CASE("findFans: fans are numbered in the order of their first corner for any thread count", "[topology]") {
    // Corners joined across a whole grid (one fan per vertex inside, but the repeated and the
    // flipped faces' corners apart), by 1, 2, 3 and 8 threads.
    const Grid g = grid([](float x, float y) { return 0.1f * x * y; });
    const EdgeTopology t = buildEdgeTopology(g.triangles, g.positions.size());
    const FaceGeometry geometry = computeFaceGeometry(g.positions, g.triangles);
    const Fans one = findFans(g.triangles, t, geometry, std::numbers::pi, 1);
    std::uint32_t next = 0;
    bool ordered = true;
    for (std::uint32_t c = 0; c < one.fanOfCorner.size(); ++c)
        if (one.fanOfCorner[c] == next) ++next;
        else ordered = ordered && one.fanOfCorner[c] < next;
    CHECK(ordered);
    CHECK(next == one.count());
    CHECK(one.count() > g.positions.size());  // the flipped and repeated faces' corners are fans of their own
    for (const unsigned threads : {2u, 3u, 8u}) {
        INFO("threads " << threads);
        CHECK(sameFans(one, findFans(g.triangles, t, geometry, std::numbers::pi, threads)));
    }
}
