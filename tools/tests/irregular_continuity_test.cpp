// Continuity across smooth edges (NormalField::evaluateNormal's contract, README) on the suite's
// irregular meshes, the jittered icosphere and the irregular torus at both of the report's
// resolutions (docs/evaluation.md, section 2.1), for every method that claims it.

#include "metrics.hpp"
#include "regimes.hpp"
#include "surfaces.hpp"
#include "tools_test_support.hpp"

#include <bsnormal/bsnormal.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace bsnormal;
using tools_test::degreesBetween;
using tools_test::faceNormal;
using tools_test::pointOf;

namespace {

/// Side s of edge e at parameter t (0 at the edge's smaller vertex, 1 at its larger) as face
/// e.face[s]'s barycentric (u, v): weight 1 - t on corner from[s], t on corner to[s], none on the third.
glm::vec2 onEdge(const suite::EdgeSides& e, int s, float t) {
    float w[3] = {0.0f, 0.0f, 0.0f};
    w[e.from[s]] = 1.0f - t;
    w[e.to[s]] = t;
    return {w[1], w[2]};
}

struct Continuity {
    double worst = 0.0;          // degrees, over the edges checked
    std::size_t checked = 0;     // edges compared
    std::size_t excluded = 0;    // edges the field does not join
    double worstPoint = 0.0;     // distance between the points the two faces' barycentrics name
};

/// Both faces of every edge in `edges` that the field joins, at t = 0, 1/16, ..., 1 (the ends included).
Continuity continuity(const NormalField& field, const Mesh& mesh, const std::vector<suite::EdgeSides>& edges) {
    Continuity c;
    for (const suite::EdgeSides& e : edges) {
        if (!suite::joins(field, e)) {
            ++c.excluded;
            continue;
        }
        ++c.checked;
        for (int i = 0; i <= 16; ++i) {
            const float t = float(i) / 16.0f;
            const glm::vec2 b0 = onEdge(e, 0, t), b1 = onEdge(e, 1, t);
            c.worstPoint = std::max(c.worstPoint, glm::length(pointOf(mesh, e.face[0], b0) - pointOf(mesh, e.face[1], b1)));
            c.worst = std::max(c.worst, degreesBetween(field.evaluateNormal(e.face[0], b0), field.evaluateNormal(e.face[1], b1)));
        }
    }
    return c;
}

/// The report's irregular meshes (docs/evaluation.md, section 2.1: levels 0 and 1).
std::vector<suite::Surface> irregularSurfaces() {
    return {suite::jitteredIcosphere(2, 5), suite::jitteredIcosphere(3, 5), suite::irregularTorus(48, 12, 3),
            suite::irregularTorus(96, 24, 3)};
}

using suite::Regime;
using suite::kRegimes;

// Tolerance. Both faces compute a float normal from the same two vertex normals (and, for PN and
// BSpline, the same edge's terms), each in its own corner order: a few float roundings of 2^-24 =
// 6e-8 relative apiece. 1e-4 degrees = 1.7e-6 radians is about 30 such roundings: the bound
// docs/method.md states for the real meshes, ten times the largest jump measured here (1e-5
// degrees, about 3 roundings, with the kernel this machine picks), and far below any real
// disagreement, which is of the order of the dihedral angles (Flat's, below: 9.7 to 98 degrees).
constexpr double kToleranceDegrees = 1e-4;

}  // namespace

TEST_CASE("Irregular meshes: every interior edge is a smooth edge of the suite", "[irregular][continuity]") {
    for (const suite::Surface& s : irregularSurfaces()) {
        INFO(s.name);
        const auto shared = suite::sharedEdges(s.mesh);
        // Closed and manifold: every edge has two faces, 3 F / 2 edges, all wound consistently,
        // and none is a crease (the surfaces have none: crease angle 180).
        CHECK(shared.size() * 2 == s.mesh.triangles.size() * 3);
        CHECK(std::all_of(shared.begin(), shared.end(), [](const suite::EdgeSides& e) { return e.consistent(); }));
        CHECK(s.creaseAngleDegrees == 180.0f);
        CHECK(suite::smoothEdges(s.mesh, s.smoothFaces, s.creaseAngleDegrees).size() == shared.size());
    }
}

TEST_CASE("Irregular meshes: Phong, PN and BSpline give the same normal from both faces of every edge, "
          "with supplied and computed normals",
          "[irregular][continuity]") {
    for (const suite::Surface& s : irregularSurfaces()) {
        const auto edges = suite::smoothEdges(s.mesh, s.smoothFaces, s.creaseAngleDegrees);
        for (const Regime& regime : kRegimes)
            for (const Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
                INFO(s.name << ", " << regime.name << " normals, " << toString(method));
                const MeshView view = regime.supplied ? s.mesh.view() : s.mesh.viewWithoutNormals();
                const NormalField field = NormalField::build(view, {method, regime.weighting, s.creaseAngleDegrees});
                const Continuity c = continuity(field, s.mesh, edges);
                // No vertex normal is below a face here: the field joins every smooth edge.
                CHECK(c.excluded == 0);
                CHECK(c.checked == edges.size());
                CHECK(c.worstPoint <= 1e-6);  // both barycentrics name the same point (float positions)
                CHECK(c.worst <= kToleranceDegrees);
                // The suite's own C0 metric, which excludes nothing, agrees.
                CHECK(suite::continuityJump(s.mesh, edges, [&](std::uint32_t f, glm::vec2 b) {
                          return field.evaluateNormal(f, b);
                      }) <= kToleranceDegrees);
            }
    }
}

TEST_CASE("Irregular meshes: a supplied normal turned below its faces gives way to their face normals, "
          "which unjoins exactly the edges at that vertex, and the others stay continuous",
          "[irregular][continuity]") {
    suite::Surface s = suite::jitteredIcosphere(2, 5);
    const std::uint32_t v = 0;  // a vertex of the icosahedron: valence 5
    s.mesh.normals[v] = -s.mesh.normals[v];
    std::size_t faces = 0;
    for (const glm::uvec3& t : s.mesh.triangles) faces += t[0] == v || t[1] == v || t[2] == v;
    REQUIRE(faces == 5);
    const auto edges = suite::smoothEdges(s.mesh, s.smoothFaces, s.creaseAngleDegrees);
    for (const Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
        INFO(toString(method));
        const NormalField field = NormalField::build(s.mesh.view(), {method});
        // The five corners at v take their faces' normals, and interpolate them.
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (int k = 0; k < 3; ++k) {
                if (s.mesh.triangles[f][k] != v) continue;
                CHECK(degreesBetween(field.vertexNormal(f, k), faceNormal(s.mesh, f)) <= 1e-5);
                const glm::vec2 corner = k == 0 ? glm::vec2(0.0f) : k == 1 ? glm::vec2(1.0f, 0.0f) : glm::vec2(0.0f, 1.0f);
                CHECK(degreesBetween(field.evaluateNormal(f, corner), field.vertexNormal(f, k)) <= kToleranceDegrees);
            }
        const Continuity c = continuity(field, s.mesh, edges);
        // The five edges at v are no longer joined; the five opposite it still are.
        CHECK(c.excluded == 5);
        CHECK(c.checked == edges.size() - 5);
        CHECK(c.worst <= kToleranceDegrees);
        // Along the unjoined edges the faces disagree (by their dihedral angle at v).
        CHECK(suite::continuityJump(s.mesh, edges, [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); }) >
              1.0);
    }
}

TEST_CASE("Irregular meshes: Flat, which claims no continuity, fails the same check by degrees", "[irregular][continuity]") {
    for (const suite::Surface& s : irregularSurfaces()) {
        INFO(s.name);
        const NormalField field = NormalField::build(s.mesh.view(), {Method::Flat});
        const auto edges = suite::smoothEdges(s.mesh, s.smoothFaces, s.creaseAngleDegrees);
        // Its vertex normals are the face normals: it joins no edge (the faces differ everywhere).
        CHECK(continuity(field, s.mesh, edges).checked == 0);
        // Its jump, over every smooth edge, is the largest dihedral angle.
        const double worst =
            suite::continuityJump(s.mesh, edges, [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); });
        double largest = 0.0;
        for (const suite::EdgeSides& e : edges)
            largest = std::max(largest, degreesBetween(faceNormal(s.mesh, e.face[0]), faceNormal(s.mesh, e.face[1])));
        CHECK(worst > 1.0);
        CHECK(std::abs(worst - largest) <= 1e-4);
    }
}
