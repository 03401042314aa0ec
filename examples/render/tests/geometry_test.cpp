// Objects made ready to trace: transforms baked in, subdivision, fit, the floor's own method.
#include "builtin_scenes.hpp"
#include "edge_counts.hpp"
#include "geometry.hpp"
#include "scene_mesh.hpp"

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

#include <map>

using namespace bsn_render;
using Catch::Matchers::Contains;

TEST_CASE("prepareObjects: subdiv:K subdivides the run's objects, not a floor with its own method", "[geometry]") {
    const Scene scene = defaultScene();  // floor (method flat), ball 960, suzanne 968, torus 1152
    const auto meshes = loadSceneMeshes(scene);
    const auto coarse = prepareObjects(scene, meshes, parseMethod("bspline"));
    const auto fine = prepareObjects(scene, meshes, parseMethod("subdiv:1"));
    CHECK(triangleCount(coarse) == 960 + 968 + 1152);
    // suzanne.obj has one edge with four faces (its file's defect): Loop subdivision, on OpenMesh's
    // manifold mesh, drops two of them and says so on stderr.
    CHECK(triangleCount(fine) == 4 * (960 + 966 + 1152));
    CHECK(fine[0].mesh.triangles.size() == 2);
    CHECK(fine[0].field.method() == bsnormal::Method::Flat);
    CHECK(fine[1].field.method() == bsnormal::Method::Phong);  // the baseline: subdivide, then Phong
    CHECK(coarse[1].field.method() == bsnormal::Method::BSpline);
}

TEST_CASE("prepareObjects: the transform is baked into the positions, normals follow it", "[geometry]") {
    Scene scene = parseScene("camera position 0 -5 0 look_at 0 0 0\nobject ball scale 2 translate 0 0 3\n"
                             "object plane scale -1 1 1\n", "t", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("phong"));
    for (const glm::vec3& p : objects[0].mesh.positions) CHECK(glm::length(p - glm::vec3(0, 0, 3)) == Approx(2.f).margin(1e-5));
    // The ball's normal at a vertex points away from its centre.
    const glm::uvec3 t = objects[0].mesh.triangles[100];
    const glm::vec3 radial = glm::normalize(objects[0].mesh.positions[t[0]] - glm::vec3(0, 0, 3));
    CHECK(glm::dot(objects[0].field.vertexNormal(100, 0), radial) > 0.99f);
    // A mirroring scale keeps the plane's normal up (+z): the winding is swapped back.
    CHECK(objects[1].field.evaluateNormal(0, {0.3f, 0.3f}).z == Approx(1.f));
}

TEST_CASE("prepareObjects: fit puts the coarse mesh into [-1,1]^2 x [0,2] on the floor", "[geometry]") {
    const Scene scene = stageScene({.mesh = {MeshSource::Kind::Generator, "torus", {}}});
    for (const char* method : {"flat", "subdiv:2"}) {
        const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod(method));
        glm::vec3 low(1e9f), high(-1e9f);
        for (const glm::vec3& p : objects[1].mesh.positions) low = glm::min(low, p), high = glm::max(high, p);
        INFO(method);
        CHECK(low.z >= -1e-5f);
        CHECK(std::max(high.x - low.x, high.y - low.y) <= 2.f + 1e-5f);
        if (std::string(method) == "flat") {
            CHECK(low.z == Approx(0.f).margin(1e-5));
            CHECK(high.x - low.x == Approx(2.f));
        }
    }
}

TEST_CASE("prepareObjects: subdivision closes seams first, so the cone stays closed", "[geometry]") {
    // The cone's apex is one vertex per side face (a crease); unwelded, Loop subdivision would
    // treat every side edge as an open boundary and fray the cone into strips.
    const Scene scene = parseScene("camera position 0 -5 0 look_at 0 0 0\nobject cone\n", "t", ".");
    const auto objects = prepareObjects(scene, loadSceneMeshes(scene), parseMethod("subdiv:1"));
    CHECK(objects[0].mesh.triangles.size() == 4 * 62);
    const std::map<int, int> edges = test::edgesByFaceCount(objects[0].mesh.triangles);
    CHECK(edges.size() == 1);  // every edge has two faces
    CHECK(edges.begin()->first == 2);
}
