// rejoinSeams: split vertices rejoined along coincident edges, nothing else merged.
#include "seams.hpp"

#include "edge_counts.hpp"

#include <catch2/catch.hpp>

using namespace bsn_render;

namespace {

// A tetrahedron as per-face normals leave it after loading: three vertices of its own per face.
bsnormal::Mesh faceSplitTetrahedron() {
    const glm::vec3 corner[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const glm::uvec3 faces[4] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    bsnormal::Mesh mesh;
    for (const glm::uvec3& f : faces) {
        const auto base = std::uint32_t(mesh.positions.size());
        for (int k = 0; k < 3; ++k) {
            mesh.positions.push_back(corner[f[k]]);
            mesh.normals.emplace_back(1.f, 0.f, 0.f);  // any: they are dropped
        }
        mesh.triangles.emplace_back(base, base + 1, base + 2);
    }
    return mesh;
}

}  // namespace

TEST_CASE("rejoinSeams: a mesh split at every vertex becomes closed again", "[seams]") {
    const bsnormal::Mesh split = faceSplitTetrahedron();
    REQUIRE(test::boundaryEdges(split.triangles) == 12);
    const bsnormal::Mesh joined = rejoinSeams(split);
    CHECK(joined.positions.size() == 4);
    CHECK(joined.triangles.size() == 4);
    CHECK(test::boundaryEdges(joined.triangles) == 0);
    CHECK(joined.normals.empty());
    // The first copy of each corner keeps its place: faces still name the same positions.
    for (std::size_t f = 0; f < 4; ++f)
        for (int k = 0; k < 3; ++k) CHECK(joined.positions[joined.triangles[f][k]] == split.positions[split.triangles[f][k]]);
}

TEST_CASE("rejoinSeams: vertices that only touch at a point stay apart", "[seams]") {
    // Two triangles meeting at the point (1, 0, 0) through two distinct vertices, as suzanne's eye
    // corners do; merging them would make one non-manifold vertex of two fans.
    bsnormal::Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}};
    mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
    const bsnormal::Mesh joined = rejoinSeams(mesh);
    CHECK(joined.positions == mesh.positions);
    CHECK(joined.triangles == mesh.triangles);
}

TEST_CASE("rejoinSeams: a mesh without seams is unchanged", "[seams]") {
    bsnormal::Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    const bsnormal::Mesh joined = rejoinSeams(mesh);
    CHECK(joined.positions == mesh.positions);
    CHECK(joined.triangles == mesh.triangles);
}
