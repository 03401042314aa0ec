// The seed paper's lighting model, term by term (its equations 1-4).
#include "shading.hpp"

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

using namespace bsn_render;

namespace {

Material testMaterial() {
    Material m;
    m.color = {0.5f, 0.25f, 1.f};
    m.ambient = 0.2f;
    m.diffuse = 0.8f;
    m.specular = 0.4f;
    m.shininess = 10.f;
    m.reflect = 0.3f;
    return m;
}

void checkNear(const glm::vec3& a, const glm::vec3& b) {
    for (int c = 0; c < 3; ++c) CHECK(a[c] == Approx(b[c]).margin(1e-6));
}

const glm::vec3 kN(0.f, 0.f, 1.f);

}  // namespace

TEST_CASE("shading: ambient term is Ia Ka with Ka = ambient * color", "[shading]") {
    checkNear(ambientTerm(testMaterial(), glm::vec3(1.f, 2.f, 0.5f)), {0.1f, 0.1f, 0.1f});
}

TEST_CASE("shading: mirror is R = -S + 2 (S.N) N", "[shading]") {
    const glm::vec3 s = glm::normalize(glm::vec3(1.f, 0.f, 1.f));
    checkNear(mirror(s, kN), glm::normalize(glm::vec3(-1.f, 0.f, 1.f)));
    checkNear(mirror(kN, kN), kN);
    const glm::vec3 oblique = glm::normalize(glm::vec3(0.3f, -0.7f, 0.2f));
    CHECK(glm::length(mirror(oblique, kN)) == Approx(1.f));
    CHECK(glm::dot(mirror(oblique, kN), kN) == Approx(glm::dot(oblique, kN)));
}

TEST_CASE("shading: light straight above, viewer straight above: Ip (Kd + Ks) / d", "[shading]") {
    const Material m = testMaterial();
    const glm::vec3 ip(2.f, 1.f, 4.f);
    const float d = 4.f;
    // L.N = 1, R = N, R.V = 1.
    const glm::vec3 expected = ip * (m.diffuse * m.color + glm::vec3(m.specular)) / d;
    checkNear(lightTerm(m, ip, kN, kN, kN, d), expected);
    // The paper attenuates by d, not d^2: twice as far, half the intensity.
    checkNear(lightTerm(m, ip, kN, kN, kN, 2.f * d), expected / 2.f);
}

TEST_CASE("shading: oblique light, viewer above: Kd cos(t) and Ks cos(t)^n", "[shading]") {
    const Material m = testMaterial();
    const float t = 0.3f;  // angle between L and N, and so between R and V = N
    const glm::vec3 s(std::sin(t), 0.f, std::cos(t));
    const glm::vec3 expected = m.diffuse * m.color * std::cos(t) + glm::vec3(m.specular * std::pow(std::cos(t), m.shininess));
    checkNear(lightTerm(m, glm::vec3(1.f), kN, s, kN, 1.f), expected);
}

TEST_CASE("shading: no diffuse nor specular from a light behind the normal, and R.V < 0 counts as 0", "[shading]") {
    const Material m = testMaterial();
    const glm::vec3 below = glm::normalize(glm::vec3(0.2f, 0.f, -1.f));
    checkNear(lightTerm(m, glm::vec3(1.f), kN, below, kN, 1.f), glm::vec3(0.f));
    checkNear(lightTerm(m, glm::vec3(1.f), kN, glm::vec3(1.f, 0.f, 0.f), kN, 1.f), glm::vec3(0.f));  // grazing
    // Light and viewer on the same oblique side: R points away from V, only the diffuse term.
    const glm::vec3 s = glm::normalize(glm::vec3(1.f, 0.f, 0.5f));
    checkNear(lightTerm(m, glm::vec3(1.f), kN, s, s, 1.f), m.diffuse * m.color * glm::dot(s, kN) + glm::vec3(0.f));
    const glm::vec3 v = glm::normalize(glm::vec3(1.f, 0.f, 0.1f));
    checkNear(lightTerm(m, glm::vec3(1.f), kN, s, v, 1.f), m.diffuse * m.color * glm::dot(s, kN));
}

TEST_CASE("shading: reflection term is Kr I_reflected", "[shading]") {
    checkNear(reflectionTerm(testMaterial(), glm::vec3(1.f, 0.5f, 2.f)), {0.3f, 0.15f, 0.6f});
}

TEST_CASE("shading: the highlight may use its own normal, the diffuse term keeps n", "[shading]") {
    Material m;
    m.color = glm::vec3(1.f);
    m.diffuse = 0.5f, m.specular = 0.25f, m.shininess = 1.f;
    const glm::vec3 up(0.f, 0.f, 1.f), tilted = glm::normalize(glm::vec3(1.f, 0.f, 1.f));
    // Light straight above, viewer along +x: about `up` the highlight is (R.V) = 0; about the
    // 45-degree normal, R = mirror(up, tilted) = +x = V, so (R.V) = 1.
    const glm::vec3 v(1.f, 0.f, 0.f);
    CHECK(lightTerm(m, glm::vec3(1.f), up, up, up, v, 1.f).x == Approx(0.5f));
    CHECK(lightTerm(m, glm::vec3(1.f), up, tilted, up, v, 1.f).x == Approx(0.5f + 0.25f));
    CHECK(lightTerm(m, glm::vec3(1.f), up, up, v, 1.f).x == lightTerm(m, glm::vec3(1.f), up, up, up, v, 1.f).x);
}

TEST_CASE("shading: zebra bands alternate in equal steps of elevation", "[shading][zebra]") {
    auto at = [](float degrees) {
        const float r = glm::radians(degrees);
        return glm::vec3(std::cos(r), 0.f, std::sin(r));
    };
    // 4 bands over [-90, 90]: [-90,-45) light, [-45,0) dark, [0,45) light, [45,90] dark.
    CHECK(zebraStripe(at(-80.f), 4) == 0.9f);
    CHECK(zebraStripe(at(-30.f), 4) == 0.1f);
    CHECK(zebraStripe(at(10.f), 4) == 0.9f);
    CHECK(zebraStripe(at(60.f), 4) == 0.1f);
    CHECK(zebraStripe(glm::vec3(0.f, 0.f, 1.f), 4) == 0.1f);   // straight up: the last band
    CHECK(zebraStripe(glm::vec3(0.f, 0.f, -1.f), 4) == 0.9f);  // straight down: the first
    CHECK(zebraStripe(glm::vec3(0.f, 0.f, 1.5f), 4) == 0.1f);  // rounding past 1 is clamped
    CHECK(zebraStripe(at(44.f), 1) == 0.9f);                   // one band: all light
}

TEST_CASE("shading: false colour maps each axis to a channel", "[shading]") {
    const glm::vec3 c = normalColour(glm::vec3(1.f, 0.f, -1.f));
    CHECK(c.x == 1.f);
    CHECK(c.y == 0.5f);
    CHECK(c.z == 0.f);
}
