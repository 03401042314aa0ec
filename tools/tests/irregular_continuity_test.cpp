// Continuity across smooth edges (NormalField::evaluateNormal's contract, README) on the suite's
// irregular meshes, the jittered icosphere and the irregular torus at both of the report's
// resolutions (docs/evaluation.md, section 2.1), for every method that claims it.

#include "metrics.hpp"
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

/// The contract's exception: a face one of whose vertex normals (as the field interpolates them)
/// points below it, where the field may lift its blend into the face plane.
bool hasNormalBelow(const NormalField& field, const Mesh& mesh, std::uint32_t f) {
    const glm::dvec3 n = faceNormal(mesh, f);
    for (int k = 0; k < 3; ++k)
        if (glm::dot(glm::dvec3(field.vertexNormal(f, k)), n) < 0.0) return true;
    return false;
}

struct Continuity {
    double worst = 0.0;          // degrees, over the edges checked
    std::size_t checked = 0;     // edges compared
    std::size_t excluded = 0;    // edges with a vertex normal below one of their faces
    double worstPoint = 0.0;     // distance between the points the two faces' barycentrics name
};

/// Both faces of every edge in `edges`, at t = 0, 1/16, ..., 1 (the ends included).
Continuity continuity(const NormalField& field, const Mesh& mesh, const std::vector<suite::EdgeSides>& edges) {
    Continuity c;
    for (const suite::EdgeSides& e : edges) {
        if (hasNormalBelow(field, mesh, e.face[0]) || hasNormalBelow(field, mesh, e.face[1])) {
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

struct Regime {
    const char* name;
    bool supplied;
    VertexWeighting weighting;
};
constexpr Regime kRegimes[] = {{"exact", true, VertexWeighting::Angle},
                               {"uniform", false, VertexWeighting::Uniform},
                               {"area", false, VertexWeighting::Area},
                               {"angle", false, VertexWeighting::Angle}};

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
            for (const Method method : {Method::Phong, Method::PN, Method::BSpline}) {
                INFO(s.name << ", " << regime.name << " normals, " << toString(method));
                const MeshView view = regime.supplied ? s.mesh.view() : s.mesh.viewWithoutNormals();
                const NormalField field = NormalField::build(view, {method, regime.weighting, s.creaseAngleDegrees});
                const Continuity c = continuity(field, s.mesh, edges);
                // The exception does not arise on these meshes: no vertex normal is below a face.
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

TEST_CASE("Irregular meshes: a supplied normal turned below its faces excludes exactly the edges of those faces, "
          "and the others stay continuous",
          "[irregular][continuity]") {
    suite::Surface s = suite::jitteredIcosphere(2, 5);
    const std::uint32_t v = 0;  // a vertex of the icosahedron: valence 5
    s.mesh.normals[v] = -s.mesh.normals[v];
    std::size_t faces = 0;
    for (const glm::uvec3& t : s.mesh.triangles) faces += t[0] == v || t[1] == v || t[2] == v;
    REQUIRE(faces == 5);
    const auto edges = suite::smoothEdges(s.mesh, s.smoothFaces, s.creaseAngleDegrees);
    for (const Method method : {Method::Phong, Method::PN, Method::BSpline}) {
        INFO(toString(method));
        const NormalField field = NormalField::build(s.mesh.view(), {method});
        const Continuity c = continuity(field, s.mesh, edges);
        // The five faces around v have five edges at v and five opposite it.
        CHECK(c.excluded == 10);
        CHECK(c.checked == edges.size() - 10);
        CHECK(c.worst <= kToleranceDegrees);
        // The exception is real: along the excluded edges the faces disagree (by 93 degrees here).
        CHECK(suite::continuityJump(s.mesh, edges, [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); }) >
              10.0);
    }
}

TEST_CASE("Irregular meshes: Flat, which claims no continuity, fails the same check by degrees", "[irregular][continuity]") {
    for (const suite::Surface& s : irregularSurfaces()) {
        INFO(s.name);
        const NormalField field = NormalField::build(s.mesh.view(), {Method::Flat});
        const auto edges = suite::smoothEdges(s.mesh, s.smoothFaces, s.creaseAngleDegrees);
        const Continuity c = continuity(field, s.mesh, edges);
        // Its jump is the largest dihedral angle.
        double largest = 0.0;
        for (const suite::EdgeSides& e : edges)
            largest = std::max(largest, degreesBetween(faceNormal(s.mesh, e.face[0]), faceNormal(s.mesh, e.face[1])));
        CHECK(c.worst > 1.0);
        CHECK(std::abs(c.worst - largest) <= 1e-4);
    }
}
