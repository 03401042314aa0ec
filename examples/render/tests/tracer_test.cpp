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

namespace {

// The Ball alone, lit and mirroring, seen from the stage's camera: grazing views at its outline.
const char* kBallScene = R"(camera position 0 -4.4 1.4 look_at 0 0 1 fov 35
ambient 1
background 0.5 0.6 0.8
bounces 1
light position -4 -5 7 intensity 9
material m color 0.8 0.35 0.2 ambient 0.1 diffuse 0.6 specular 0.6 shininess 40 reflect 0.5
object ball material m translate 0 0 1
)";

}  // namespace

TEST_CASE("tracer: smooth normals send grazing mirror directions below the surface, the bend lifts them", "[tracer][reflection]") {
    const Scene scene = parseScene(kBallScene, "ball", ".");
    const ImageOptions size{64, 64, 1, 1, ""};
    {
        const auto flat = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("flat"));
        RayCounts rays;
        Tracer(scene, flat, {1, true, true}, 1).render(size, &rays);
        CHECK(rays.hits > 1000);
        CHECK(rays.mirrorBelow == 0);  // about ng itself the mirror direction is always above
        CHECK(rays.bent == 0);
    }
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("bspline"));
    RayCounts on, off;
    const Image bentPicture = Tracer(scene, objects, {1, true, true}, 1).render(size, &on);
    const Image unbentPicture = Tracer(scene, objects, {1, true, false}, 1).render(size, &off);
    // Counted the same either way: what the normals are, not what the tracer does with them.
    CHECK(on.mirrorBelow == off.mirrorBelow);
    CHECK(on.bent == off.bent);
    CHECK(on.mirrorBelow > 0);
    CHECK(on.bent >= on.mirrorBelow);  // every one below is bent, and some just above the margin
    // Without the bend those reflection rays are dropped; with it, every hit traces one.
    CHECK(off.reflection + off.mirrorBelow <= on.reflection);
    CHECK(on.reflection == on.hits);  // every camera hit reflects once, and nothing is hit again
    int differing = 0;
    for (std::size_t i = 0; i < bentPicture.pixels.size(); ++i)
        differing += glm::length(bentPicture.pixels[i] - unbentPicture.pixels[i]) > 1e-3f;
    CHECK(differing >= int(on.mirrorBelow) / 2);
}

TEST_CASE("tracer: zebra and normal shading trace no secondary rays and show the normal", "[tracer][zebra]") {
    const Scene scene = parseScene(kBallScene, "ball", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("phong"));
    RayCounts zebraRays;
    const Tracer zebra(scene, objects, {1, true, true, ShadingMode::Zebra}, 1);
    const Image picture = zebra.render({32, 32, 1, 1, ""}, &zebraRays);
    CHECK(zebraRays.shadow == 0);
    CHECK(zebraRays.reflection == 0);
    int light = 0, dark = 0;
    for (const glm::vec3& p : picture.pixels) light += p.x == 0.9f, dark += p.x == 0.1f;
    CHECK(light > 20);
    CHECK(dark > 20);
    // A ray straight at the ball's front (its point nearest the camera at y = -1): the normal
    // there is about -y, in false colour (0.5, 0, 0.5) roughly.
    const Tracer normals(scene, objects, {1, true, true, ShadingMode::Normals}, 1);
    const glm::vec3 c = normals.intensity({{0.f, -4.f, 1.f}, {0.f, 1.f, 0.f}});
    CHECK(c.x == Approx(0.5f).margin(0.05f));
    CHECK(c.y == Approx(0.f).margin(0.01f));
    CHECK(c.z == Approx(0.5f).margin(0.05f));
    // The zebra sees the view reflected about that normal: back towards the camera, elevation 0,
    // the first band above the horizon (light, with an even count of bands).
    CHECK(zebra.intensity({{0.f, -4.f, 1.0f}, {0.f, 1.f, 0.f}}).x == zebraStripe(glm::vec3(0.f, -1.f, 0.f), 12));
}
