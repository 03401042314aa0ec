// Step 1b (src/build/1b_locality.cpp): which meshes the Cubic build reorders, and that the order is
// a renumbering of the same mesh that step 7's records go back from. The fields it gives (the
// unshuffled mesh's, per caller face; the same bits for any thread count and for a refit) are
// tests/api/parallel_build_test.cpp's.

#include "build/1b_locality.hpp"
#include "build/7_face_records.hpp"
#include "common/indices.hpp"

#include "surfaces.hpp"

#include <glm/geometric.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

using namespace bsnormal;
using namespace bsnormal::detail;

namespace {

// The mesh with its vertices and/or its faces in random order, seeded.
Mesh shuffledMesh(const Mesh& mesh, bool vertices, bool faces, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::vector<std::uint32_t> to(mesh.positions.size());
    std::iota(to.begin(), to.end(), 0u);
    if (vertices) std::shuffle(to.begin(), to.end(), random);
    Mesh out;
    out.positions.resize(mesh.positions.size());
    for (std::size_t v = 0; v < to.size(); ++v) out.positions[to[v]] = mesh.positions[v];
    for (const glm::uvec3& t : mesh.triangles) out.triangles.emplace_back(to[t[0]], to[t[1]], to[t[2]]);
    if (faces) std::shuffle(out.triangles.begin(), out.triangles.end(), random);
    return out;
}

}  // namespace

TEST_CASE("Locality: only large meshes whose consecutive faces mostly jump are reordered", "[locality]") {
    const Mesh grid = suite::torus(256, 144).mesh;  // 73728 faces
    REQUIRE(grid.triangles.size() >= kLocalityFewestFaces);
    CHECK_FALSE(wantsLocalityOrder(grid.triangles));
    CHECK(wantsLocalityOrder(shuffledMesh(grid, true, true, 1).triangles));
    CHECK(wantsLocalityOrder(shuffledMesh(grid, false, true, 2).triangles));  // the faces alone
    CHECK(wantsLocalityOrder(shuffledMesh(grid, true, false, 3).triangles));  // the vertices alone
    // A small shuffled mesh stays in the caller's order: its arrays are in the cache anyway.
    const Mesh small = suite::torus(64, 64).mesh;  // 8192 faces
    REQUIRE(small.triangles.size() < kLocalityFewestFaces);
    CHECK_FALSE(wantsLocalityOrder(shuffledMesh(small, true, true, 4).triangles));
    // The threshold: faces 1 .. n - 1 each jump (n - 1 jumps), the rest do not. A quarter of the
    // faces jumping is still coherent, one more is not; a jump of exactly the window is none.
    const std::size_t faces = 4 * kLocalityFewestFaces;
    for (const std::uint32_t step : {kLocalityWindow, kLocalityWindow + 1})
        for (const std::size_t jumps : {faces / 4, faces / 4 + 1}) {
            CAPTURE(step, jumps);
            std::vector<glm::uvec3> triangles(faces);
            for (std::size_t f = 0; f < faces; ++f) {
                const std::uint32_t first = std::uint32_t(std::min(f, jumps)) * step;
                triangles[f] = glm::uvec3(first, first + 1, first + 2);
            }
            // Counted chunk by chunk on several threads: the same answer.
            for (const unsigned threads : {1u, 2u, 3u})
                CHECK(wantsLocalityOrder(triangles, threads) == (step > kLocalityWindow && jumps > faces / 4));
        }
}

TEST_CASE("Locality: the order renumbers the same mesh, faces by Morton code, vertices by first use, unused last",
          "[locality]") {
    Mesh mesh = shuffledMesh(suite::irregularTorus(64, 16, 5).mesh, true, true, 6);
    // An unused vertex, and supplied normals (moved with their vertices).
    mesh.positions.push_back(glm::vec3(0.0f));
    mesh.normals.resize(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.normals.size(); ++v) mesh.normals[v] = glm::vec3(float(v), 1.0f, 0.0f);
    for (const unsigned threads : {1u, 3u}) {
        CAPTURE(threads);
        const LocalityOrder order = localityOrder(mesh.view(), threads);
        REQUIRE(order.callerFace.size() == mesh.triangles.size());
        REQUIRE(order.triangles.size() == mesh.triangles.size());
        REQUIRE(order.positions.size() == mesh.positions.size());
        REQUIRE(order.normals.size() == mesh.normals.size());
        std::vector<std::uint32_t> sorted(order.callerFace.begin(), order.callerFace.end());
        std::sort(sorted.begin(), sorted.end());
        std::vector<std::uint32_t> all(mesh.triangles.size());
        std::iota(all.begin(), all.end(), 0u);
        CHECK(sorted == all);  // a permutation of the faces
        // Each face the caller's, corner for corner, through the renamed vertices; vertices numbered
        // by first use.
        std::uint32_t next = 0;
        std::size_t wrong = 0;
        for (std::size_t i = 0; i < order.triangles.size(); ++i) {
            const glm::uvec3& caller = mesh.triangles[order.callerFace[i]];
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = order.triangles[i][k];
                if (v == next) ++next;
                wrong += v < next ? 0 : 1;
                wrong += order.positions[v] == mesh.positions[caller[k]] ? 0 : 1;
                wrong += order.normals[v] == mesh.normals[caller[k]] ? 0 : 1;
            }
        }
        CHECK(wrong == 0);
        CHECK(next == mesh.positions.size() - 1);
        CHECK(order.positions.back() == mesh.positions.back());  // the unused vertex, last
        // Neighbours in the order are neighbours on the surface: the centroids of consecutive
        // faces are much closer, on average, than the caller's shuffled ones.
        auto centroid = [](const std::vector<glm::vec3>& p, const glm::uvec3& t) { return (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0f; };
        const std::vector<glm::vec3> positions(order.positions.begin(), order.positions.end());
        double ordered = 0.0, shuffled = 0.0;
        for (std::size_t i = 1; i < order.triangles.size(); ++i) {
            ordered += glm::length(centroid(positions, order.triangles[i]) - centroid(positions, order.triangles[i - 1]));
            shuffled += glm::length(centroid(mesh.positions, mesh.triangles[i]) - centroid(mesh.positions, mesh.triangles[i - 1]));
        }
        CHECK(ordered * 5.0 < shuffled);
    }
}

TEST_CASE("Locality: the records and the clamped faces go back to the caller's faces, the list sorted", "[locality]") {
    FieldStorage storage;
    storage.method = Method::Cubic;
    storage.faceCount = 4;
    storage.cubic.resize(4);
    for (std::uint32_t i = 0; i < 4; ++i) {
        storage.cubic[i] = CubicFace{};
        storage.cubic[i].normal[0][0] = float(i);
    }
    storage.clampedFaces = {0, 1, 3};  // internal faces, sorted
    storage.clampedNormals = {glm::vec3(0.0f), glm::vec3(1.0f), glm::vec3(3.0f)};
    const std::vector<std::uint32_t> callerFace = {2, 3, 0, 1};
    restoreCallerOrder(storage, callerFace, 2);
    for (std::uint32_t i = 0; i < 4; ++i) CHECK(storage.cubic[callerFace[i]].normal[0][0] == float(i));
    CHECK(std::vector<std::uint32_t>(storage.clampedFaces.begin(), storage.clampedFaces.end()) ==
          std::vector<std::uint32_t>{1, 2, 3});
    CHECK(storage.clampedNormals[0] == glm::vec3(3.0f));  // internal 3 is caller 1
    CHECK(storage.clampedNormals[1] == glm::vec3(0.0f));
    CHECK(storage.clampedNormals[2] == glm::vec3(1.0f));
}

TEST_CASE("Locality: Phong's records are built at the caller's faces, their vertex normals by internal fan", "[locality]") {
    // Four faces, six fans: face i has fans i, i + 1, i + 2; fan 5's normal is below face 3's
    // plane, so internal face 3 (the caller's face 1) takes the clamping path.
    Fans fans;
    for (std::uint32_t i = 0; i < 4; ++i)
        for (std::uint32_t k = 0; k < 3; ++k) fans.fanOfCorner.push_back(i + k);
    for (std::uint32_t i = 0; i < 6; ++i) {
        fans.vertexOfFan.push_back(i);
        fans.normal.push_back(i == 5 ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0));
    }
    FaceGeometry geometry;
    geometry.normal.assign(4, glm::dvec3(0.0, 0.0, 1.0));
    geometry.area.assign(4, 1.0);
    const std::vector<std::uint32_t> callerFace = {2, 3, 0, 1};
    for (const unsigned threads : {1u, 2u}) {
        FieldStorage storage;
        storage.method = Method::Phong;
        storage.faceCount = 4;
        buildPhongRecords(storage, fans, geometry, threads, callerFace);
        restoreCallerOrder(storage, callerFace, threads);
        for (std::uint32_t i = 0; i < 4; ++i) {
            CHECK(storage.phong[callerFace[i]].index(0) == i);
            CHECK(storage.phong[callerFace[i]].index(2) == i + 2);
            CHECK(storage.phong[callerFace[i]].clamped() == (i == 3));
        }
        CHECK(storage.vertexNormals[5].x == 1.0f);
        CHECK(std::vector<std::uint32_t>(storage.clampedFaces.begin(), storage.clampedFaces.end()) ==
              std::vector<std::uint32_t>{1});
        CHECK(storage.clampedNormals[0] == glm::vec3(0.0f, 0.0f, 1.0f));
    }
}
