// Step 6b on its own (src/build/6b_cubic_controls.cpp), in double, before step 7 rounds it: its
// blocks finish most joined edges in one pass and the edges across blocks after it, and write
// every element of the correction once with no fill first; neither may show in any bit.

#include "build/2_topology.hpp"
#include "build/3_face_geometry.hpp"
#include "build/4_fans.hpp"
#include "build/5_vertex_normals.hpp"
#include "build/6b_cubic_controls.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

using namespace bsnormal;
using namespace bsnormal::detail;

namespace {

struct Step6b {
    CubicEdges edges;
    CubicControls controls;
};

// Steps 2 to 6b on `threads` threads.
Step6b run(const Mesh& mesh, double creaseDegrees, unsigned threads) {
    const EdgeTopology topology = buildEdgeTopology(mesh.triangles, mesh.positions.size(), threads);
    FaceGeometry geometry = computeFaceGeometry(mesh.positions, mesh.triangles, threads);
    assignDegenerateNormals(geometry, mesh.triangles, topology, threads);
    const double crease = creaseDegrees * std::numbers::pi / 180.0;
    Fans fans = findFans(mesh.triangles, topology, geometry, crease, threads);
    computeVertexNormals(fans, mesh.positions, mesh.triangles, geometry, VertexWeighting::Angle, {}, &topology, crease,
                         threads, false);
    Step6b out;
    out.edges = findCubicEdges(mesh.triangles, fans, geometry, topology, crease, threads);
    out.controls = computeCubicControls(mesh.positions, mesh.triangles, fans, geometry, out.edges, threads);
    return out;
}

template <class T>
bool sameBits(const Buffer<T>& a, const Buffer<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("Cubic controls: threads 2, 3 and 8 give the 1-thread controls and corrections bit for bit, edges across blocks included",
          "[parallel]") {
    const Mesh torus = suite::irregularTorus(256, 64, 7).mesh;  // 32768 faces: 8 blocks
    // Shuffled, almost every edge joins faces of two blocks; a crease of 4 degrees leaves edges unjoined.
    const Mesh shuffled = test::shuffled(torus, 3);
    struct Case {
        const char* name;
        const Mesh* mesh;
        double crease;
    };
    for (const Case& c : {Case{"torus", &torus, 180.0}, Case{"shuffled torus", &shuffled, 180.0},
                          Case{"shuffled torus, crease 4", &shuffled, 4.0}}) {
        const Step6b reference = run(*c.mesh, c.crease, 1);
        for (const unsigned threads : {2u, 3u, 8u}) {
            INFO(c.name << ", threads " << threads);
            const Step6b other = run(*c.mesh, c.crease, threads);
            CHECK(sameBits(other.controls.edgePairs, reference.controls.edgePairs));
            CHECK(sameBits(other.controls.pairOf, reference.controls.pairOf));
            CHECK(sameBits(other.controls.reversed, reference.controls.reversed));
            CHECK(sameBits(other.controls.correction, reference.controls.correction));
            CHECK(sameBits(other.controls.centre, reference.controls.centre));
        }
    }
}

TEST_CASE("Cubic controls: the correction is +0 on every half-edge neither joined nor cut, and not zero on the joined ones of a smooth mesh",
          "[cubic]") {
    const Mesh torus = suite::irregularTorus(256, 64, 7).mesh;
    for (const unsigned threads : {1u, 2u}) {
        // A crease of 4 degrees: joined and unjoined edges side by side.
        const Step6b step = run(test::shuffled(torus, 5), 4.0, threads);
        const Buffer<glm::dvec3>& correction = step.controls.correction;
        REQUIRE(correction.size() == 3 * step.edges.joined.size());
        std::size_t joined = 0, unjoined = 0, unjoinedNonZero = 0, joinedZero = 0;
        for (std::size_t c = 0; c < step.edges.joined.size(); ++c) {
            bool zero = true, positiveZero = true;
            for (int s = 0; s < 3; ++s)
                for (int i = 0; i < 3; ++i) {
                    const double x = correction[3 * c + std::size_t(s)][i];
                    zero = zero && x == 0.0;
                    positiveZero = positiveZero && x == 0.0 && !std::signbit(x);
                }
            if (step.edges.joined[c] == kNone) {
                ++unjoined;
                unjoinedNonZero += positiveZero ? 0 : 1;
            } else {
                ++joined;
                joinedZero += zero ? 1 : 0;
            }
        }
        INFO("threads " << threads << ": " << joined << " joined, " << unjoined << " unjoined half-edges");
        CHECK(joined > 0);
        CHECK(unjoined > 0);
        CHECK(step.edges.cut.empty());  // its unjoined edges are creases (above 4 degrees), not cuts
        CHECK(unjoinedNonZero == 0);
        CHECK(joinedZero == 0);
    }
}

TEST_CASE("Cubic controls: the edges the fold rule cut are found, unjoined and smooth, and get a correction on both sides",
          "[cubic][folds]") {
    // spot_2000 (data/realasset/README.md): face 1517 folds back at its corner 1, which the fold rule
    // detaches; the two edges at that corner are cut.
    const std::filesystem::path dir = BSNORMAL_TEST_REALASSETS;
    REQUIRE(std::filesystem::is_directory(dir));
    const Mesh spot = loadMesh(dir / "spot_2000.obj", {.keepNormals = false});
    const Step6b reference = run(spot, 180.0, 1);
    const CubicEdges& edges = reference.edges;
    REQUIRE(!edges.cut.empty());
    std::size_t atTheFold = 0;
    for (const auto& [c, cg] : edges.cut) {
        INFO("cut half-edges " << c << ", " << cg);
        CHECK(c < cg);
        CHECK(edges.joined[c] == kNone);
        CHECK(edges.joined[cg] == kNone);
        // The two half-edges of one edge, run in opposite directions.
        CHECK(spot.triangles[c / 3][c % 3] == spot.triangles[cg / 3][(cg + 1) % 3]);
        CHECK(spot.triangles[cg / 3][cg % 3] == spot.triangles[c / 3][(c + 1) % 3]);
        atTheFold += c / 3 == 1517 || cg / 3 == 1517;
        for (const std::uint32_t h : {c, cg}) {
            double largest = 0.0;
            for (int s = 0; s < 3; ++s) {
                const glm::dvec3& v = reference.controls.correction[3 * std::size_t(h) + std::size_t(s)];
                CHECK(std::isfinite(v.x + v.y + v.z));
                largest = std::max({largest, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
            }
            CHECK(largest > 0.0);
        }
    }
    CHECK(atTheFold == 2);
}

TEST_CASE("Cubic controls: the cut edges and their corrections are the same bits on threads 1, 2, 3 and 8", "[parallel][folds]") {
    // 24 copies of armadillo_500 (30 cut edges each, computed normals), side by side, shuffled
    // together: enough edges for the topology's loop and the cut edges' pass to run in several
    // chunks, with the cut edges spread over all of them.
    const std::filesystem::path dir = BSNORMAL_TEST_REALASSETS;
    REQUIRE(std::filesystem::is_directory(dir));
    const Mesh armadillo = loadMesh(dir / "armadillo_500.obj", {.keepNormals = false});
    Mesh copies;
    for (std::uint32_t i = 0; i < 24; ++i) {
        const auto base = std::uint32_t(copies.positions.size());
        for (const glm::vec3& p : armadillo.positions) copies.positions.push_back(p + glm::vec3(2.0f * float(i), 0.0f, 0.0f));
        for (const glm::uvec3& t : armadillo.triangles) copies.triangles.push_back(t + base);
    }
    const Mesh mesh = test::shuffled(copies, 7);
    const Step6b reference = run(mesh, 180.0, 1);
    REQUIRE(reference.edges.cut.size() >= 24 * 20);
    for (const unsigned threads : {2u, 3u, 8u}) {
        INFO("threads " << threads);
        const Step6b other = run(mesh, 180.0, threads);
        CHECK(other.edges.cut == reference.edges.cut);
        CHECK(sameBits(other.edges.joined, reference.edges.joined));
        CHECK(sameBits(other.controls.correction, reference.controls.correction));
        CHECK(sameBits(other.controls.edgePairs, reference.controls.edgePairs));
    }
}
