// ensureValidReflection (include/bsnormal/reflection.hpp): unchanged where the mirror direction is
// already high enough, bent just enough elsewhere, continuous, and defined for bad input.
#include "test_support.hpp"

#include <bsnormal/reflection.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace {

using bsnormal::ensureValidReflection;
using bsnormal::reflectionThreshold;

glm::dvec3 mirrorOf(const glm::dvec3& toViewer, const glm::dvec3& n) { return 2.0 * glm::dot(n, toViewer) * n - toViewer; }

double heightOfMirror(const glm::vec3& n, const glm::vec3& ng, const glm::vec3& wo) {
    return glm::dot(mirrorOf(glm::dvec3(wo), glm::dvec3(n)), glm::dvec3(ng));
}

bool sameBits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A unit vector at `degrees` from +z, rotated by `azimuth` degrees about +z.
glm::vec3 atAngle(double degrees, double azimuth) {
    const double t = degrees * std::numbers::pi / 180.0, p = azimuth * std::numbers::pi / 180.0;
    return glm::vec3(glm::dvec3(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)));
}

// Random unit vectors: uniform on the sphere, with the geometric normal in a random direction too.
struct Sampler {
    std::mt19937 rng{12};
    std::normal_distribution<float> gauss{0.f, 1.f};
    std::uniform_real_distribution<double> unit{0.0, 1.0};
    glm::vec3 direction() {
        for (;;) {
            const glm::vec3 v(gauss(rng), gauss(rng), gauss(rng));
            if (glm::length(v) > 1e-3f) return glm::normalize(v);
        }
    }
};

// A random frame: ng, and a view wo above it at `viewDegrees` from ng, and a shading normal at
// `normalDegrees` from ng, each at a random azimuth.
struct Case {
    glm::vec3 ns, ng, wo;
};
Case randomCase(Sampler& s, double viewDegrees, double normalDegrees) {
    const glm::dvec3 z(s.direction());
    const glm::dvec3 helper = std::abs(z.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 x = glm::normalize(glm::cross(helper, z)), y = glm::cross(z, x);
    auto toWorld = [&](const glm::vec3& local) { return glm::vec3(glm::normalize(double(local.x) * x + double(local.y) * y + double(local.z) * z)); };
    return {toWorld(atAngle(normalDegrees, 360.0 * s.unit(s.rng))), glm::vec3(z), toWorld(atAngle(viewDegrees, 360.0 * s.unit(s.rng)))};
}

}  // namespace

TEST_CASE("reflection: a normal whose mirror direction is high enough is returned bit for bit", "[reflection]") {
    Sampler s;
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        const Case c = randomCase(s, 90.0 * s.unit(s.rng), 120.0 * s.unit(s.rng));
        if (heightOfMirror(c.ns, c.ng, c.wo) < double(reflectionThreshold(c.ng, c.wo)) + 1e-6) continue;
        ++checked;
        REQUIRE(sameBits(ensureValidReflection(c.ns, c.ng, c.wo), c.ns));
    }
    CHECK(checked > 5000);
    // The geometric normal itself, and its opposite (which reflects the same way).
    const glm::vec3 ng(0.f, 0.f, 1.f), wo = atAngle(89.0, 30.0);
    CHECK(sameBits(ensureValidReflection(ng, ng, wo), ng));
    CHECK(sameBits(ensureValidReflection(-ng, ng, wo), -ng));
}

TEST_CASE("reflection: a bent normal is unit and its mirror direction reaches the threshold", "[reflection]") {
    Sampler s;
    int bent = 0;
    // Grazing views (down to 0.001 degree above the surface) and normals up to 150 degrees from ng.
    for (const double view : {10.0, 60.0, 85.0, 89.0, 89.9, 89.999}) {
        for (int i = 0; i < 5000; ++i) {
            const Case c = randomCase(s, view * (0.9 + 0.1 * s.unit(s.rng)), 150.0 * s.unit(s.rng));
            const glm::vec3 n = ensureValidReflection(c.ns, c.ng, c.wo);
            INFO("view " << view << " ns " << c.ns.x << " " << c.ns.y << " " << c.ns.z);
            REQUIRE(bsnormal::test::isUnit(n));
            const double t = reflectionThreshold(c.ng, c.wo);
            REQUIRE(t > 0.0);
            REQUIRE(heightOfMirror(n, c.ng, c.wo) >= t - 1e-6);
            if (!sameBits(n, c.ns)) {
                ++bent;
                // Just enough: the mirror direction sits on the threshold, not above it.
                REQUIRE(heightOfMirror(n, c.ng, c.wo) == Approx(t).margin(1e-5));
                // Towards ng, in the plane of ns and ng, and never past ng.
                REQUIRE(std::abs(glm::dot(glm::dvec3(n), glm::cross(glm::dvec3(c.ns), glm::dvec3(c.ng)))) < 1e-5);
                REQUIRE(glm::dot(n, c.ng) >= glm::dot(c.ns, c.ng) - 1e-6f);
            }
        }
    }
    CHECK(bent > 1000);
}

TEST_CASE("reflection: the bent normal is the smallest rotation towards ng that is valid", "[reflection]") {
    // ns at 40 degrees from ng in the x-z plane, the viewer at 80 degrees on the other side: scan
    // the rotations of ns towards ng in 0.01-degree steps; the first valid one is the answer.
    const glm::vec3 ng(0.f, 0.f, 1.f), ns = atAngle(40.0, 0.0), wo = atAngle(80.0, 180.0);
    REQUIRE(heightOfMirror(ns, ng, wo) < 0.0);
    const glm::vec3 n = ensureValidReflection(ns, ng, wo);
    const double bentDegrees = bsnormal::test::degreesBetween(glm::dvec3(n), glm::dvec3(ng));
    double firstValid = -1.0;
    for (double a = 40.0; a >= 0.0; a -= 0.01)
        if (heightOfMirror(atAngle(a, 0.0), ng, wo) >= double(reflectionThreshold(ng, wo))) {
            firstValid = a;
            break;
        }
    REQUIRE(firstValid > 0.0);
    CHECK(bentDegrees == Approx(firstValid).margin(0.011));
}

TEST_CASE("reflection: continuous across the bend threshold and in every input", "[reflection]") {
    // Walk ns from valid to needing a bend in tiny steps: consecutive results stay close.
    const glm::vec3 ng(0.f, 0.f, 1.f), wo = atAngle(75.0, 180.0);
    double largestStep = 0.0;
    bool sawValid = false, sawBent = false;
    glm::vec3 previous = ensureValidReflection(atAngle(0.0, 0.0), ng, wo);
    for (int i = 1; i <= 6000; ++i) {
        const glm::vec3 ns = atAngle(60.0 * i / 6000.0, 0.0);
        const glm::vec3 n = ensureValidReflection(ns, ng, wo);
        (sameBits(n, ns) ? sawValid : sawBent) = true;
        largestStep = std::max(largestStep, bsnormal::test::degreesBetween(glm::dvec3(n), glm::dvec3(previous)));
        previous = n;
    }
    CHECK(sawValid);
    CHECK(sawBent);
    CHECK(largestStep < 0.02);  // the input moves 0.01 degree a step

    // Random small changes of each input move the result little (a Lipschitz bound). The bound
    // grows like 1 / (wo . ng) as the view grazes (the angle phi of the derivation turns fast
    // there), so the random views stay 3 degrees above the surface. Shading normals up to 89.9
    // degrees from ng: continuity is promised on ng's side (reflection.hpp).
    Sampler s;
    for (int i = 0; i < 5000; ++i) {
        const Case c = randomCase(s, 86.0 * s.unit(s.rng) + 0.5, 89.9 * s.unit(s.rng));
        const glm::vec3 n = ensureValidReflection(c.ns, c.ng, c.wo);
        const float h = 1e-4f;
        const glm::vec3 d = s.direction() * h;
        for (int which = 0; which < 3; ++which) {
            Case moved = c;
            glm::vec3& v = which == 0 ? moved.ns : (which == 1 ? moved.ng : moved.wo);
            v = glm::normalize(v + d);
            if (glm::dot(moved.wo, moved.ng) < 0.05f || glm::dot(moved.ns, moved.ng) < 0.f) continue;
            const glm::vec3 m = ensureValidReflection(moved.ns, moved.ng, moved.wo);
            INFO("input " << which << " view cosine " << glm::dot(c.wo, c.ng));
            // With wo . ng >= 0.05 the slope is below ~60; a jump at the threshold would be the
            // whole bend, degrees (the walk above bounds that case much tighter).
            REQUIRE(glm::length(m - n) < 100.f * h);
        }
    }
}

TEST_CASE("reflection: bad inputs give finite unit normals with the documented fallbacks", "[reflection]") {
    const glm::vec3 ng(0.f, 0.f, 1.f), ns = glm::normalize(glm::vec3(1.f, 0.f, 1.f));
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    // The viewer below or on the surface: nothing is valid, the shading normal comes back.
    CHECK(sameBits(ensureValidReflection(ns, ng, glm::vec3(0.f, 0.6f, -0.8f)), ns));
    CHECK(sameBits(ensureValidReflection(ns, ng, glm::vec3(1.f, 0.f, 0.f)), ns));
    CHECK(sameBits(ensureValidReflection(ns, ng, -ng), ns));  // antiparallel view and ng
    // Shading normal equal and opposite to ng, the view straight along them.
    CHECK(sameBits(ensureValidReflection(ng, ng, ng), ng));
    CHECK(sameBits(ensureValidReflection(-ng, ng, ng), -ng));
    // A shading normal antiparallel to the view: reflects the view back onto itself, valid.
    const glm::vec3 wo = glm::normalize(glm::vec3(-1.f, 0.f, 1.f));
    CHECK(sameBits(ensureValidReflection(-wo, ng, wo), -wo));
    // Unusable shading normals give ng; unusable ng or view give the shading normal.
    CHECK(sameBits(ensureValidReflection(glm::vec3(0.f), ng, wo), ng));
    CHECK(sameBits(ensureValidReflection(glm::vec3(nan, 0.f, 1.f), ng, wo), ng));
    CHECK(sameBits(ensureValidReflection(glm::vec3(0.f), glm::vec3(0.f), wo), glm::vec3(0.f, 0.f, 1.f)));
    CHECK(sameBits(ensureValidReflection(ns, glm::vec3(0.f), wo), ns));
    CHECK(sameBits(ensureValidReflection(ns, glm::vec3(inf, 0.f, 0.f), wo), ns));
    CHECK(sameBits(ensureValidReflection(ns, ng, glm::vec3(nan)), ns));
    // Non-unit inputs are normalized inside: the same answer as for unit ones.
    const glm::vec3 grazing = atAngle(88.0, 180.0);
    const glm::vec3 unit = ensureValidReflection(ns, ng, grazing), scaled = ensureValidReflection(3.f * ns, 0.5f * ng, 7.f * grazing);
    CHECK(bsnormal::test::isUnit(scaled));
    CHECK(glm::length(unit - scaled) < 1e-6f);
    CHECK(!sameBits(unit, ns));  // this case does bend
}

TEST_CASE("reflection: the threshold is the margin, or 0.9 of a grazing view's height", "[reflection]") {
    const glm::vec3 ng(0.f, 0.f, 1.f);
    CHECK(reflectionThreshold(ng, ng) == bsnormal::kReflectionMargin);
    CHECK(reflectionThreshold(ng, atAngle(89.9, 0.0)) == Approx(0.9 * std::cos(89.9 * std::numbers::pi / 180.0)));
    CHECK(reflectionThreshold(ng, -ng) < 0.f);
}
