// The tracer against the lighting formula on scenes simple enough to know every term.
#include "builtin_scenes.hpp"
#include "geometry.hpp"
#include "scene_mesh.hpp"
#include "shading.hpp"
#include "tracer.hpp"

#include <catch2/catch.hpp>

using namespace bsn_render;

namespace {

void checkNear(const glm::vec3& a, const glm::vec3& b) {
    for (int c = 0; c < 3; ++c) CHECK(a[c] == Approx(b[c]).margin(1e-5));
}

// A 2x2 floor in z = 0 (its normal +z), a light 2 above its centre.
const char* kFloorScene = R"(camera position 0 -5 3 look_at 0 0 0
ambient 0.5
background 0.25 0.5 1
bounces 1
light position 0 0 2 intensity 3
material m color 1 0.5 0.25 ambient 0.2 diffuse 0.6 specular 0.3 shininess 5 reflect 0.5
object plane material m
)";

}  // namespace

TEST_CASE("tracer: a ray down onto a lit floor gets every term of the paper's formula", "[tracer]") {
    const Scene scene = parseScene(kFloorScene, "floor", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("bspline"));
    const Material& m = scene.materials[1];
    const glm::vec3 up(0.f, 0.f, 1.f);
    const glm::vec3 direct = ambientTerm(m, scene.ambient) + lightTerm(m, glm::vec3(3.f), up, up, up, 2.f);

    // Mirror depth 1: the reflected ray goes up and sees the background.
    const Tracer tracer(scene, objects, {1, true}, 1);
    checkNear(tracer.intensity({{0.f, 0.f, 1.f}, -up}), direct + reflectionTerm(m, scene.background));
    // No reflection beyond the bounce limit.
    const Tracer noBounce(scene, objects, {0, true}, 1);
    checkNear(noBounce.intensity({{0.f, 0.f, 1.f}, -up}), direct);
    // A miss sees the background.
    checkNear(tracer.intensity({{0.f, 0.f, 1.f}, up}), scene.background);

    // One shadow ray to the light, one reflection ray (which misses: no more rays).
    RayCounts rays;
    tracer.intensity({{0.f, 0.f, 1.f}, -up}, 0, &rays);
    CHECK(rays.shadow == 1);
    CHECK(rays.reflection == 1);
    RayCounts picture;
    tracer.render({8, 6, 2, 1, ""}, &picture);
    CHECK(picture.camera == 8 * 6 * 4);
}

TEST_CASE("tracer: the back of a surface is shaded with flipped normals", "[tracer]") {
    const Scene scene = parseScene(kFloorScene, "floor", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("phong"));
    const Material& m = scene.materials[1];
    const Tracer tracer(scene, objects, {1, true}, 1);
    // From below, the light above is behind the (flipped) normal: ambient and the mirror image
    // of what is below (background) only.
    const glm::vec3 up(0.f, 0.f, 1.f);
    checkNear(tracer.intensity({{0.f, 0.f, -1.f}, up}), ambientTerm(m, scene.ambient) + reflectionTerm(m, scene.background));
}

TEST_CASE("tracer: a point under an object is in its hard shadow", "[tracer]") {
    const std::string text = std::string(kFloorScene) +
                             "material blocker ambient 0 diffuse 0 specular 0\nobject plane material blocker scale 0.2 translate 0 0 1\n";
    const Scene scene = parseScene(text, "shadow", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("flat"));
    const Material& m = scene.materials[1];
    const Tracer tracer(scene, objects, {0, true}, 1);
    // Under the blocker: ambient only. Beside it: lit, with the light at distance sqrt(0.8^2 + 2^2).
    checkNear(tracer.intensity({{0.f, 0.f, 0.5f}, {0.f, 0.f, -1.f}}), ambientTerm(m, scene.ambient));
    const glm::vec3 p(0.8f, 0.f, 0.f), toLight = glm::vec3(0.f, 0.f, 2.f) - p;
    const glm::vec3 s = glm::normalize(toLight), v(0.f, 0.f, 1.f);
    checkNear(tracer.intensity({p + v, -v}),
              ambientTerm(m, scene.ambient) + lightTerm(m, glm::vec3(3.f), v, s, v, glm::length(toLight)));
}

TEST_CASE("tracer: the terminator offset only removes self-shadowing on a lone convex mesh", "[tracer][terminator]") {
    // An 80-triangle sphere lit from the side: with the shadow-ray origin on the smooth surface,
    // no pixel gets darker and some near the shadow line get lighter.
    const Scene scene = parseScene(R"(camera position 0 -6 0 look_at 0 0 0 fov 25
ambient 1
light position 8 2 0 intensity 8
material m ambient 0.05 diffuse 0.9 specular 0
object icosphere material m
)", "terminator", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("bspline"));
    const ImageOptions size{48, 48, 1, 1, ""};
    const Image off = Tracer(scene, objects, {0, false}, 1).render(size);
    const Image on = Tracer(scene, objects, {0, true}, 1).render(size);
    int lighter = 0, darker = 0;
    for (std::size_t i = 0; i < on.pixels.size(); ++i) {
        lighter += on.pixels[i].x > off.pixels[i].x + 1e-4f;
        darker += on.pixels[i].x < off.pixels[i].x - 1e-4f;
    }
    CHECK(darker == 0);
    CHECK(lighter > 10);
}

TEST_CASE("tracer: flat shading is constant on a facet, the smooth methods are not", "[tracer]") {
    const Scene scene = parseScene(R"(camera position 0 -6 0 look_at 0 0 0 fov 12
ambient 0
light position 0 -60000 0 intensity 60000
material m ambient 0 diffuse 1 specular 0
object icosphere material m
)", "facets", ".");
    // Two rays close together near the middle of the facet that faces the camera.
    auto spread = [&](const char* method) {
        const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod(method));
        const Tracer tracer(scene, objects, {0, true}, 1);
        const glm::vec3 eye(0.f, -6.f, 0.f);
        const float a = tracer.intensity({eye, glm::normalize(glm::vec3(0.02f, 6.f, 0.01f))}).x;
        const float b = tracer.intensity({eye, glm::normalize(glm::vec3(-0.05f, 6.f, -0.04f))}).x;
        return std::abs(a - b);
    };
    CHECK(spread("flat") < 1e-4f);  // a far light: L.N and 1/d do not change
    // The smooth normals turn across the facet, so the intensity changes between the two rays
    // (by about 1.05e-3 for each smooth method), where flat shading's does not at all.
    for (const char* smooth : {"phong", "pn", "bspline"}) {
        INFO(smooth);
        CHECK(spread(smooth) > 5e-4f);
    }
}
