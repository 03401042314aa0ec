// Method::Cubic through the public API (docs/method.md, "The cubic method"): on the suite's
// surfaces and on the real meshes of data/meshes, the field interpolates the vertex normals at the
// corners, is continuous across every edge it joins short of lifted points, gives finite unit
// normals on the counter-clockwise side, evaluateNormals gives evaluateNormal's bits, and it is
// closer to the true normals than Phong on curved surfaces.

#include "mesh_files.hpp"
#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <bsnormal/bsnormal.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <filesystem>
#include <random>
#include <string>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

struct Checked {
    double atCorner = 0.0, jump = 0.0, lowestSide = 1.0;
    std::size_t notUnit = 0, different = 0, joinedEdges = 0;
};

// The cubic field's promises on one mesh: corners, joined edges (t = 0, 1/8, ..., 1; points where
// either face's normal is lifted into its plane skipped), unit and side at a grid and at random
// points of every face, batch bits.
Checked checkCubic(const Mesh& mesh, const MeshView& view, float crease = 180.0f) {
    const NormalField field = NormalField::build(view, {Method::Cubic, VertexWeighting::Angle, crease});
    REQUIRE(field.method() == Method::Cubic);
    Checked c;
    for (std::uint32_t f = 0; f < field.faceCount(); ++f)
        for (int k = 0; k < 3; ++k)
            c.atCorner = std::max(c.atCorner, degreesBetween(field.evaluateNormal(f, test::cornerBarycentric(k)),
                                                             field.vertexNormal(f, k)));
    for (const suite::EdgeSides& e : suite::sharedEdges(mesh)) {
        if (!suite::joins(field, e)) continue;
        ++c.joinedEdges;
        const glm::dvec3 n0 = test::faceNormal(mesh, e.face[0]), n1 = test::faceNormal(mesh, e.face[1]);
        for (float t = 0.0f; t <= 1.0f; t += 0.125f) {
            const glm::vec3 a = field.evaluateNormal(e.face[0], test::edgeBarycentric(e.from[0], e.to[0], t));
            const glm::vec3 b = field.evaluateNormal(e.face[1], test::edgeBarycentric(e.from[1], e.to[1], t));
            if (glm::dot(glm::dvec3(a), n0) < 1e-3 || glm::dot(glm::dvec3(b), n1) < 1e-3) continue;  // lifted
            c.jump = std::max(c.jump, degreesBetween(a, b));
        }
    }
    std::vector<Hit> hits;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (std::uint32_t f = 0; f < field.faceCount(); ++f) {
        for (const glm::vec2 at : test::closedTriangleGrid(4)) hits.push_back({f, at});
        float u = unit(rng), v = unit(rng);
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        hits.push_back({f, {u, v}});
    }
    std::vector<glm::vec3> batch(hits.size());
    field.evaluateNormals(hits, batch);
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const glm::vec3 n = field.evaluateNormal(hits[i].face, hits[i].barycentric);
        c.notUnit += !test::isUnit(n);
        c.different += n != batch[i];
        if (const glm::dvec3 ng = test::faceNormal(mesh, hits[i].face); ng != glm::dvec3(0.0))
            c.lowestSide = std::min(c.lowestSide, glm::dot(glm::dvec3(n), ng));
    }
    return c;
}

void requireGood(const Checked& c) {
    CHECK(c.atCorner <= 1e-4);
    CHECK(c.jump <= 1e-4);
    CHECK(c.notUnit == 0);
    CHECK(c.different == 0);
    CHECK(c.lowestSide >= 0.0);
}

}  // namespace

TEST_CASE("Cubic on the suite's surfaces: corners, joined edges, unit, side, batch", "[cubic][properties]") {
    const suite::Surface surfaces[] = {suite::uvSphere(32, 16),         suite::icosphere(2),
                                       suite::torus(24, 8),             suite::irregularTorus(24, 8, 3),
                                       suite::jitteredIcosphere(2, 7), suite::ellipsoid(24, 12),
                                       suite::cylinder(16, 4),          suite::cone(16),
                                       suite::planarLattice(6),         suite::cube(3)};
    for (const suite::Surface& s : surfaces) {
        for (const bool supplied : {false, true}) {
            INFO(s.name << (supplied ? ", exact normals" : ", computed normals"));
            const Checked c = checkCubic(s.mesh, supplied ? s.mesh.view() : s.mesh.viewWithoutNormals(), s.creaseAngleDegrees);
            requireGood(c);
            CHECK(c.joinedEdges > 0);
        }
    }
}

TEST_CASE("Cubic on the real meshes: corners, joined edges, unit, side, batch", "[cubic][real]") {
    std::size_t joined = 0;
    for (const auto& entry : std::filesystem::directory_iterator(test::meshDir())) {
        if (entry.path().extension() != ".obj") continue;
        const Mesh mesh = loadMesh(entry.path());
        std::vector<MeshView> views = {mesh.viewWithoutNormals()};
        if (!mesh.normals.empty()) views.push_back(mesh.view());
        for (const MeshView& view : views)
            for (const float crease : {180.0f, 45.0f}) {
                INFO(entry.path().filename().string() << ", file normals " << !view.normals.empty() << ", crease " << crease);
                const Checked c = checkCubic(mesh, view, crease);
                requireGood(c);
                joined += c.joinedEdges;
            }
    }
    CHECK(joined > 10000);
}

// Measured: mean errors (degrees) Phong 0.71, PN 0.37, Cubic 0.56 on UV sphere 16x8; Phong 1.94, PN 0.97,
// Cubic 0.94 on torus 24x8. PN's mid-edge normal (the average reflected in the chord's plane) is
// nearly exact on a sphere, and the fitted Jacobians only add noise there; the construction was
// chosen on the real assets (docs/prototypes.md), where it beats PN.
TEST_CASE("Cubic is closer to the true normals than Phong on a sphere and a torus, and than PN on the torus",
          "[cubic][accuracy]") {
    for (const suite::Surface& s : {suite::uvSphere(16, 8), suite::torus(24, 8)}) {
        INFO(s.name);
        auto meanError = [&](Method method) {
            const NormalField field = NormalField::build(s.mesh.viewWithoutNormals(), {method});
            std::mt19937 rng(9);
            std::uniform_real_distribution<float> unit(0.0f, 1.0f);
            double sum = 0.0;
            int count = 0;
            for (std::uint32_t f = 0; f < field.faceCount(); ++f)
                for (int i = 0; i < 8; ++i) {
                    float u = unit(rng), v = unit(rng);
                    if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
                    const glm::uvec3 t = s.mesh.triangles[f];
                    const glm::dvec3 p = (1.0 - u - v) * glm::dvec3(s.mesh.positions[t[0]]) +
                                         double(u) * glm::dvec3(s.mesh.positions[t[1]]) +
                                         double(v) * glm::dvec3(s.mesh.positions[t[2]]);
                    sum += degreesBetween(field.evaluateNormal(f, {u, v}), s.trueNormal(p));
                    ++count;
                }
            return sum / count;
        };
        const double phong = meanError(Method::Phong), pn = meanError(Method::PN), cubic = meanError(Method::Cubic);
        INFO("mean error: Phong " << phong << ", PN " << pn << ", Cubic " << cubic << " degrees");
        CHECK(cubic < phong);
        if (s.name.find("torus") != std::string::npos) CHECK(cubic < pn);
    }
}

TEST_CASE("Cubic: the default method, with angle weighting and every edge smooth", "[cubic]") {
    // A change of default is a change users see (CHANGELOG): it must be made here on purpose.
    const Options defaults;
    CHECK(defaults.method == Method::Cubic);
    CHECK(defaults.weighting == VertexWeighting::Angle);
    CHECK(defaults.creaseAngleDegrees == 180.0f);
    const suite::Surface torus = suite::torus(24, 8);
    const MeshView view = torus.mesh.viewWithoutNormals();
    const NormalField byDefault = NormalField::build(view);
    const NormalField named = NormalField::build(view, {Method::Cubic, VertexWeighting::Angle, 180.0f});
    CHECK(byDefault.method() == Method::Cubic);
    std::size_t different = 0;
    for (std::uint32_t f = 0; f < byDefault.faceCount(); ++f)
        for (const glm::vec2 at : test::closedTriangleGrid(3)) different += byDefault.evaluateNormal(f, at) != named.evaluateNormal(f, at);
    CHECK(different == 0);
}
