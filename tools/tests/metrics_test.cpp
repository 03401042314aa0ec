// The suite's metrics (tools/suite/metrics.hpp) on hand-built cases whose answers follow from their
// definitions in docs/evaluation.md, section 2: angles of known directions, the statistics of known
// error lists, which edges count as smooth, the C0 jump and the vertex spread of fields with known
// disagreements, and the cross-edge kink of fields with known one-sided derivatives.

#include "metrics.hpp"
#include "surfaces.hpp"
#include "tools_test_support.hpp"

#include <bsnormal/bsnormal.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

using namespace bsnormal;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using tools_test::pointOf;

namespace {

constexpr double kPi = std::numbers::pi;
double radians(double degrees) { return degrees * kPi / 180.0; }

/// The direction at `degrees` from +x towards +y.
glm::dvec3 inPlane(double degrees) { return {std::cos(radians(degrees)), std::sin(radians(degrees)), 0.0}; }

/// +z turned by `degrees` about the x axis (towards -y).
glm::vec3 tiltedUp(double degrees) {
    return glm::vec3(glm::dvec3(0.0, -std::sin(radians(degrees)), std::cos(radians(degrees))));
}

/// Two triangles on the edge from vertex 0 = (0, 0, 0) to vertex 1 = (0, 1, 0), wound consistently.
/// Face 0 lies in the plane z = 0 on the side x < 0, normal +z; face 1 is turned about the edge by
/// `degrees` (0: coplanar, on the side x > 0), normal (-sin b, 0, cos b): the face normals are
/// `degrees` apart, the dihedral angle as the suite defines it. Both third corners are at distance 1
/// from the edge, their feet on it at y = 0.25 and y = 0.7, not at an end, so "straight into the face"
/// differs from "towards the third corner". At 0 and 90 degrees every coordinate is exact.
Mesh hinge(double degrees) {
    const double b = radians(degrees);
    const glm::dvec3 third = degrees == 90.0 ? glm::dvec3(0.0, 0.7, 1.0) : glm::dvec3(std::cos(b), 0.7, std::sin(b));
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {0, 1, 0}, {-1, 0.25, 0}, glm::vec3(third)};
    mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
    return mesh;
}

/// A pyramid's open fan: apex 0 at (0, 0, 1/2), rim 1..4 at (1, 0, 0), (0, 1, 0), (-1, 0, 0),
/// (0, -1, 0), faces {0, i, i + 1} with the apex as corner 0. Face f's normal is proportional to
/// (+-1/2, +-1/2, 1): opposite faces are acos(1/3) apart, neighbours acos(2/3). The apex's four edges
/// are shared; each rim vertex has two boundary edges.
Mesh pyramidFan() {
    Mesh mesh;
    mesh.positions = {{0, 0, 0.5f}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
    return mesh;
}

NormalField flat(const Mesh& mesh) { return NormalField::build(mesh.view(), {Method::Flat}); }

suite::Evaluator of(const NormalField& field) {
    return [&field](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); };
}

// The one-sided derivative the kink takes: the second-order difference (-3 n(0) + 4 n(h) - n(2h)) / 2h
// with h = 2% of the edge. For n = (sin ks, 0, cos ks) (a normal turning at k radians per unit length
// as it leaves the edge) Taylor series give, to O(h^4):
//   x: (4 sin kh - sin 2kh) / 2h = k (1 + (kh)^2 / 3),   z: (-3 + 4 cos kh - cos 2kh) / 2h = -k^4 h^3 / 4.
constexpr double kStep = 0.02;  // h on the hinge, whose edge has length 1
double turningX(double k) { return k * (1.0 + (k * kStep) * (k * kStep) / 3.0); }
double turningZ(double k) { return -std::pow(k, 4) * std::pow(kStep, 3) / 4.0; }

}  // namespace

// ---- Angles and the error statistics (evaluation.md, sections 1 and 2.3) --------------------------

TEST_CASE("Metrics: the angular error of the same, a perpendicular and the opposite direction is 0, 90 and 180 degrees",
          "[metrics]") {
    const std::vector<suite::SurfaceHit> hits(3, suite::SurfaceHit{0, {0.0f, 0.0f}, {}});
    const std::vector<glm::dvec3> truths = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
    const suite::Evaluator alongX = [](std::uint32_t, glm::vec2) { return glm::vec3(1, 0, 0); };
    const suite::ErrorStats stats = suite::angularError(hits, alongX, truths);
    CHECK_THAT(stats.mean, WithinAbs(90.0, 1e-12));
    CHECK_THAT(stats.max, WithinAbs(180.0, 1e-12));
    CHECK_THAT(stats.p95, WithinAbs(180.0, 1e-12));  // floor(0.95 * 3) = 2: the largest of three
    // One at a time: each error is the angle itself.
    for (std::size_t i = 0; i < 3; ++i) {
        const suite::ErrorStats one = suite::angularError(std::span(hits).first(1), alongX, std::span(truths).subspan(i, 1));
        CHECK_THAT(one.max, WithinAbs(90.0 * double(i), 1e-12));
        CHECK(one.mean == one.max);
        CHECK(one.p95 == one.max);
    }
}

TEST_CASE("Metrics: the angular error does not depend on the lengths of the normals", "[metrics]") {
    const std::vector<suite::SurfaceHit> hits(1, suite::SurfaceHit{0, {0.0f, 0.0f}, {}});
    const std::vector<glm::dvec3> truths = {{0.0, 3.0, 3.0}};  // 45 degrees from +y, not unit
    const suite::Evaluator longY = [](std::uint32_t, glm::vec2) { return glm::vec3(0, 0.25f, 0); };
    CHECK_THAT(suite::angularError(hits, longY, truths).max, WithinAbs(45.0, 1e-12));
}

TEST_CASE("Metrics: the angular error resolves angles of 1e-9 radians, where acos of the dot product gives 0",
          "[metrics]") {
    const double a = 1e-9;  // radians
    const std::vector<suite::SurfaceHit> hits(1, suite::SurfaceHit{0, {0.0f, 0.0f}, {}});
    const suite::Evaluator alongX = [](std::uint32_t, glm::vec2) { return glm::vec3(1, 0, 0); };
    const glm::dvec3 near(std::cos(a), std::sin(a), 0.0), nearOpposite(-std::cos(a), std::sin(a), 0.0);
    // The check has teeth: cos(1e-9) is 1 - 5e-19, which rounds to 1 in double.
    REQUIRE(std::acos(glm::dot(near, glm::dvec3(1, 0, 0))) == 0.0);
    const double expected = a * 180.0 / kPi;  // 5.73e-8 degrees
    CHECK_THAT(suite::angularError(hits, alongX, std::vector{near}).max, WithinRel(expected, 1e-9));
    // Near 180 degrees as well: 180 - 5.73e-8 (the double spacing at 180 is 2.8e-14).
    CHECK_THAT(suite::angularError(hits, alongX, std::vector{nearOpposite}).max, WithinAbs(180.0 - expected, 1e-12));
}

TEST_CASE("Metrics: mean, 95th percentile at floor(0.95 n) and maximum of the errors 0.5, 1, ..., n / 2, in any order",
          "[metrics]") {
    std::mt19937 rng(5);
    const suite::Evaluator alongX = [](std::uint32_t, glm::vec2) { return glm::vec3(1, 0, 0); };
    for (std::size_t n = 1; n <= 200; ++n) {
        INFO("n = " << n);
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t(1));
        std::shuffle(order.begin(), order.end(), rng);
        const std::vector<suite::SurfaceHit> hits(n, suite::SurfaceHit{0, {0.0f, 0.0f}, {}});
        std::vector<glm::dvec3> truths;
        for (std::size_t k : order) truths.push_back(inPlane(0.5 * double(k)));  // error k / 2 degrees
        const suite::ErrorStats stats = suite::angularError(hits, alongX, truths);
        const std::size_t at = 95 * n / 100;  // floor(0.95 n) in integers; the sorted errors from 0
        CHECK_THAT(stats.mean, WithinAbs(0.25 * double(n + 1), 1e-9));
        CHECK_THAT(stats.p95, WithinAbs(0.5 * double(at + 1), 1e-9));
        CHECK_THAT(stats.max, WithinAbs(0.5 * double(n), 1e-9));
    }
}

TEST_CASE("Metrics: no hits give zero statistics rather than a division by zero", "[metrics]") {
    const suite::Evaluator alongX = [](std::uint32_t, glm::vec2) { return glm::vec3(1, 0, 0); };
    const suite::ErrorStats stats = suite::angularError({}, alongX, {});
    CHECK(stats.mean == 0.0);
    CHECK(stats.p95 == 0.0);
    CHECK(stats.max == 0.0);
}

TEST_CASE("Metrics: the truth is taken at each hit's point", "[metrics]") {
    const std::vector<suite::SurfaceHit> hits = {{0, {0.0f, 0.0f}, {1, 2, 3}}, {5, {0.5f, 0.5f}, {-4, 0, 0}}};
    const std::vector<glm::dvec3> truths = suite::truthAt(hits, [](const glm::dvec3& p) { return 2.0 * p; });
    REQUIRE(truths.size() == 2);
    CHECK(truths[0] == glm::dvec3(2, 4, 6));
    CHECK(truths[1] == glm::dvec3(-8, 0, 0));
}

TEST_CASE("Metrics: isUnit accepts unit vectors within its tolerance and rejects long, short, zero and non-finite ones",
          "[metrics]") {
    CHECK(suite::isUnit({1, 0, 0}));
    CHECK(suite::isUnit(glm::vec3(0.6f, 0.0f, 0.8f)));
    CHECK(suite::isUnit({1.000009f, 0, 0}));  // within 1e-5
    CHECK_FALSE(suite::isUnit({1.00002f, 0, 0}));
    CHECK_FALSE(suite::isUnit({0.99998f, 0, 0}));
    CHECK_FALSE(suite::isUnit({0, 0, 0}));
    CHECK_FALSE(suite::isUnit({std::numeric_limits<float>::quiet_NaN(), 0, 0}));
    CHECK_FALSE(suite::isUnit({std::numeric_limits<float>::infinity(), 0, 0}));
    CHECK(suite::isUnit({1.00002f, 0, 0}, 1e-4));
}

// ---- Which edges count (evaluation.md, section 2.4) -----------------------------------------------

TEST_CASE("Metrics: a shared edge names each face's corners of its smaller and its larger vertex", "[metrics]") {
    const auto edges = suite::sharedEdges(hinge(60.0));
    REQUIRE(edges.size() == 1);  // the other four edges have one face each
    const suite::EdgeSides& e = edges[0];
    CHECK(e.face[0] == 0);
    CHECK(e.face[1] == 1);
    // Face 0 = {0, 1, 2}: vertex 0 is corner 0, vertex 1 corner 1; face 1 = {1, 0, 3}: the reverse.
    CHECK(e.from[0] == 0);
    CHECK(e.to[0] == 1);
    CHECK(e.from[1] == 1);
    CHECK(e.to[1] == 0);
    CHECK(e.consistent());
}

TEST_CASE("Metrics: boundary and non-manifold edges are not shared edges", "[metrics]") {
    Mesh single;
    single.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    single.triangles = {{0, 1, 2}};
    CHECK(suite::sharedEdges(single).empty());

    // Three faces on the edge 0-1: it has no two sides. The fins' other edges have one face each.
    Mesh fins;
    fins.positions = {{0, 0, 0}, {0, 1, 0}, {-1, 0.5f, 0}, {1, 0.5f, 0}, {0, 0.5f, 1}};
    fins.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    CHECK(suite::sharedEdges(fins).empty());
    CHECK(suite::smoothEdges(fins, {}, 180.0f).empty());
}

TEST_CASE("Metrics: an edge whose faces run it the same way is shared but never smooth", "[metrics]") {
    Mesh flipped = hinge(0.0);
    flipped.triangles[1] = {0, 1, 3};  // face 1 now runs 0 -> 1, as face 0 does
    const auto edges = suite::sharedEdges(flipped);
    REQUIRE(edges.size() == 1);
    CHECK_FALSE(edges[0].consistent());
    CHECK(suite::smoothEdges(flipped, {}, 180.0f).empty());
    CHECK(suite::smoothEdges(hinge(0.0), {}, 180.0f).size() == 1);  // the same edge wound consistently
}

TEST_CASE("Metrics: an edge is smooth up to a dihedral angle equal to the crease angle and hard above it", "[metrics]") {
    const Mesh at60 = hinge(60.0), at90 = hinge(90.0);
    CHECK(suite::smoothEdges(at60, {}, 60.1f).size() == 1);
    CHECK(suite::smoothEdges(at60, {}, 59.9f).empty());
    // At 90 degrees the positions and face normals are exact: the edge is smooth at 90, hard below it.
    CHECK(suite::smoothEdges(at90, {}, 90.0f).size() == 1);
    CHECK(suite::smoothEdges(at90, {}, std::nextafter(90.0f, 0.0f)).empty());
    CHECK(suite::smoothEdges(hinge(150.0), {}, 180.0f).size() == 1);
}

TEST_CASE("Metrics: an edge is smooth only when both its faces are among the given faces", "[metrics]") {
    const Mesh mesh = hinge(30.0);
    const std::vector<std::uint32_t> both = {0, 1}, first = {0}, second = {1};
    CHECK(suite::smoothEdges(mesh, both, 180.0f).size() == 1);
    CHECK(suite::smoothEdges(mesh, {}, 180.0f).size() == 1);  // empty: every face
    CHECK(suite::smoothEdges(mesh, first, 180.0f).empty());
    CHECK(suite::smoothEdges(mesh, second, 180.0f).empty());
}

// ---- C0 jump and vertex spread (evaluation.md, section 2.4) ---------------------------------------

TEST_CASE("Metrics: the C0 jump of the flat field on two faces is their dihedral angle", "[metrics]") {
    // The library's flat normals are float face normals: a few float roundings (2^-24 = 6e-8 each)
    // from exact, 1e-5 degrees (1.7e-7 radians) covers them.
    for (double degrees : {0.0, 30.0, 60.0, 90.0, 150.0}) {
        INFO(degrees << " degrees");
        const Mesh mesh = hinge(degrees);
        const NormalField field = flat(mesh);
        const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
        REQUIRE(edges.size() == 1);
        CHECK_THAT(suite::continuityJump(mesh, edges, of(field)), WithinAbs(degrees, 1e-5));
    }
}

TEST_CASE("Metrics: the C0 jump of a field that is a function of the point is exactly zero, even across a fold",
          "[metrics]") {
    // Along the edge each face's weights are (1 - t, t, 0) in its own order, which name the same
    // point bit for bit, so the same normal.
    const Mesh mesh = hinge(60.0);
    const suite::Evaluator ofPoint = [&mesh](std::uint32_t f, glm::vec2 b) {
        const glm::dvec3 p = pointOf(mesh, f, b);
        return glm::vec3(glm::normalize(glm::dvec3(std::sin(3.0 * p.y), p.x, 1.0 + p.z)));
    };
    CHECK(suite::continuityJump(mesh, suite::smoothEdges(mesh, {}, 180.0f), ofPoint) == 0.0);
    CHECK(suite::continuityJump(mesh, {}, ofPoint) == 0.0);  // no edges: nothing jumps
}

TEST_CASE("Metrics: the C0 jump is the largest over nine points of the edge, its ends included, and misses a "
          "disagreement between those points",
          "[metrics]") {
    const Mesh mesh = hinge(0.0);
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    REQUIRE(edges.size() == 1);
    // Face 0 gives +z; face 1 gives +z turned by `disagreement(t)` degrees, t the weight of vertex 1
    // (the edge's larger vertex, corner 0 of face 1: weight 1 - u - v), so t runs from 0 at vertex 0.
    auto jumpOf = [&](auto disagreement) {
        const suite::Evaluator field = [&](std::uint32_t f, glm::vec2 b) {
            return f == 0 ? glm::vec3(0, 0, 1) : tiltedUp(disagreement(1.0 - double(b.x) - double(b.y)));
        };
        return suite::continuityJump(mesh, edges, field);
    };
    // Float outputs: 1e-5 degrees, as above.
    CHECK_THAT(jumpOf([](double t) { return 40.0 * t; }), WithinAbs(40.0, 1e-5));          // at the end t = 1
    CHECK_THAT(jumpOf([](double t) { return 40.0 * (1.0 - t); }), WithinAbs(40.0, 1e-5));  // at the end t = 0
    CHECK_THAT(jumpOf([](double t) { return 40.0 - 80.0 * std::abs(t - 0.5); }), WithinAbs(40.0, 1e-5));
    CHECK_THAT(jumpOf([](double t) { return 20.0 + 20.0 * std::sin(4.0 * kPi * t); }), WithinAbs(40.0, 1e-5));
    // A bump confined to 1/32 < t < 3/32, between the samples 0 and 1/8: missed.
    CHECK(jumpOf([](double t) { return t > 1.0 / 32 && t < 3.0 / 32 ? 40.0 : 0.0; }) == 0.0);
}

TEST_CASE("Metrics: the C0 jump is the largest over the edges", "[metrics]") {
    // The pyramid's fan, flat: its four shared edges are between neighbours, acos(2/3) apart.
    const Mesh mesh = pyramidFan();
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    REQUIRE(edges.size() == 4);
    const NormalField field = flat(mesh);
    CHECK_THAT(suite::continuityJump(mesh, edges, of(field)), WithinAbs(std::acos(2.0 / 3.0) * 180.0 / kPi, 1e-5));
    // Only face 0's normal changes: turned 10 degrees more away from face 1 (about their common edge's
    // direction, so the angle to face 1 grows by exactly 10; to face 3 it changes by at most 10).
    const glm::dvec3 n0 = glm::normalize(glm::dvec3(0.5, 0.5, 1.0)), n1 = glm::normalize(glm::dvec3(-0.5, 0.5, 1.0));
    const glm::dvec3 axis = glm::normalize(glm::cross(n1, n0));  // along the edge 0-2
    const double c = std::cos(radians(10.0)), s = std::sin(radians(10.0));
    const glm::dvec3 turned = c * n0 + s * glm::cross(axis, n0);  // n0 is perpendicular to the axis
    const suite::Evaluator bent = [&](std::uint32_t f, glm::vec2 b) {
        return f == 0 ? glm::vec3(turned) : field.evaluateNormal(f, b);
    };
    CHECK_THAT(suite::continuityJump(mesh, edges, bent), WithinAbs(std::acos(2.0 / 3.0) * 180.0 / kPi + 10.0, 1e-5));
}

TEST_CASE("Metrics: vertex spread is the largest angle from the first face's normal at a vertex to the others', "
          "at vertices whose edges are all smooth",
          "[metrics]") {
    const Mesh mesh = pyramidFan();
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    // The flat field: at the apex, face 0 against the opposite face 2, acos(1/3) = 70.53 degrees apart.
    const NormalField field = flat(mesh);
    CHECK_THAT(suite::vertexSpread(mesh, edges, of(field)), WithinAbs(std::acos(1.0 / 3.0) * 180.0 / kPi, 1e-5));
    // At the apex (corner 0 of every face) the faces give +z turned by 0, 40, -40 and 10 degrees: 40
    // from the first face's, though two of them are 80 apart. The rim vertices, each with two boundary
    // edges, do not count, however far their normals are.
    const double tilt[4] = {0.0, 40.0, -40.0, 10.0};
    const suite::Evaluator field2 = [&](std::uint32_t f, glm::vec2 b) {
        return b == glm::vec2(0.0f) ? tiltedUp(tilt[f]) : glm::vec3(0.0f, 0.0f, f % 2 ? 1.0f : -1.0f);
    };
    CHECK_THAT(suite::vertexSpread(mesh, edges, field2), WithinAbs(40.0, 1e-5));
    // With a crease angle below the apex's dihedral angles (acos(2/3) = 48.2 degrees) its edges are
    // hard, so no vertex has only smooth edges.
    const auto hard = suite::smoothEdges(mesh, {}, 45.0f);
    CHECK(hard.empty());
    CHECK(suite::vertexSpread(mesh, hard, field2) == 0.0);
    // A field with one normal per vertex spreads by nothing.
    const NormalField phong = NormalField::build(mesh.view(), {Method::Phong});
    CHECK(suite::vertexSpread(mesh, edges, of(phong)) <= 1e-5);
}

// ---- The cross-edge kink (evaluation.md, section 2.5) ---------------------------------------------

TEST_CASE("Metrics: the kink of a field constant in each face is zero, even where the faces fold", "[metrics]") {
    for (double degrees : {0.0, 60.0, 150.0}) {
        INFO(degrees << " degrees");
        const Mesh mesh = hinge(degrees);
        const NormalField field = flat(mesh);
        const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
        REQUIRE(edges.size() == 1);
        CHECK(suite::crossEdgeKink(mesh, edges, of(field)) <= 1e-12);  // (-3 n + 4 n - n) / 2h, rounded
    }
    CHECK(suite::crossEdgeKink(hinge(0.0), {}, [](const glm::dvec3&) { return glm::dvec3(0, 0, 1); }) == 0.0);
}

TEST_CASE("Metrics: the kink of a normal turning at k radians per unit length on one side of an edge is k",
          "[metrics]") {
    // Coplanar faces: w points to -x in face 0 and to +x in face 1. The normal is +z on face 0's side
    // and (sin kx, 0, cos kx) on face 1's: continuous, but its derivative jumps from 0 to k. The
    // suite's truth overload evaluates it in double, so the only difference from k is the one-sided
    // difference's own, k (kh)^2 / 3 (h = 0.02: 1.3e-4 relative), and that is what is checked.
    const Mesh mesh = hinge(0.0);
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    for (double k : {0.5, 1.0, 2.0}) {
        INFO("k = " << k);
        const auto oneSided = [k](const glm::dvec3& p) {
            return p.x <= 0.0 ? glm::dvec3(0, 0, 1) : glm::dvec3(std::sin(k * p.x), 0.0, std::cos(k * p.x));
        };
        const double kink = suite::crossEdgeKink(mesh, edges, oneSided);
        CHECK_THAT(kink, WithinRel(std::hypot(turningX(k), turningZ(k)), 1e-6));
        CHECK_THAT(kink, WithinRel(k, 1.4e-4 * k * k));  // the exact derivative, to (kh)^2 / 3
        // The edge's continuity is unaffected: a kink is not a jump.
        const suite::Evaluator field = [&](std::uint32_t f, glm::vec2 b) { return glm::vec3(oneSided(pointOf(mesh, f, b))); };
        CHECK(suite::continuityJump(mesh, edges, field) == 0.0);
        // Through the Evaluator (float barycentrics and float normals): each normal is rounded by up to
        // 2^-25 per component, which the difference scales by (3 + 4 + 1) / 2h = 200, 1e-5 at most.
        CHECK_THAT(suite::crossEdgeKink(mesh, edges, field), WithinAbs(kink, 2e-5));
    }
}

TEST_CASE("Metrics: the kink adds the two one-sided derivatives: a V-shaped field doubles, a smooth one cancels",
          "[metrics]") {
    const Mesh mesh = hinge(0.0);
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    const double k = 1.0;
    // (sin k|x|, 0, cos k|x|): both sides turn away from the edge the same way, 2k.
    const double v = suite::crossEdgeKink(mesh, edges, [k](const glm::dvec3& p) {
        return glm::dvec3(std::sin(k * std::abs(p.x)), 0.0, std::cos(k * std::abs(p.x)));
    });
    CHECK_THAT(v, WithinRel(2.0 * std::hypot(turningX(k), turningZ(k)), 1e-6));
    // The normals are normalized first: a length that grows away from the edge changes nothing.
    const double longer = suite::crossEdgeKink(mesh, edges, [k](const glm::dvec3& p) {
        return (1.0 + 3.0 * std::abs(p.x)) * glm::dvec3(std::sin(k * std::abs(p.x)), 0.0, std::cos(k * std::abs(p.x)));
    });
    CHECK_THAT(longer, WithinRel(v, 1e-12));
    // (sin kx, 0, cos kx): one derivative across the edge, so the sum is 0 up to the differences'
    // error: the x parts cancel exactly (sin is odd), the z parts add to -k^4 h^3 / 2 = -4e-6.
    const double smooth = suite::crossEdgeKink(mesh, edges, [k](const glm::dvec3& p) {
        return glm::dvec3(std::sin(k * p.x), 0.0, std::cos(k * p.x));
    });
    CHECK_THAT(smooth, WithinRel(2.0 * std::abs(turningZ(k)), 1e-3));
    CHECK(smooth < 1e-5);
}

TEST_CASE("Metrics: the kink's own error falls with the step squared: a field C2 across the edge but not C3 shows 16 times "
          "less at a quarter of the step, a true kink the same",
          "[metrics]") {
    const Mesh mesh = hinge(0.0);
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    // (x^3, 0, 1) on face 1's side, +z on face 0's: value, slope and curvature meet at the edge, so
    // a perfect estimate is 0; the difference gives (4 h^3 - 8 h^3) / 2h = -2 h^2 (in x; the
    // normalization's part is of order h^5), each point alike.
    const auto cubicSide = [](const glm::dvec3& p) { return glm::dvec3(p.x > 0.0 ? p.x * p.x * p.x : 0.0, 0.0, 1.0); };
    for (double step : {suite::kKinkStep, suite::kKinkStep / 4.0}) {
        INFO("step " << step);
        CHECK_THAT(suite::crossEdgeKink(mesh, edges, cubicSide, step), WithinRel(2.0 * step * step, 1e-6));
    }
    // A true jump of the derivative (k = 1 on one side, 0 on the other) is the same at either step,
    // to the difference's (kh)^2 / 3.
    const auto oneSided = [](const glm::dvec3& p) {
        return p.x <= 0.0 ? glm::dvec3(0, 0, 1) : glm::dvec3(std::sin(p.x), 0.0, std::cos(p.x));
    };
    const double coarse = suite::crossEdgeKink(mesh, edges, oneSided);
    const double fine = suite::crossEdgeKink(mesh, edges, oneSided, suite::kKinkStep / 4.0);
    CHECK_THAT(coarse, WithinRel(1.0, 1.4e-4));
    CHECK_THAT(fine, WithinRel(1.0, 1e-5));
}

TEST_CASE("Metrics: the kink is taken straight into each face, so a field that varies only along the edge has none",
          "[metrics]") {
    // n = (0, sin 2y, cos 2y) turns along the edge (the y axis) only. Moving towards face 0's third
    // corner instead (foot at y = 0.25, not at the sample's y) would change y by -0.25 per unit moved
    // and give derivatives of about 0.5 per side.
    for (double degrees : {0.0, 90.0}) {
        INFO(degrees << " degrees");
        const Mesh mesh = hinge(degrees);
        const double kink = suite::crossEdgeKink(mesh, suite::smoothEdges(mesh, {}, 180.0f), [](const glm::dvec3& p) {
            return glm::dvec3(0.0, std::sin(2.0 * p.y), std::cos(2.0 * p.y));
        });
        CHECK(kink <= 1e-9);
    }
}

TEST_CASE("Metrics: across a 90-degree fold the kink takes each face's derivative in its own plane", "[metrics]") {
    // Face 0 in z = 0 (w = -x), face 1 in x = 0 on the side z > 0 (w = +z). The normal
    // (sin q, 0, cos q) with q = -a x + b z turns at a per unit length into face 0 and at b into face 1,
    // both towards +x: the kink is |a + b| to O(h^2), and 0 for b = -a up to -(a^4 + b^4) h^3 / 4.
    const Mesh mesh = hinge(90.0);
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    REQUIRE(edges.size() == 1);
    auto kinkOf = [&](double a, double b) {
        return suite::crossEdgeKink(mesh, edges, [a, b](const glm::dvec3& p) {
            const double q = -a * p.x + b * p.z;
            return glm::dvec3(std::sin(q), 0.0, std::cos(q));
        });
    };
    CHECK_THAT(kinkOf(1.0, 2.0), WithinRel(std::hypot(turningX(1.0) + turningX(2.0), turningZ(1.0) + turningZ(2.0)), 1e-6));
    CHECK_THAT(kinkOf(1.0, -1.0), WithinRel(2.0 * std::abs(turningZ(1.0)), 1e-3));
    // Were face 1's derivative taken along x (out of its plane), the field would not change there and
    // the kink would be a, whatever b.
    CHECK(kinkOf(1.0, 2.0) > 2.9);
}

TEST_CASE("Metrics: the mesh's kink is the mean over its edges", "[metrics]") {
    // Two hinges ten units apart: the V-shaped field (kink 2k) at the first, a constant at the second.
    Mesh mesh = hinge(0.0);
    const Mesh second = hinge(0.0);
    for (const glm::vec3& p : second.positions) mesh.positions.push_back(p + glm::vec3(10, 0, 0));
    for (const glm::uvec3& t : second.triangles) mesh.triangles.push_back(t + glm::uvec3(4));
    const auto edges = suite::smoothEdges(mesh, {}, 180.0f);
    REQUIRE(edges.size() == 2);
    const auto field = [](const glm::dvec3& p) {
        return p.x < 5.0 ? glm::dvec3(std::sin(std::abs(p.x)), 0.0, std::cos(std::abs(p.x))) : glm::dvec3(0, 0, 1);
    };
    const double first = 2.0 * std::hypot(turningX(1.0), turningZ(1.0));
    CHECK_THAT(suite::crossEdgeKink(mesh, edges, field), WithinRel(first / 2.0, 1e-6));
    CHECK_THAT(suite::crossEdgeKink(mesh, std::span(edges).first(1), field), WithinRel(first, 1e-6));
    CHECK(suite::crossEdgeKink(mesh, std::span(edges).last(1), field) == 0.0);
}
