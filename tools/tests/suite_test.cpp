// The suite's own tools: the ground truth, the metrics and the hit samplers measure what they claim.

#include "metrics.hpp"
#include "surfaces.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

using namespace bsnormal;

TEST_CASE("Suite: vertices lie on their surfaces and the truth there is the exact normal", "[suite]") {
    // Each surface's implicit equation, written out here (defaults of surfaces.hpp: torus R = 1,
    // r = 0.35; ellipsoid semi-axes (1, 0.6, 0.35); unit sphere and cylinder).
    auto residual = [](const std::string& name, const glm::dvec3& p) {
        const glm::dvec3 axes(1.0, 0.6, 0.35);
        if (name.find("torus") != std::string::npos)
            return std::abs(std::hypot(std::hypot(p.x, p.y) - 1.0, p.z) - 0.35);
        if (name.starts_with("ellipsoid")) return std::abs(glm::length(p / axes) - 1.0);
        if (name.starts_with("cylinder")) return std::abs(std::hypot(p.x, p.y) - 1.0);
        return std::abs(glm::length(p) - 1.0);  // the spheres
    };
    for (const auto& s : {suite::uvSphere(32, 16), suite::torus(24, 8), suite::ellipsoid(32, 16), suite::cylinder(24, 8),
                          suite::irregularTorus(24, 8, 3), suite::jitteredIcosphere(2, 5)}) {
        INFO(s.name);
        double worstNormal = 0.0, worstPosition = 0.0;
        for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
            const glm::dvec3 p(s.mesh.positions[v]);
            worstPosition = std::max(worstPosition, residual(s.name, p));
            worstNormal = std::max(worstNormal, glm::length(s.trueNormal(p) - glm::dvec3(s.mesh.normals[v])));
        }
        CHECK(worstPosition < 1e-6);  // float positions
        CHECK(worstNormal < 1e-5);
    }
}

TEST_CASE("Suite: the flatter ellipsoids lie on their surfaces, with their exact normals and their own names",
          "[suite]") {
    std::set<std::string> names{suite::ellipsoid(32, 16).name};
    for (const glm::dvec3 axes : {glm::dvec3(1.0, 0.6, 0.2), glm::dvec3(1.0, 1.0, 0.25), glm::dvec3(1.0, 0.4, 0.12)}) {
        const suite::Surface s = suite::ellipsoid(32, 16, axes);
        INFO(s.name);
        CHECK(names.insert(s.name).second);
        double worstNormal = 0.0, worstPosition = 0.0;
        for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
            const glm::dvec3 p(s.mesh.positions[v]);
            worstPosition = std::max(worstPosition, std::abs(glm::length(p / axes) - 1.0));
            worstNormal = std::max(worstNormal, glm::length(s.trueNormal(p) - glm::dvec3(s.mesh.normals[v])));
        }
        CHECK(worstPosition < 1e-6);
        CHECK(worstNormal < 1e-5);
    }
    CHECK(suite::ellipsoid(32, 16).name == "ellipsoid 32x16");  // the first keeps its rows' name
}

TEST_CASE("Suite: the ellipsoid's closest-point normal is perpendicular to the surface", "[suite]") {
    const glm::dvec3 axes(1.0, 0.6, 0.35);
    const suite::Surface e = suite::ellipsoid(8, 4, axes);
    // A point pushed inwards along the true normal of a surface point has that point as its
    // closest point (near the surface), so it gets the same normal back.
    for (double theta = 0.3; theta < 3.0; theta += 0.4)
        for (double phi = 0.0; phi < 6.2; phi += 0.5) {
            const glm::dvec3 x = axes * glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            const glm::dvec3 n = glm::normalize(x / (axes * axes));
            CHECK(glm::length(e.trueNormal(x - 0.01 * n) - n) < 1e-9);
        }
}

TEST_CASE("Suite: area-uniform hits lie on their faces", "[suite]") {
    const suite::Surface torus = suite::torus(24, 8);
    for (const suite::SurfaceHit& h : suite::sampleHits(torus.mesh, {}, 1000, 1)) {
        CHECK(h.barycentric.x >= 0.0f);
        CHECK(h.barycentric.y >= 0.0f);
        CHECK(h.barycentric.x + h.barycentric.y <= 1.0f);
        // The point is the one the barycentric coordinates name.
        const glm::uvec3 t = torus.mesh.triangles[h.face];
        const glm::dvec3 blend = (1.0 - h.barycentric.x - h.barycentric.y) * glm::dvec3(torus.mesh.positions[t[0]]) +
                                 double(h.barycentric.x) * glm::dvec3(torus.mesh.positions[t[1]]) +
                                 double(h.barycentric.y) * glm::dvec3(torus.mesh.positions[t[2]]);
        CHECK(glm::length(h.point - blend) <= 1e-6);
    }
}

TEST_CASE("Suite: area-uniform hits fall on faces in proportion to their area", "[suite]") {
    // Two triangles of areas 0.5 and 4.5: nine hits in ten on the second (binomial sd 0.001).
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {3, 0, 1}, {0, 3, 1}};
    mesh.triangles = {{0, 1, 2}, {3, 4, 5}};
    std::size_t onLarge = 0;
    const auto hits = suite::sampleHits(mesh, {}, 100000, 7);
    for (const suite::SurfaceHit& h : hits) onLarge += h.face == 1;
    CHECK(double(onLarge) / double(hits.size()) == Approx(0.9).margin(0.005));
}

TEST_CASE("Suite: uniform face hits are valid and spread over every face", "[suite]") {
    std::vector<std::size_t> perFace(10, 0);
    const auto hits = suite::uniformFaceHits(perFace.size(), 20000, 3);
    REQUIRE(hits.size() == 20000);
    for (const Hit& h : hits) {
        REQUIRE(h.face < perFace.size());
        ++perFace[h.face];
        CHECK(h.barycentric.x >= 0.0f);
        CHECK(h.barycentric.y >= 0.0f);
        CHECK(h.barycentric.x + h.barycentric.y <= 1.0f);
    }
    for (std::size_t n : perFace) CHECK(double(n) == Approx(2000.0).margin(200.0));  // sd about 42
    // Seeded: the same arguments give the same hits, another seed others.
    const auto again = suite::uniformFaceHits(perFace.size(), 20000, 3), other = suite::uniformFaceHits(perFace.size(), 20000, 4);
    std::size_t same = 0, sameAsOther = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        same += again[i].face == hits[i].face && again[i].barycentric == hits[i].barycentric;
        sameAsOther += other[i].barycentric == hits[i].barycentric;
    }
    CHECK(same == hits.size());
    CHECK(sameAsOther == 0);
}
