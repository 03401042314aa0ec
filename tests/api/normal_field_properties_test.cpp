// The five properties the B-spline field promises (docs/method.md, section 3), on the analytic
// surfaces: interpolation, continuity, planar exactness, quadratic reproduction, finite unit results.

#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

std::vector<suite::Surface> propertySurfaces() {
    return {suite::uvSphere(32, 16), suite::icosphere(1), suite::torus(48, 12), suite::planarLattice(6),
            suite::cube(2)};
}

const Options kBSpline{Method::BSpline, VertexWeighting::Angle, 180.0f};

}  // namespace

TEST_CASE("BSpline: interpolates supplied vertex normals at every corner", "[bspline][properties]") {
    for (const auto& surface : propertySurfaces()) {
        INFO(surface.name);
        const auto field = NormalField::build(surface.mesh.view(), {Method::BSpline, {}, surface.creaseAngleDegrees});
        double worst = 0.0;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 expected(surface.mesh.normals[surface.mesh.triangles[f][k]]);
                worst = std::max(worst, degreesBetween(field.evaluateNormal(f, test::cornerBarycentric(k)), expected));
            }
        CHECK(worst <= 1e-4);
    }
}

TEST_CASE("BSpline: equals Phong at the vertices with computed normals", "[bspline][properties]") {
    for (const auto& surface : propertySurfaces())
        for (auto weighting : {VertexWeighting::Uniform, VertexWeighting::Area, VertexWeighting::Angle}) {
            INFO(surface.name << ", weighting " << int(weighting));
            const MeshView view = surface.mesh.viewWithoutNormals();
            const auto bspline = NormalField::build(view, {Method::BSpline, weighting, surface.creaseAngleDegrees});
            const auto phong = NormalField::build(view, {Method::Phong, weighting, surface.creaseAngleDegrees});
            double worst = 0.0;
            for (std::uint32_t f = 0; f < bspline.faceCount(); ++f)
                for (int k = 0; k < 3; ++k) {
                    const glm::vec2 at = test::cornerBarycentric(k);
                    worst = std::max(worst, degreesBetween(bspline.evaluateNormal(f, at), phong.evaluateNormal(f, at)));
                }
            CHECK(worst <= 1e-4);
        }
}

TEST_CASE("BSpline: both faces of a smooth edge give the same normal along it", "[bspline][properties]") {
    for (const auto& surface : propertySurfaces())
        for (bool supplied : {true, false}) {
            INFO(surface.name << (supplied ? ", supplied normals" : ", computed normals"));
            const MeshView view = supplied ? surface.mesh.view() : surface.mesh.viewWithoutNormals();
            const auto field = NormalField::build(view, {Method::BSpline, {}, surface.creaseAngleDegrees});
            double worst = 0.0;
            std::size_t checked = 0;
            // The suite's smooth edges apply the library's rule, recomputed from the positions.
            for (const auto& e : suite::smoothEdges(surface.mesh, {}, surface.creaseAngleDegrees)) {
                ++checked;
                for (float t = 0.0f; t <= 1.0f; t += 0.0625f) {
                    const glm::vec3 n0 = field.evaluateNormal(e.face[0], test::edgeBarycentric(e.from[0], e.to[0], t));
                    const glm::vec3 n1 = field.evaluateNormal(e.face[1], test::edgeBarycentric(e.from[1], e.to[1], t));
                    worst = std::max(worst, degreesBetween(n0, n1));
                }
            }
            CHECK(checked > 0);
            CHECK(worst <= 1e-4);
        }
}

TEST_CASE("BSpline: planar regions get exactly the face normal", "[bspline][properties]") {
    for (const auto& surface : {suite::planarLattice(6), suite::cube(3)}) {
        INFO(surface.name);
        const auto field =
            NormalField::build(surface.mesh.viewWithoutNormals(), {Method::BSpline, {}, surface.creaseAngleDegrees});
        double worst = 0.0;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f) {
            const auto& t = surface.mesh.triangles[f];
            const glm::dvec3 a(surface.mesh.positions[t[0]]), b(surface.mesh.positions[t[1]]),
                c(surface.mesh.positions[t[2]]);
            const glm::dvec3 faceNormal = glm::normalize(glm::cross(b - a, c - a));
            for (const glm::vec2 at : test::closedTriangleGrid(8))
                worst = std::max(worst, degreesBetween(field.evaluateNormal(f, at), faceNormal));
        }
        CHECK(worst <= 1e-5);
    }
}

// A quadratic field q whose length is the same (sqrt 3) at every vertex of a 4 x 4 lattice
// (w(x) = x^2 - 3x takes only the values 0 and -2 at x = 0..3, so w + 1 = +-1), so the normalized
// normals the field receives are q / sqrt(3) exactly: a quadratic it must reproduce. The tilts
// reach 45 degrees, so this is far from the face normal.
TEST_CASE("BSpline: reproduces a quadratic normal field on a regular planar lattice", "[bspline][properties]") {
    auto w = [](double x) { return x * x - 3.0 * x; };
    auto q = [&](const glm::dvec3& p) { return glm::dvec3(w(p.x) + 1.0, w(p.y) + 1.0, 1.0); };
    suite::Surface lattice = suite::planarLattice(3);
    for (std::size_t i = 0; i < lattice.mesh.positions.size(); ++i)
        lattice.mesh.normals[i] = glm::vec3(q(glm::dvec3(lattice.mesh.positions[i])));
    const auto field = NormalField::build(lattice.mesh.view(), kBSpline);
    const auto phong = NormalField::build(lattice.mesh.view(), {Method::Phong});
    double worst = 0.0, worstPhong = 0.0;
    for (std::uint32_t f = 0; f < field.faceCount(); ++f) {
        const auto& t = lattice.mesh.triangles[f];
        // The corner squares at (3, 0) and (0, 3): their diagonal continues at neither end.
        if (f == 4 || f == 5 || f == 12 || f == 13) continue;
        for (const glm::vec2 at : test::closedTriangleGrid(10)) {
            const glm::dvec3 p = (1.0 - at.x - at.y) * glm::dvec3(lattice.mesh.positions[t[0]]) +
                                 double(at.x) * glm::dvec3(lattice.mesh.positions[t[1]]) +
                                 double(at.y) * glm::dvec3(lattice.mesh.positions[t[2]]);
            const glm::dvec3 expected = glm::normalize(q(p));
            worst = std::max(worst, glm::length(glm::dvec3(field.evaluateNormal(f, at)) - expected));
            worstPhong = std::max(worstPhong, glm::length(glm::dvec3(phong.evaluateNormal(f, at)) - expected));
        }
    }
    CHECK(worst <= 1e-5);
    CHECK(worstPhong > 1e-2);  // the field is far from linear: the check above has teeth
}

TEST_CASE("Every method: finite unit normals on the counter-clockwise side, in the closed triangle and 1e-6 outside it",
          "[properties]") {
    std::vector<glm::vec2> points = test::closedTriangleGrid(16);
    const float e = 1e-6f;
    for (glm::vec2 outside : {glm::vec2(-e, 0.5f), glm::vec2(0.5f, -e), glm::vec2(0.5f + e, 0.5f + e),
                              glm::vec2(-e, -e), glm::vec2(1.0f + e, -e), glm::vec2(-e, 1.0f + e)})
        points.push_back(outside);
    // Next to corner 0, where the other two weights nearly cancel: for Cubic's correction
    // t = w_2 / (w_1 + w_2) is then far outside [0, 1] (about -1e6 at the first point).
    for (glm::vec2 nearCorner : {glm::vec2(e, -0.999999f * e), glm::vec2(-0.999999f * e, e), glm::vec2(e, -0.5f * e),
                                 glm::vec2(-0.5f * e, e)})
        points.push_back(nearCorner);
    for (const auto& surface : propertySurfaces())
        for (auto method : test::kMethods)
            for (bool supplied : {true, false}) {
                INFO(surface.name << ", method " << int(method) << (supplied ? ", supplied" : ", computed"));
                const auto field = NormalField::build(supplied ? surface.mesh.view() : surface.mesh.viewWithoutNormals(),
                                                      {method, {}, surface.creaseAngleDegrees});
                bool allUnit = true;
                double lowest = 1.0;  // the smallest cosine to the face's own normal
                for (std::uint32_t f = 0; f < field.faceCount(); ++f) {
                    const glm::dvec3 ng = test::faceNormal(surface.mesh, f);
                    for (const glm::vec2 at : points) {
                        const glm::vec3 n = field.evaluateNormal(f, at);
                        allUnit = allUnit && test::isUnit(n);
                        lowest = std::min(lowest, glm::dot(glm::dvec3(n), ng));
                    }
                }
                CHECK(allUnit);
                CHECK(lowest >= -1e-6);
            }
}

// Beside a sliver (height 1e-7) the cubic's cross derivative across the shared edge is huge, and
// so is the correction that matches it (|V| about 4e6): 1e-6 beyond that edge its term, about
// 1e-6 V with the sign of the outside weight, sent the normal below the face (z = -0.9999 for
// some apex normals) until such faces took the clamping path (docs/method.md, section 10).
TEST_CASE("Cubic: beside a sliver, points 1e-6 beyond the shared edge stay on the counter-clockwise side", "[cubic][properties]") {
    double lowest = 1.0;
    for (int a = 0; a < 24; ++a)
        for (int b = 1; b < 12; ++b) {
            const double theta = a * 2.0 * 3.14159265358979 / 24.0, phi = b * 3.14159265358979 / 24.0;
            const glm::vec3 apex(float(std::sin(phi) * std::cos(theta)), float(std::sin(phi) * std::sin(theta)), float(std::cos(phi)));
            const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1e-7f, 0}};
            const std::vector<glm::vec3> normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, apex};
            const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {1, 0, 3}};
            const NormalField field = NormalField::build({positions, triangles, normals}, {Method::Cubic});
            for (int i = 1; i < 64; ++i) lowest = std::min(lowest, double(field.evaluateNormal(0, {float(i) / 64.0f, -1e-6f}).z));
        }
    CHECK(lowest >= 0.0);
}

TEST_CASE("PN and Phong: continuous across smooth edges and equal to the vertex normals", "[pn][phong][properties]") {
    for (const auto& surface : propertySurfaces())
        for (Method method : {Method::Phong, Method::PN}) {
            INFO(surface.name << ", method " << int(method));
            const auto field = NormalField::build(surface.mesh.view(), {method, {}, surface.creaseAngleDegrees});
            double jump = 0.0, atVertex = 0.0;
            for (const auto& e : suite::smoothEdges(surface.mesh, {}, surface.creaseAngleDegrees)) {
                for (float t = 0.0f; t <= 1.0f; t += 0.0625f)
                    jump = std::max(jump, degreesBetween(
                        field.evaluateNormal(e.face[0], test::edgeBarycentric(e.from[0], e.to[0], t)),
                        field.evaluateNormal(e.face[1], test::edgeBarycentric(e.from[1], e.to[1], t))));
            }
            for (std::uint32_t f = 0; f < field.faceCount(); ++f)
                for (int k = 0; k < 3; ++k)
                    atVertex = std::max(atVertex, degreesBetween(field.evaluateNormal(f, test::cornerBarycentric(k)),
                                                                 surface.mesh.normals[surface.mesh.triangles[f][k]]));
            CHECK(jump <= 1e-4);
            CHECK(atVertex <= 1e-4);
        }
}

TEST_CASE("evaluateNormals: equals evaluateNormal bit for bit in any order, and an empty batch writes nothing", "[batch]") {
    suite::Surface sphere = suite::uvSphere(16, 8);
    std::swap(sphere.mesh.triangles[40][1], sphere.mesh.triangles[40][2]);  // a clamped face
    std::uint64_t seed = 11;
    for (const Mesh& mesh : {sphere.mesh, suite::torus(48, 12).mesh})
        for (Method method : test::kMethods)
            for (bool supplied : {true, false}) {
                INFO("method " << int(method) << (supplied ? ", supplied" : ""));
                const auto field = NormalField::build(supplied ? mesh.view() : mesh.viewWithoutNormals(), {method});
                // An odd count: the batch kernels work on pairs and have a tail.
                std::vector<Hit> hits = suite::uniformFaceHits(field.faceCount(), 1003, seed++);
                for (bool sorted : {false, true}) {
                    if (sorted) std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.face < b.face; });
                    std::vector<glm::vec3> normals(hits.size());
                    field.evaluateNormals(hits, normals);
                    std::size_t differing = 0;
                    for (std::size_t i = 0; i < hits.size(); ++i)
                        if (normals[i] != field.evaluateNormal(hits[i].face, hits[i].barycentric)) ++differing;
                    CHECK(differing == 0);
                }
            }
    // An empty batch writes nothing, on a built field and on an empty one.
    const glm::vec3 sentinel(7.0f);
    std::vector<glm::vec3> untouched(1, sentinel);
    NormalField::build(suite::icosphere(1).mesh.view()).evaluateNormals({}, std::span(untouched).first(0));
    NormalField().evaluateNormals({}, std::span(untouched).first(0));
    CHECK(untouched[0] == sentinel);
}
