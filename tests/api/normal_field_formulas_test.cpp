// Each method computes its own formula inside a face, checked against that formula written out
// here from the field's vertex normals, and each vertex weighting gives its own normal: a method
// that returned another's blend, or an option that was ignored, fails.

#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

glm::dvec3 vertexNormalOf(const NormalField& field, std::uint32_t face, int corner) {
    return glm::dvec3(field.vertexNormal(face, corner));
}

// Curved PN triangles' mid-edge normal (Vlachos et al. 2001): the average of the two vertex
// normals reflected in the plane perpendicular to the edge.
glm::dvec3 pnMidEdge(const glm::dvec3& pi, const glm::dvec3& ni, const glm::dvec3& pj, const glm::dvec3& nj) {
    const glm::dvec3 chord = pj - pi;
    const glm::dvec3 sum = ni + nj;
    return glm::normalize(sum - (2.0 * glm::dot(chord, sum) / glm::dot(chord, chord)) * chord);
}

// Barycentrics strictly inside, on the edges and at the corners.
std::vector<glm::vec2> samplePoints() {
    std::vector<glm::vec2> points = test::closedTriangleGrid(6);
    points.push_back({0.2f, 0.3f});
    points.push_back({1.0f / 3.0f, 1.0f / 3.0f});
    return points;
}

}  // namespace

TEST_CASE("Phong: the normalized linear blend of the vertex normals", "[phong][formulas]") {
    for (const suite::Surface& surface : {suite::torus(24, 8), suite::irregularTorus(24, 8, 3)}) {
        INFO(surface.name);
        const NormalField field = NormalField::build(surface.mesh.viewWithoutNormals(), {Method::Phong});
        double worst = 0.0;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (const glm::vec2 uv : samplePoints()) {
                const double a = 1.0 - double(uv.x) - double(uv.y), b = uv.x, c = uv.y;
                const glm::dvec3 expected = glm::normalize(a * vertexNormalOf(field, f, 0) +
                                                           b * vertexNormalOf(field, f, 1) +
                                                           c * vertexNormalOf(field, f, 2));
                worst = std::max(worst, degreesBetween(field.evaluateNormal(f, uv), expected));
            }
        CHECK(worst <= 1e-4);  // float arithmetic
    }
}

TEST_CASE("PN: the quadratic Bernstein blend of vertex and mid-edge normals", "[pn][formulas]") {
    for (const suite::Surface& surface : {suite::torus(24, 8), suite::irregularTorus(24, 8, 3)}) {
        INFO(surface.name);
        const MeshView view = surface.mesh.viewWithoutNormals();
        const NormalField pn = NormalField::build(view, {Method::PN});
        const NormalField phong = NormalField::build(view, {Method::Phong});
        double worst = 0.0, farthestFromPhong = 0.0;
        for (std::uint32_t f = 0; f < pn.faceCount(); ++f) {
            glm::dvec3 p[3], n[3];
            for (int k = 0; k < 3; ++k) {
                p[k] = glm::dvec3(surface.mesh.positions[surface.mesh.triangles[f][k]]);
                n[k] = vertexNormalOf(pn, f, k);
            }
            const glm::dvec3 m01 = pnMidEdge(p[0], n[0], p[1], n[1]), m12 = pnMidEdge(p[1], n[1], p[2], n[2]),
                             m20 = pnMidEdge(p[2], n[2], p[0], n[0]);
            for (const glm::vec2 uv : samplePoints()) {
                const double a = 1.0 - double(uv.x) - double(uv.y), b = uv.x, c = uv.y;
                const glm::dvec3 expected = glm::normalize(a * a * n[0] + b * b * n[1] + c * c * n[2] +
                                                           2.0 * (a * b * m01 + b * c * m12 + c * a * m20));
                const glm::vec3 got = pn.evaluateNormal(f, uv);
                worst = std::max(worst, degreesBetween(got, expected));
                farthestFromPhong = std::max(farthestFromPhong, degreesBetween(got, phong.evaluateNormal(f, uv)));
            }
        }
        CHECK(worst <= 2e-3);             // the mid-edge normals are stored as snorm16 (measured 7e-4)
        CHECK(farthestFromPhong >= 0.5);  // and the formula is not Phong's on a curved mesh
    }
}

TEST_CASE("Weighting: each option gives its own vertex normal", "[weighting][formulas]") {
    // One interior vertex (0) whose five faces differ in area and in corner angle, lifted out of
    // the plane so that their normals differ: the three weightings give three different normals.
    Mesh mesh;
    mesh.positions = {{0, 0, 0.3f}, {2, 0, 0}, {0.5f, 1, 0}, {-1, 0.4f, 0}, {-0.6f, -1.5f, 0}, {1, -0.4f, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {0, 5, 1}};
    glm::dvec3 uniform(0.0), area(0.0), angle(0.0);
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::dvec3 p0(mesh.positions[t[0]]), p1(mesh.positions[t[1]]), p2(mesh.positions[t[2]]);
        const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0);
        const glm::dvec3 unit = glm::normalize(cross);
        uniform += unit;
        area += 0.5 * glm::length(cross) * unit;
        angle += std::acos(glm::dot(glm::normalize(p1 - p0), glm::normalize(p2 - p0))) * unit;
    }
    const glm::dvec3 expected[3] = {glm::normalize(uniform), glm::normalize(area), glm::normalize(angle)};
    // The fan is one where the choice matters.
    REQUIRE(degreesBetween(expected[0], expected[1]) > 1.0);
    REQUIRE(degreesBetween(expected[1], expected[2]) > 1.0);
    REQUIRE(degreesBetween(expected[0], expected[2]) > 1.0);
    const VertexWeighting weightings[3] = {VertexWeighting::Uniform, VertexWeighting::Area, VertexWeighting::Angle};
    for (int w = 0; w < 3; ++w)
        for (Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
            INFO(toString(weightings[w]) << ", " << toString(method));
            const NormalField field = NormalField::build(mesh.viewWithoutNormals(), {method, weightings[w]});
            for (std::uint32_t f = 0; f < field.faceCount(); ++f)
                CHECK(degreesBetween(field.vertexNormal(f, 0), expected[w]) <= 1e-4);
        }
}

TEST_CASE("Weighting: Angle gives a cylinder's exact normals, the others do not", "[weighting][formulas]") {
    const suite::Surface cylinder = suite::cylinder(24, 8);
    auto worstVertexError = [&](VertexWeighting weighting) {
        const NormalField field = NormalField::build(cylinder.mesh.viewWithoutNormals(), {Method::Phong, weighting});
        double worst = 0.0;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (int k = 0; k < 3; ++k)
                worst = std::max(worst, degreesBetween(field.vertexNormal(f, k),
                                                       glm::dvec3(cylinder.mesh.normals[cylinder.mesh.triangles[f][k]])));
        return worst;
    };
    CHECK(worstVertexError(VertexWeighting::Angle) <= 1e-4);
    CHECK(worstVertexError(VertexWeighting::Uniform) > 0.1);
}
