// The field is a property of the surface, not of how it is written down: rotating the mesh rotates
// the normals, and starting a face at another vertex, renumbering the vertices or reordering the
// faces changes nothing.

#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <numeric>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

TEST_CASE("Invariance: rotating the mesh rotates the normals", "[invariance]") {
    const glm::dquat rotation = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1.0, 2.0, -0.5)));
    for (const auto& surface : {suite::torus(48, 12), suite::icosphere(1), suite::ellipsoid(32, 16)})
        for (Method method : test::kMethods) {
            INFO(surface.name << ", method " << int(method));
            Mesh rotated = surface.mesh;
            for (auto& p : rotated.positions) p = glm::vec3(rotation * glm::dvec3(p));
            const auto a = NormalField::build(surface.mesh.viewWithoutNormals(), {method});
            const auto b = NormalField::build(rotated.viewWithoutNormals(), {method});
            double worst = 0.0;
            for (std::uint32_t f = 0; f < a.faceCount(); ++f)
                for (const glm::vec2 at : test::closedTriangleGrid(4))
                    worst = std::max(worst, degreesBetween(rotation * glm::dvec3(a.evaluateNormal(f, at)),
                                                           b.evaluateNormal(f, at)));
            // Rotated components quantize differently: PN's snorm16 mid-edge normals and the
            // B-spline's 8-bit skews move results by up to about 1e-3 degrees (docs/method.md, 7).
            CHECK(worst <= 3e-3);
        }
}

TEST_CASE("Invariance: a cyclic permutation of a face's vertices changes nothing", "[invariance]") {
    for (const auto& surface : {suite::torus(48, 12), suite::icosphere(1), suite::cube(2)})
        for (Method method : test::kMethods) {
            INFO(surface.name << ", method " << int(method));
            Mesh permuted = surface.mesh;
            for (std::size_t f = 0; f < permuted.triangles.size(); ++f) {
                const glm::uvec3 t = permuted.triangles[f];
                if (f % 3 == 1) permuted.triangles[f] = {t[1], t[2], t[0]};
                if (f % 3 == 2) permuted.triangles[f] = {t[2], t[0], t[1]};
            }
            const auto a = NormalField::build(surface.mesh.viewWithoutNormals(), {method, {}, surface.creaseAngleDegrees});
            const auto b = NormalField::build(permuted.viewWithoutNormals(), {method, {}, surface.creaseAngleDegrees});
            double worst = 0.0;
            for (std::uint32_t f = 0; f < a.faceCount(); ++f)
                for (const glm::vec2 at : test::closedTriangleGrid(4)) {
                    // Weights (w0, w1, w2) of the original corners; the permuted face starts at
                    // corner (f % 3).
                    const float w[3] = {1.0f - at.x - at.y, at.x, at.y};
                    const int s = static_cast<int>(f % 3);
                    const glm::vec2 permutedAt(w[(s + 1) % 3], w[(s + 2) % 3]);
                    worst = std::max(worst, degreesBetween(a.evaluateNormal(f, at), b.evaluateNormal(f, permutedAt)));
                }
            CHECK(worst <= 1e-4);
        }
}

TEST_CASE("Invariance: renumbering the vertices and reordering the faces changes nothing", "[invariance]") {
    for (const auto& surface : {suite::torus(48, 12), suite::irregularTorus(24, 8, 3), suite::cube(2)})
        for (Method method : test::kMethods) {
            INFO(surface.name << ", " << toString(method));
            const Mesh& mesh = surface.mesh;
            // Vertex v becomes newIndex[v] (a fixed stride through all of them); face f becomes
            // face (n - 1 - f).
            const std::size_t v = mesh.positions.size(), n = mesh.triangles.size();
            std::size_t stride = 7;
            while (std::gcd(stride, v) != 1) ++stride;
            Mesh renumbered;
            renumbered.positions.resize(v);
            std::vector<std::uint32_t> newIndex(v);
            for (std::size_t i = 0; i < v; ++i) {
                newIndex[i] = std::uint32_t(i * stride % v);
                renumbered.positions[newIndex[i]] = mesh.positions[i];
            }
            for (std::size_t f = n; f-- > 0;) {
                const glm::uvec3 t = mesh.triangles[f];
                renumbered.triangles.push_back({newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]});
            }
            const auto a = NormalField::build(mesh.viewWithoutNormals(), {method, {}, surface.creaseAngleDegrees});
            const auto b = NormalField::build(renumbered.viewWithoutNormals(), {method, {}, surface.creaseAngleDegrees});
            double worst = 0.0;
            for (std::uint32_t f = 0; f < a.faceCount(); ++f)
                for (const glm::vec2 at : test::closedTriangleGrid(4))
                    worst = std::max(worst, degreesBetween(a.evaluateNormal(f, at),
                                                           b.evaluateNormal(std::uint32_t(n - 1 - f), at)));
            // Sums over a fan's faces in another order round differently.
            CHECK(worst <= 1e-4);
        }
}
