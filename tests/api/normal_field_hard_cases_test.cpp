// Hard cases: degenerate and broken geometry builds and evaluates to finite unit normals with the
// documented fallbacks; extreme offsets and scales change nothing but rounding; the crease angle
// decides at its threshold.

#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

// Every method, every face, a grid over the closed triangle: finite and unit.
bool allFiniteUnit(const MeshView& view, float crease = 180.0f) {
    for (Method method : test::kMethods) {
        const auto field = NormalField::build(view, {method, VertexWeighting::Angle, crease});
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (const glm::vec2 at : test::closedTriangleGrid(6))
                if (!test::isUnit(field.evaluateNormal(f, at))) return false;
    }
    return true;
}

// A curved strip of quads on z = x^2/4 (a cylinder-like sheet), two triangles per quad.
Mesh curvedSheet(int n) {
    Mesh mesh;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = -1.0f + 2.0f * i / n, y = -1.0f + 2.0f * j / n;
            mesh.positions.push_back({x, y, 0.25f * x * x});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({a, c, d});
        }
    return mesh;
}

}  // namespace

TEST_CASE("Hard cases: zero-area triangles are valid and evaluate finite", "[hard cases]") {
    Mesh mesh = curvedSheet(4);
    const auto n = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(0.5f * (mesh.positions[0] + mesh.positions[1]));  // on edge 0-1
    mesh.positions.push_back(mesh.positions[7]);                                // coincident with 7
    mesh.triangles.push_back({0, 1, n});                                        // collinear
    mesh.triangles.push_back({7, n + 1, 8});                                    // two coincident points
    mesh.triangles.push_back({3, 3, 3});                                        // one point
    mesh.triangles.push_back({5, 6, 5});                                        // repeated index
    CHECK(allFiniteUnit(mesh.view()));

    // A degenerate face does not disturb its neighbours, whatever the method: they shade as
    // without it (its edges have no direction to fit, its corners no angle to weight).
    const Mesh clean = curvedSheet(4);
    for (Method method : test::kMethods) {
        CAPTURE(toString(method));
        const Options options{.method = method};
        const auto withDegenerate = NormalField::build(mesh.view(), options);
        const auto without = NormalField::build(clean.view(), options);
        double worst = 0.0;
        for (std::uint32_t f = 0; f < clean.triangles.size(); ++f)
            for (const glm::vec2 at : test::closedTriangleGrid(4))
                worst = std::max(worst, degreesBetween(withDegenerate.evaluateNormal(f, at), without.evaluateNormal(f, at)));
        CHECK(worst <= 1e-4);
    }
}

TEST_CASE("Hard cases: slivers keep their own geometric normal, far from the origin and tilted", "[hard cases]") {
    // A sliver of height `thin` (relative to its unit base) on a strip of ordinary faces, in a
    // tilted frame and at an offset, so that its edges' float cross product is not exact: its
    // normal comes from the double-precision one, every method stays on its side.
    const glm::dvec3 x = glm::normalize(glm::dvec3(0.8, 0.36, 0.48)), y = glm::normalize(glm::cross(glm::dvec3(0, 0, 1), x));
    for (const double thin : {1e-2, 1e-4, 1e-6})
        for (const double offset : {0.0, 1e3}) {
            INFO("height " << thin << ", offset " << offset);
            auto at = [&](double u, double v, double w) {
                return glm::vec3(glm::dvec3(offset, 0.5 * offset, 0.0) + u * x + v * y + w * glm::cross(x, y));
            };
            Mesh mesh;
            mesh.positions = {at(0, 0, 0), at(1, 0, 0), at(0.5, thin, 0), at(0.5, -1, 0.2), at(0.5, 1, 0.3)};
            mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {2, 1, 4}, {0, 2, 4}};
            const glm::dvec3 sliver = test::faceNormal(mesh, 0);
            REQUIRE(glm::length(sliver) > 0.5);  // not degenerate by the library's 1e-12 rule
            CHECK(allFiniteUnit(mesh.view()));
            for (Method method : test::kMethods) {
                INFO(toString(method));
                const auto field = NormalField::build(mesh.viewWithoutNormals(), {method});
                double worstFlat = 0.0, lowest = 1.0;
                for (const glm::vec2 uv : test::closedTriangleGrid(6)) {
                    const glm::dvec3 n(field.evaluateNormal(0, uv));
                    worstFlat = std::max(worstFlat, degreesBetween(n, sliver));
                    lowest = std::min(lowest, glm::dot(n, sliver));
                }
                if (method == Method::Flat) CHECK(worstFlat <= 1e-4);  // float rounding of the result only
                CHECK(lowest >= -1e-6);
            }
        }
}

TEST_CASE("Hard cases: a fin whose face normals cancel falls back to its face normals", "[hard cases]") {
    // Two triangles folded onto each other along edge 0-1: dihedral 180 degrees, smooth at the
    // default crease angle, so the vertex normals of 0 and 1 would be zero.
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, 1, 0}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
    CHECK(allFiniteUnit(mesh.view()));
    for (Method method : test::kMethods) {
        const auto field = NormalField::build(mesh.view(), {method});
        for (const glm::vec2 at : test::closedTriangleGrid(6)) {
            CHECK(degreesBetween(field.evaluateNormal(0, at), {0, 0, 1}) < 1e-4);
            CHECK(degreesBetween(field.evaluateNormal(1, at), {0, 0, -1}) < 1e-4);
        }
    }
}

TEST_CASE("Hard cases: nothing is smoothed across a non-manifold edge: every page of a book is flat",
          "[hard cases]") {
    // Three faces on edge 0-1 (a book with three pages), each page also has boundary edges: each
    // corner is a fan of its own, so every method and weighting gives each page its face normal
    // (to float rounding in the kernels: PN's reaches 2.5e-4 degrees).
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5f}, {-0.5f, 0.8f, 0.5f}, {-0.5f, -0.8f, 0.5f}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    CHECK(allFiniteUnit(mesh.view()));
    for (Method method : test::kMethods)
        for (VertexWeighting weighting : {VertexWeighting::Uniform, VertexWeighting::Area, VertexWeighting::Angle}) {
            INFO(toString(method) << ", " << toString(weighting));
            const auto field = NormalField::build(mesh.view(), {method, weighting});
            double worst = 0.0;
            for (std::uint32_t f = 0; f < 3; ++f)
                for (const glm::vec2 uv : test::closedTriangleGrid(6))
                    worst = std::max(worst, degreesBetween(field.evaluateNormal(f, uv), test::faceNormal(mesh, f)));
            CHECK(worst <= 1e-3);
        }
}

TEST_CASE("Hard cases: a flipped face stays on its own counter-clockwise side", "[hard cases]") {
    suite::Surface sphere = suite::uvSphere(16, 8);
    const std::uint32_t flipped = 40;
    std::swap(sphere.mesh.triangles[flipped][1], sphere.mesh.triangles[flipped][2]);
    for (Method method : test::kMethods)
        for (bool supplied : {false, true}) {
            INFO("method " << int(method) << (supplied ? ", supplied normals" : ", computed normals"));
            const auto field = NormalField::build(supplied ? sphere.mesh.view() : sphere.mesh.viewWithoutNormals(),
                                                  {method});
            const glm::dvec3 ng = test::faceNormal(sphere.mesh, flipped);
            double lowest = 1.0;
            for (const glm::vec2 at : test::closedTriangleGrid(8)) {
                const glm::vec3 n = field.evaluateNormal(flipped, at);
                CHECK(test::isUnit(n));
                lowest = std::min(lowest, glm::dot(glm::dvec3(n), ng));
            }
            CHECK(lowest >= -1e-6);
        }
}

TEST_CASE("Hard cases: an offset of 1e5 and a scale of 1e-5 change nothing but rounding", "[hard cases]") {
    const suite::Surface base = suite::torus(24, 8);
    for (bool offset : {true, false}) {
        Mesh moved = base.mesh;
        for (auto& p : moved.positions) p = offset ? 100.0f * p + glm::vec3(1e5f) : 1e-5f * p;
        // Offset: the moved mesh shifted back, exactly (float positions near 1e5 are multiples of
        // 1/128, and so are the differences); nothing in the build depends on where the mesh is.
        // Scale: the torus itself, which the build sees at another size only.
        Mesh reference = offset ? moved : base.mesh;
        if (offset)
            for (auto& p : reference.positions) p -= glm::vec3(1e5f);
        INFO((offset ? "offset 1e5 (torus scaled to R = 100)" : "scaled by 1e-5"));
        for (Method method : test::kMethods) {
            INFO(toString(method));
            const auto a = NormalField::build(moved.viewWithoutNormals(), {method});
            const auto b = NormalField::build(reference.viewWithoutNormals(), {method});
            double worst = 0.0;
            for (std::uint32_t f = 0; f < a.faceCount(); ++f)
                for (const glm::vec2 at : test::closedTriangleGrid(4))
                    worst = std::max(worst, degreesBetween(a.evaluateNormal(f, at), b.evaluateNormal(f, at)));
            CHECK(worst <= (offset ? 0.0 : 1e-3));
        }
    }
}

TEST_CASE("Hard cases: a 64-triangle fan around one vertex", "[hard cases]") {
    Mesh mesh;
    mesh.positions.push_back({0, 0, 0});
    for (int i = 0; i < 64; ++i) {
        const float phi = 2.0f * std::numbers::pi_v<float> * i / 64;
        mesh.positions.push_back({std::cos(phi), std::sin(phi), -0.3f});
    }
    for (std::uint32_t i = 0; i < 64; ++i) mesh.triangles.push_back({0, 1 + i, 1 + (i + 1) % 64});
    CHECK(allFiniteUnit(mesh.view()));
    const auto field = NormalField::build(mesh.view());
    for (std::uint32_t f = 0; f < 64; ++f) CHECK(degreesBetween(field.evaluateNormal(f, {0, 0}), {0, 0, 1}) < 1e-3);
    for (const auto& e : suite::sharedEdges(mesh))
        for (float t = 0.0f; t <= 1.0f; t += 0.125f)
            CHECK(degreesBetween(field.evaluateNormal(e.face[0], test::edgeBarycentric(e.from[0], e.to[0], t)),
                                 field.evaluateNormal(e.face[1], test::edgeBarycentric(e.from[1], e.to[1], t))) <= 1e-4);
}

TEST_CASE("Hard cases: 1e5 seeded random hits per mesh are finite and unit", "[hard cases][random]") {
    std::vector<suite::Surface> surfaces = {suite::uvSphere(32, 16), suite::icosphere(1), suite::torus(48, 12),
                                            suite::planarLattice(6), suite::cube(2),      suite::cone(32),
                                            suite::ellipsoid(32, 16), suite::cylinder(24, 8)};
    std::uint64_t seed = 20261213;
    for (const auto& surface : surfaces)
        for (Method method : test::kMethods) {
            INFO(surface.name << ", method " << int(method));
            const auto field = NormalField::build(surface.mesh.viewWithoutNormals(), {method, {}, surface.creaseAngleDegrees});
            std::size_t bad = 0;
            for (const Hit& h : suite::uniformFaceHits(field.faceCount(), 100000, seed++))
                if (!test::isUnit(field.evaluateNormal(h.face, h.barycentric))) ++bad;
            CHECK(bad == 0);
        }
}

TEST_CASE("shadowRayOrigin: lifts the hit onto the smooth surface, never below the face", "[shadow terminator]") {
    const suite::Surface sphere = suite::uvSphere(16, 8);
    for (Method method : test::kMethods) {
        INFO("method " << int(method));
        const auto field = NormalField::build(sphere.mesh.view(), {method});
        double closer = 0.0, total = 0.0;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f) {
            const auto& t = sphere.mesh.triangles[f];
            const glm::vec3 p0 = sphere.mesh.positions[t[0]], p1 = sphere.mesh.positions[t[1]], p2 = sphere.mesh.positions[t[2]];
            const glm::dvec3 ng = test::faceNormal(sphere.mesh, f);
            for (int k = 0; k < 3; ++k) {
                // At a vertex there is nothing to lift.
                const glm::vec3 at = field.shadowRayOrigin(f, test::cornerBarycentric(k), p0, p1, p2);
                CHECK(glm::length(at - sphere.mesh.positions[t[k]]) <= 1e-6f);
                if (method != Method::Flat)
                    CHECK(degreesBetween(field.vertexNormal(f, k), field.evaluateNormal(f, test::cornerBarycentric(k))) < 1e-4);
            }
            for (const glm::vec2 uv : test::closedTriangleGrid(4)) {
                const glm::vec3 p = (1.0f - uv.x - uv.y) * p0 + uv.x * p1 + uv.y * p2;
                const glm::vec3 lifted = field.shadowRayOrigin(f, uv, p0, p1, p2);
                CHECK(glm::dot(glm::dvec3(lifted - p), ng) >= -1e-7);
                if (method == Method::Flat) CHECK(glm::length(lifted - p) <= 1e-6f);
                // Hanika's offset, written out from the field's vertex normals:
                // p + sum_i w_i max(0, (P_i - p).n_i) n_i.
                const double w[3] = {1.0 - double(uv.x) - double(uv.y), uv.x, uv.y};
                const glm::dvec3 corners[3] = {glm::dvec3(p0), glm::dvec3(p1), glm::dvec3(p2)};
                glm::dvec3 expected(p);
                for (int k = 0; k < 3; ++k) {
                    const glm::dvec3 n(field.vertexNormal(f, k));
                    expected += w[k] * std::max(0.0, glm::dot(corners[k] - glm::dvec3(p), n)) * n;
                }
                CHECK(glm::length(glm::dvec3(lifted) - expected) <= 1e-6);
                // Inside the face the flat point lies inside the sphere; the lift brings it closer.
                if (uv.x > 0.0f && uv.y > 0.0f && uv.x + uv.y < 1.0f) {
                    total += 1.0;
                    if (std::abs(glm::length(lifted) - 1.0f) < std::abs(glm::length(p) - 1.0f)) closer += 1.0;
                }
            }
        }
        if (method != Method::Flat) CHECK(closer == total);
    }
}

TEST_CASE("shadowRayOrigin: a face wider than float's range gets a finite origin above it", "[shadow terminator]") {
    // Vertices 6e38 apart: their differences overflow float (found by fuzz_build_field).
    const std::vector<glm::vec3> positions = {{-3e38f, 0.0f, 0.0f}, {3e38f, 0.0f, 0.0f}, {0.0f, 3e38f, 0.0f}};
    const std::vector<glm::uvec3> triangles = {{0, 1, 2}};
    const std::vector<glm::vec3> normals(3, glm::vec3(0.6f, 0.0f, 0.8f));  // tilted, above the face
    const NormalField field = NormalField::build({positions, triangles, normals}, {Method::Phong});
    for (const glm::vec2 uv : {glm::vec2(0.001f, 0.0f), glm::vec2(-1e-6f, 0.0f), glm::vec2(0.0f), glm::vec2(0.3f, 0.3f)}) {
        INFO("at (" << uv.x << ", " << uv.y << ")");
        const glm::vec3 o = field.shadowRayOrigin(0, uv, positions[0], positions[1], positions[2]);
        CHECK((std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z)));
        CHECK(o.z >= -1e-5f * 3e38f);  // a point 1e-6 outside has a negative weight: a little below
    }
    CHECK(field.shadowRayOrigin(0, {0.0f, 0.0f}, positions[0], positions[1], positions[2]) == positions[0]);
}

TEST_CASE("Crease angle: an edge half a degree sharper than the threshold is hard, half a degree smoother is smooth",
          "[hard cases][creases]") {
    for (const double dihedral : {10.0, 40.0, 120.0}) {
        // Two faces hinged on the edge (0, 0, 0)-(1, 0, 0), their normals `dihedral` degrees apart.
        const double a = dihedral * std::numbers::pi / 180.0;
        Mesh mesh;
        mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -float(std::cos(a)), -float(std::sin(a))}};
        mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
        REQUIRE(degreesBetween(test::faceNormal(mesh, 0), test::faceNormal(mesh, 1)) == Approx(dihedral).margin(1e-3));
        for (const double offset : {0.5, -0.5}) {
            const float crease = float(dihedral + offset);
            INFO("dihedral " << dihedral << ", crease " << crease);
            for (Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
                const auto field = NormalField::build(mesh.viewWithoutNormals(), {method, {}, crease});
                // Vertex 0 is corner 0 of face 0 and corner 1 of face 1.
                const double apart = degreesBetween(field.vertexNormal(0, 0), field.vertexNormal(1, 1));
                if (offset > 0)
                    CHECK(apart <= 1e-4);  // smooth: one vertex normal
                else
                    CHECK(apart == Approx(dihedral).margin(1e-3));  // hard: each face its own
            }
        }
    }
}

TEST_CASE("Crease angle with supplied normals: decides the hard edges of the detail, splits no normal",
          "[hard cases][creases]") {
    // A roof: two curved sheets meeting at a ridge along y with a 40-degree dihedral, one
    // supplied normal per vertex (smooth across the ridge). docs/method.md, section 2: the crease
    // angle cannot split a supplied normal, but it still decides which edges are hard for the
    // edge detail, so BSpline's stencils stop at a hard ridge and Phong and PN do not change.
    const double slope = std::tan(20.0 * std::numbers::pi / 180.0);
    Mesh mesh;
    const int n = 6;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double px = -1.0 + 2.0 * i / n, py = -1.0 + 2.0 * j / n;
            mesh.positions.push_back(glm::vec3(px, py, -slope * std::abs(px) + 0.1 * py * py));
            mesh.normals.push_back(glm::normalize(glm::vec3(0.3 * px, -0.2 * py, 1.0)));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            // Split each quad along the diagonal that keeps the ridge (x = 0) an edge line.
            if (i < n / 2) mesh.triangles.insert(mesh.triangles.end(), {{a, b, d}, {b, c, d}});
            else mesh.triangles.insert(mesh.triangles.end(), {{a, b, c}, {a, c, d}});
        }
    auto values = [&](Method method, float crease) {
        const auto field = NormalField::build(mesh.view(), {method, {}, crease});
        std::vector<glm::vec3> normals;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f) {
            for (int k = 0; k < 3; ++k)  // the supplied normal at every corner, whatever the crease
                CHECK(degreesBetween(field.vertexNormal(f, k), mesh.normals[mesh.triangles[f][k]]) <= 1e-5);
            for (const glm::vec2 uv : test::closedTriangleGrid(4)) normals.push_back(field.evaluateNormal(f, uv));
        }
        return normals;
    };
    for (Method method : {Method::Phong, Method::PN}) {
        INFO(toString(method));
        CHECK(values(method, 30.0f) == values(method, 180.0f));
    }
    // The ridge is smooth at 45 degrees (40 < 45): the same field as at 180; hard at 30.
    const auto smooth = values(Method::BSpline, 180.0f);
    CHECK(values(Method::BSpline, 45.0f) == smooth);
    // Only the stencils of edges that end on the ridge change: faces with a ridge vertex differ
    // by far more than rounding; the others only by the 16-bit storage of their details, whose
    // scale is shared by the whole field (docs/method.md, section 7; measured 2.7e-5 degrees).
    const auto hard = values(Method::BSpline, 30.0f);
    REQUIRE(hard.size() == smooth.size());
    const std::size_t perFace = test::closedTriangleGrid(4).size();
    double nearRidge = 0.0, awayFromRidge = 0.0;
    for (std::size_t i = 0; i < hard.size(); ++i) {
        const glm::uvec3 t = mesh.triangles[i / perFace];
        const bool touchesRidge = t[0] % (n + 1) == n / 2 || t[1] % (n + 1) == n / 2 || t[2] % (n + 1) == n / 2;
        double& largest = touchesRidge ? nearRidge : awayFromRidge;
        largest = std::max(largest, degreesBetween(hard[i], smooth[i]));
    }
    CHECK(nearRidge > 1e-2);
    CHECK(awayFromRidge <= 1e-4);
}
