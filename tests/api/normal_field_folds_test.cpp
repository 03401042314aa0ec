// The fold rule (docs/method.md, section 2, "Folds"): where a fan's normal would point below one
// of its faces, that face's corner leaves the fan with its own face normal, and the rest of the
// fan is regrouped; a supplied normal below its face gives way to the face normal. Afterwards
// every method interpolates its vertex normals at every corner, and every edge the field joins
// (same vertex normals at both ends from both faces) is continuous.

#include "mesh_files.hpp"
#include "metrics.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

constexpr Method kSmoothMethods[] = {Method::Phong, Method::PN, Method::BSpline, Method::Cubic};

struct Checked {
    double atCorner = 0.0;  // degrees between evaluateNormal at a corner and vertexNormal there
    double lowest = 1.0;    // lowest component of a vertex normal along its face's normal
    double jump = 0.0;      // degrees, over the joined edges
    std::size_t joinedEdges = 0, consistentEdges = 0;
};

Checked check(const NormalField& field, const Mesh& mesh) {
    Checked c;
    for (std::uint32_t f = 0; f < field.faceCount(); ++f)
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 n = field.vertexNormal(f, k);
            c.atCorner = std::max(c.atCorner, degreesBetween(field.evaluateNormal(f, test::cornerBarycentric(k)), n));
            c.lowest = std::min(c.lowest, glm::dot(glm::dvec3(n), test::faceNormal(mesh, f)));
        }
    for (const auto& e : suite::sharedEdges(mesh)) {
        c.consistentEdges += e.consistent();
        if (!suite::joins(field, e)) continue;
        ++c.joinedEdges;
        for (int i = 0; i <= 16; ++i) {
            const float t = float(i) / 16.0f;
            c.jump = std::max(c.jump, degreesBetween(field.evaluateNormal(e.face[0], test::edgeBarycentric(e.from[0], e.to[0], t)),
                                                     field.evaluateNormal(e.face[1], test::edgeBarycentric(e.from[1], e.to[1], t))));
        }
    }
    return c;
}

// A cap of six faces (0, i, i + 1) around vertex 0, which is raised above a ring of six vertices.
// Ring vertex 1 is moved back past vertex 6 and up: face 0 (0, 1, 2), still wound like the
// others, is flipped over (its normal points down), and the average of the six faces points up,
// below it. Open: without face (0, 4, 5), so that the fan at vertex 0 is cut open opposite the fold.
Mesh foldedCap(bool closed) {
    Mesh m;
    m.positions.push_back({0.0f, 0.0f, 0.3f});
    for (int i = 0; i < 6; ++i) {
        const double a = std::numbers::pi / 3.0 * i;
        m.positions.push_back({float(std::cos(a)), float(std::sin(a)), 0.0f});
    }
    m.positions[2] = {float(std::cos(-0.6)), float(std::sin(-0.6)), 0.6f};
    for (std::uint32_t i = 0; i < 6; ++i)
        if (closed || i != 3) m.triangles.push_back({0, 1 + i, 1 + (i + 1) % 6});
    return m;
}

// The corners of face f at vertex v.
int cornerOf(const Mesh& mesh, std::uint32_t f, std::uint32_t v) {
    for (int k = 0; k < 3; ++k)
        if (mesh.triangles[f][k] == v) return k;
    return -1;
}

}  // namespace

TEST_CASE("Folds: a face flipped over inside a smooth fan leaves the fan, and the field interpolates and joins "
          "continuously everywhere else",
          "[folds][properties]") {
    for (const bool closed : {true, false}) {
        const Mesh mesh = foldedCap(closed);
        INFO((closed ? "closed fan" : "fan open opposite the fold"));
        // The set-up: face 0 folds back over its neighbours (dihedral angles above 90 degrees),
        // and the plain average of the fan at vertex 0 points below it.
        const glm::dvec3 flipped = test::faceNormal(mesh, 0);
        REQUIRE(flipped.z < 0.0);
        glm::dvec3 sum(0.0);
        for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
            if (f != 0) REQUIRE(test::faceNormal(mesh, f).z > 0.0);
            sum += test::faceNormal(mesh, f);  // uniform weights: enough to show the fold
        }
        REQUIRE(glm::dot(sum, flipped) < 0.0);
        for (const Method method : kSmoothMethods)
            for (const VertexWeighting weighting : {VertexWeighting::Uniform, VertexWeighting::Area, VertexWeighting::Angle}) {
                INFO(toString(method) << ", " << toString(weighting));
                const NormalField field = NormalField::build(mesh.view(), {method, weighting});
                // The flipped face's corner at vertex 0 has the face's own normal.
                CHECK(degreesBetween(field.vertexNormal(0, 0), flipped) <= 1e-5);
                // The other faces at vertex 0 share one normal where they are still connected: all
                // five in the closed fan; in the open one, which the fold cuts in two, the two
                // faces on either side of the opening.
                std::set<std::array<float, 3>> others;
                for (std::uint32_t f = 1; f < mesh.triangles.size(); ++f) {
                    const glm::vec3 n = field.vertexNormal(f, 0);
                    others.insert({n.x, n.y, n.z});
                }
                CHECK(others.size() == (closed ? 1u : 2u));
                const Checked c = check(field, mesh);
                CHECK(c.atCorner <= 1e-4);
                CHECK(c.lowest >= 1e-3 - 1e-6);
                CHECK(c.jump <= 1e-4);
                // Of the shared edges (the spokes; the ring is the boundary), the flipped face's
                // two are no longer joined, the others are.
                CHECK(c.consistentEdges == (closed ? 6u : 4u));
                CHECK(c.joinedEdges == c.consistentEdges - 2);
            }
    }
}

TEST_CASE("Folds: a supplied normal below its face gives way to the face normal at that corner only",
          "[folds][properties]") {
    Mesh mesh = foldedCap(true);
    // Supplied normals: straight up everywhere. Up is below the flipped face 0 only.
    mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
    for (const Method method : kSmoothMethods) {
        INFO(toString(method));
        const NormalField field = NormalField::build(mesh.view(), {method});
        for (int k = 0; k < 3; ++k)
            CHECK(degreesBetween(field.vertexNormal(0, k), test::faceNormal(mesh, 0)) <= 1e-5);
        for (std::uint32_t f = 1; f < mesh.triangles.size(); ++f)
            for (int k = 0; k < 3; ++k) CHECK(field.vertexNormal(f, k) == glm::vec3(0.0f, 0.0f, 1.0f));
        const Checked c = check(field, mesh);
        CHECK(c.atCorner <= 1e-4);
        CHECK(c.lowest >= 1e-3 - 1e-6);
        CHECK(c.jump <= 1e-4);
        // Of the six spokes, face 0's two are no longer joined, the other four are.
        CHECK(c.consistentEdges == 6);
        CHECK(c.joinedEdges == 4);
    }
}

TEST_CASE("Folds: spot_2000 face 1517 (data/realasset/README.md): no jump at the folded vertex any more",
          "[folds][real]") {
    const Mesh mesh = loadMesh(test::meshDir().parent_path() / "realasset" / "spot_2000.obj", {.keepNormals = false});
    REQUIRE(mesh.triangles.size() == 2000);
    const std::uint32_t v = mesh.triangles[1517][1];
    for (const Method method : kSmoothMethods) {
        INFO(toString(method));
        const NormalField field = NormalField::build(mesh.view(), {method, VertexWeighting::Angle, 180.0f});
        // Before the fold rule this corner's vertex normal was 111.6 degrees from the face's
        // normal; now it is the face's normal, and interpolated.
        CHECK(degreesBetween(field.vertexNormal(1517, 1), test::faceNormal(mesh, 1517)) <= 1e-5);
        CHECK(degreesBetween(field.evaluateNormal(1517, {1.0f, 0.0f}), field.vertexNormal(1517, 1)) <= 1e-4);
        // The vertex's other faces (1522 and 7 among them) stay one fan, and all give one normal there.
        std::vector<std::uint32_t> around;
        for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
            if (f != 1517 && cornerOf(mesh, f, v) >= 0) around.push_back(f);
        REQUIRE(around.size() == 7);
        const glm::vec3 shared = field.vertexNormal(around[0], cornerOf(mesh, around[0], v));
        for (const std::uint32_t f : around) {
            const int k = cornerOf(mesh, f, v);
            CHECK(field.vertexNormal(f, k) == shared);
            CHECK(degreesBetween(field.evaluateNormal(f, test::cornerBarycentric(k)), shared) <= 1e-4);
        }
        CHECK(glm::dot(glm::dvec3(shared), test::faceNormal(mesh, 1517)) < 0.0);  // the fold is real
        // And over the whole mesh: every corner interpolates, every joined edge is continuous
        // (BSpline included: none of its blends is lifted here), and the fold unjoins few edges.
        const Checked c = check(field, mesh);
        CHECK(c.atCorner <= 1e-4);
        CHECK(c.lowest >= 1e-3 - 1e-6);
        CHECK(c.jump <= 1e-4);
        CHECK(double(c.joinedEdges) >= 0.99 * double(c.consistentEdges));
    }
}

TEST_CASE("Folds: corners detached onto coplanar faces keep the joined edge between them continuous "
          "(fuzz_build_field, fuzz/corpus/fuzz_build_field/bspline-continuity-gap.bin)",
          "[folds][properties]") {
    // The fuzzer's input decoded: coordinates are int8 times 2^-15; faces 0 and 2 are degenerate.
    // Faces 1 and 3 lie in the plane x = z, and vertex 3's supplied normal (4, -1, 0) is below
    // both: each of their corners there detaches with its face's normal, two fans with one normal,
    // so that the edge 0-3 is joined. Method::BSpline computed its detail once per fan pair, here
    // twice from two neighbourhoods: 1.08 degrees apart at t = 1/8.
    const auto at = [](float x, float y, float z) { return glm::vec3(std::ldexp(x, -15), std::ldexp(y, -15), std::ldexp(z, -15)); };
    Mesh fuzzed;
    fuzzed.positions = {at(1, 1, 1), at(-1, 44, -1), at(1, -1, 1), at(-1, 19, -1)};
    fuzzed.triangles = {{0, 1, 1}, {2, 0, 3}, {1, 0, 0}, {1, 3, 0}};
    fuzzed.normals = {{1, 2, 69}, {-1, 2, 1}, {1, 2, 3}, {4, -1, 0}};
    Mesh pair = fuzzed;  // the two faces alone
    pair.triangles = {fuzzed.triangles[1], fuzzed.triangles[3]};
    for (const bool alone : {false, true}) {
        const Mesh& mesh = alone ? pair : fuzzed;
        const std::uint32_t f1 = alone ? 0 : 1, f3 = alone ? 1 : 3;
        INFO((alone ? "faces 1 and 3 alone" : "the fuzzer's mesh"));
        for (const Method method : kSmoothMethods)
            for (const VertexWeighting weighting : {VertexWeighting::Uniform, VertexWeighting::Angle}) {
                INFO(toString(method) << ", " << toString(weighting));
                const NormalField field = NormalField::build(mesh.view(), {method, weighting, 180.0f});
                // Vertex 3 is corner 2 of face 1 and corner 1 of face 3: both the face normal.
                REQUIRE(field.vertexNormal(f1, 2) == field.vertexNormal(f3, 1));
                CHECK(degreesBetween(field.vertexNormal(f1, 2), test::faceNormal(mesh, f1)) <= 1e-5);
                const Checked c = check(field, mesh);
                CHECK(c.joinedEdges == 1);
                CHECK(c.atCorner <= 1e-4);
                CHECK(c.jump <= 1e-4);
            }
    }
}
