// The terminator measurement's pieces (terminator_band.hpp) and the tracer's first-hit query.
#include "terminator_band.hpp"
#include "geometry.hpp"
#include "scene_mesh.hpp"
#include "tracer.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <vector>

using namespace bsn_render;

TEST_CASE("terminator band: light cosines above 0 and up to 0.2", "[terminator]") {
    CHECK(!inTerminatorBand(0.f));
    CHECK(!inTerminatorBand(-0.1f));
    CHECK(inTerminatorBand(1e-6f));
    CHECK(inTerminatorBand(0.2f));
    CHECK(!inTerminatorBand(0.2001f));
}

TEST_CASE("terminator band: a ray enters the sphere at its nearest crossing and misses are nothing", "[terminator]") {
    const glm::vec3 centre(0.f, 0.f, 1.f);
    const std::optional<float> t = raySphere({0.f, -5.f, 1.f}, {0.f, 1.f, 0.f}, centre, 1.f);
    REQUIRE(t);
    CHECK(*t == Approx(4.f));
    CHECK(!raySphere({0.f, -5.f, 2.5f}, {0.f, 1.f, 0.f}, centre, 1.f));   // passes above
    CHECK(!raySphere({0.f, -5.f, 1.f}, {0.f, -1.f, 0.f}, centre, 1.f));   // points away
    CHECK(!raySphere({0.f, 0.f, 1.f}, {0.f, 1.f, 0.f}, centre, 1.f));     // starts inside
    const std::optional<float> grazing = raySphere({1.f, -5.f, 1.f}, {0.f, 1.f, 0.f}, centre, 1.f);  // tangent
    REQUIRE(grazing);
    CHECK(*grazing == Approx(5.f));
}

TEST_CASE("terminator band: rays meet the torus where its tube is and pass through its hole", "[terminator]") {
    const glm::vec3 centre(0.f, 0.f, 1.f);
    // Along the x axis from -5: the tube's outer side at x = -(2 + 0.5).
    const std::optional<float> outer = rayTorus({-5.f, 0.f, 1.f}, {1.f, 0.f, 0.f}, centre, 2.f, 0.5f);
    REQUIRE(outer);
    CHECK(*outer == Approx(2.5f).margin(1e-4));
    // Straight down through the hole: a miss; down onto the tube's top at x = 2: z = 1.5.
    CHECK(!rayTorus({0.f, 0.f, 5.f}, {0.f, 0.f, -1.f}, centre, 2.f, 0.5f));
    const std::optional<float> top = rayTorus({2.f, 0.f, 5.f}, {0.f, 0.f, -1.f}, centre, 2.f, 0.5f);
    REQUIRE(top);
    CHECK(*top == Approx(3.5f).margin(1e-4));
    CHECK(!rayTorus({-5.f, 0.f, 3.f}, {1.f, 0.f, 0.f}, centre, 2.f, 0.5f));  // above it
    // From inside the hole outwards: the inner side of the tube at x = 1.5.
    const std::optional<float> inner = rayTorus({0.f, 0.f, 1.f}, {1.f, 0.f, 0.f}, centre, 2.f, 0.5f);
    REQUIRE(inner);
    CHECK(*inner == Approx(1.5f).margin(1e-4));
    // Normals: outward on the outer side, up on the top, inward (towards the axis) on the inner side.
    CHECK(glm::length(torusNormal({2.5f, 0.f, 1.f}, centre, 2.f) - glm::vec3(1.f, 0.f, 0.f)) < 1e-5f);
    CHECK(glm::length(torusNormal({0.f, 2.f, 1.5f}, centre, 2.f) - glm::vec3(0.f, 0.f, 1.f)) < 1e-5f);
    CHECK(glm::length(torusNormal({1.5f, 0.f, 1.f}, centre, 2.f) - glm::vec3(-1.f, 0.f, 0.f)) < 1e-5f);
}

TEST_CASE("terminator band: the error is averaged over band pixels only and clipped as the PNG is", "[terminator]") {
    const std::vector<glm::vec3> picture{glm::vec3(0.5f), glm::vec3(2.f), glm::vec3(0.f), glm::vec3(0.9f, 0.6f, 0.3f)};
    const std::vector<glm::vec3> reference{glm::vec3(0.4f), glm::vec3(0.8f), glm::vec3(1.f), glm::vec3(0.f)};
    const std::vector<std::uint8_t> band{1, 1, 0, 1};
    const BandError e = bandError(picture, reference, band);
    CHECK(e.pixels == 3);
    // 0.1, then 2 clipped to 1 against 0.8: 0.2, then (0.9 + 0.6 + 0.3) / 3 = 0.6; the third not in the band.
    CHECK(e.mean == Approx((0.1 + 0.2 + 0.6) / 3.0).margin(1e-6));
    CHECK(e.largest == Approx(0.6).margin(1e-6));
    CHECK(bandError(picture, reference, std::vector<std::uint8_t>(4, 0)).pixels == 0);
    CHECK(bandError(picture, reference, std::vector<std::uint8_t>(4, 0)).mean == 0.0);
}

TEST_CASE("tracer: the first hit names the object and the point and the normal facing the ray", "[tracer][terminator]") {
    const Scene scene = parseScene(R"(camera position 0 -5 3 look_at 0 0 0
light position 0 0 2 intensity 3
object plane
)", "floor", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("phong"));
    const Tracer tracer(scene, objects, {0, true}, 1);
    const SurfaceHit down = tracer.firstHit({{0.25f, 0.1f, 1.f}, {0.f, 0.f, -1.f}});
    CHECK(down.object == 0);
    CHECK(glm::length(down.point - glm::vec3(0.25f, 0.1f, 0.f)) < 1e-5f);
    CHECK(glm::length(down.shadingNormal - glm::vec3(0.f, 0.f, 1.f)) < 1e-5f);
    const SurfaceHit up = tracer.firstHit({{0.25f, 0.1f, -1.f}, {0.f, 0.f, 1.f}});
    CHECK(glm::length(up.shadingNormal - glm::vec3(0.f, 0.f, -1.f)) < 1e-5f);  // flipped towards the ray
    CHECK(tracer.firstHit({{0.f, 0.f, 1.f}, {0.f, 0.f, 1.f}}).object == -1);
}
