// The subdivision baseline (OpenMesh's Loop) gives the meshes the comparisons assume.

#include "loop_subdivision.hpp"
#include "metrics.hpp"
#include "surfaces.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>

using namespace bsnormal;

TEST_CASE("Suite: Loop subdivision quadruples the faces and keeps a closed torus closed", "[suite]") {
    const suite::Surface torus = suite::torus(24, 8);
    const suite::Subdivided once = suite::loopSubdivide(torus.mesh, 1);
    CHECK(once.droppedFaces == 0);
    CHECK(once.mesh.triangles.size() == 4 * torus.mesh.triangles.size());
    CHECK(suite::smoothEdges(once.mesh, {}, 180.0f).size() == 3 * once.mesh.triangles.size() / 2);
}

TEST_CASE("Suite: Loop subdivision handles vertices of valence above 50", "[suite]") {
    const suite::Surface sphere = suite::uvSphere(64, 32);  // poles of valence 64
    const suite::Subdivided twice = suite::loopSubdivide(sphere.mesh, 2);
    double worst = 0.0;
    for (const glm::vec3& p : twice.mesh.positions) worst = std::max(worst, std::abs(double(glm::length(p)) - 1.0));
    CHECK(worst < 0.05);  // Loop shrinks a sphere a little; garbage weights would not stay near it
}
