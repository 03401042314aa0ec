// Hard cases: degenerate and broken geometry builds and evaluates to finite unit normals with the
// documented fallbacks; extreme offsets and scales change nothing but rounding; the crease angle
// decides at its threshold.

#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

constexpr Method kMethods[] = {Method::Flat, Method::Phong, Method::BSpline, Method::PN};

// Every method, every face, a grid over the closed triangle: finite and unit.
bool allFiniteUnit(const MeshView& view, float crease = 180.0f) {
    for (Method method : kMethods) {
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

    // A degenerate face does not disturb its neighbours: they shade as without it.
    const Mesh clean = curvedSheet(4);
    const auto withDegenerate = NormalField::build(mesh.view());
    const auto without = NormalField::build(clean.view());
    double worst = 0.0;
    for (std::uint32_t f = 0; f < clean.triangles.size(); ++f)
        for (const glm::vec2 at : test::closedTriangleGrid(4))
            worst = std::max(worst, degreesBetween(withDegenerate.evaluateNormal(f, at), without.evaluateNormal(f, at)));
    CHECK(worst <= 1e-4);
}

TEST_CASE("Hard cases: slivers keep their own geometric normal", "[hard cases]") {
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1e-6f, 0}, {0.5f, -1.0f, 0.2f}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
    CHECK(allFiniteUnit(mesh.view()));
    const auto flat = NormalField::build(mesh.view(), {Method::Flat});
    CHECK(degreesBetween(flat.evaluateNormal(0, {0.2f, 0.2f}), {0, 0, 1}) < 1e-3);
}

TEST_CASE("Hard cases: a fin whose face normals cancel falls back to its face normals", "[hard cases]") {
    // Two triangles folded onto each other along edge 0-1: dihedral 180 degrees, smooth at the
    // default crease angle, so the vertex normals of 0 and 1 would be zero.
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, 1, 0}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
    CHECK(allFiniteUnit(mesh.view()));
    for (Method method : kMethods) {
        const auto field = NormalField::build(mesh.view(), {method});
        for (const glm::vec2 at : test::closedTriangleGrid(6)) {
            CHECK(degreesBetween(field.evaluateNormal(0, at), {0, 0, 1}) < 1e-4);
            CHECK(degreesBetween(field.evaluateNormal(1, at), {0, 0, -1}) < 1e-4);
        }
    }
}

TEST_CASE("Hard cases: non-manifold and boundary edges", "[hard cases]") {
    // Three faces on edge 0-1 (a book with three pages), each page also has boundary edges.
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5f}, {-0.5f, 0.8f, 0.5f}, {-0.5f, -0.8f, 0.5f}};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    CHECK(allFiniteUnit(mesh.view()));
    // Nothing is smoothed across a non-manifold edge: each page is flat.
    const auto field = NormalField::build(mesh.view());
    for (std::uint32_t f = 0; f < 3; ++f)
        CHECK(degreesBetween(field.evaluateNormal(f, {0.3f, 0.3f}), test::faceNormal(mesh, f)) < 1e-4);
}

TEST_CASE("Hard cases: a flipped face stays on its own counter-clockwise side", "[hard cases]") {
    suite::Surface sphere = suite::uvSphere(16, 8);
    const std::uint32_t flipped = 40;
    std::swap(sphere.mesh.triangles[flipped][1], sphere.mesh.triangles[flipped][2]);
    for (Method method : kMethods)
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
        for (Method method : kMethods) {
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
        for (Method method : kMethods) {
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
    for (Method method : kMethods) {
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
            for (Method method : {Method::Phong, Method::PN, Method::BSpline}) {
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
