#include "builtin_scenes.hpp"
#include "scene.hpp"

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>

using namespace bsn_render;
using Catch::Matchers::Contains;

namespace {

Scene parse(const std::string& text) { return parseScene(text, "t.scene", "/scenes"); }

glm::vec3 apply(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.f)); }

bool near(glm::vec3 a, glm::vec3 b) { return glm::length(a - b) < 1e-5f; }

const std::string kCamera = "camera position 0 -5 1 look_at 0 0 0\n";

}  // namespace

TEST_CASE("parseScene: every statement and key is read", "[scene]") {
    const Scene s = parse(R"(# a comment line
camera position 1 2 3  look_at 0 0 1  up 0 1 0  fov 45   # trailing comment
ambient 0.5 0.25 1
background 0.1
bounces 3
light position 4 5 6 intensity 7
light position -1 0 2 intensity 1 2 3
material shiny color 0.1 0.2 0.3 ambient 0.4 diffuse 0.5 specular 0.6 shininess 70 reflect 0.8

object ball material shiny method pn crease 30 scale 2 translate 1 0 0
object file meshes/a.obj normals file up y fit
)");
    CHECK(s.camera.position == glm::vec3(1, 2, 3));
    CHECK(s.camera.lookAt == glm::vec3(0, 0, 1));
    CHECK(s.camera.up == glm::vec3(0, 1, 0));
    CHECK(s.camera.fovDegrees == 45.f);
    CHECK(s.ambient == glm::vec3(0.5f, 0.25f, 1.f));
    CHECK(s.background == glm::vec3(0.1f));
    CHECK(s.bounces == 3);
    REQUIRE(s.lights.size() == 2);
    CHECK(s.lights[0].intensity == glm::vec3(7.f));
    CHECK(s.lights[1].position == glm::vec3(-1, 0, 2));
    CHECK(s.lights[1].intensity == glm::vec3(1, 2, 3));

    REQUIRE(s.materials.size() == 2);  // the default material and "shiny"
    const Material& m = s.materials[1];
    CHECK(m.name == "shiny");
    CHECK(m.color == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(m.ambient == 0.4f);
    CHECK(m.diffuse == 0.5f);
    CHECK(m.specular == 0.6f);
    CHECK(m.shininess == 70.f);
    CHECK(m.reflect == 0.8f);

    REQUIRE(s.objects.size() == 2);
    const SceneObject& ball = s.objects[0];
    CHECK(ball.mesh.kind == MeshSource::Kind::Generator);
    CHECK(ball.mesh.name == "ball");
    CHECK(ball.material == 1);
    CHECK(ball.method == ShadingMethod{bsnormal::Method::PN, 0});
    CHECK(ball.creaseDegrees == 30.f);
    CHECK(ball.line == 10);
    CHECK(!ball.fit);
    CHECK(near(apply(ball.transform, {1, 1, 1}), {3, 2, 2}));

    const SceneObject& file = s.objects[1];
    CHECK(file.mesh.kind == MeshSource::Kind::File);
    CHECK(file.mesh.name == "meshes/a.obj");
    CHECK(file.mesh.path == std::filesystem::path("/scenes/meshes/a.obj"));  // relative to the scene's folder
    CHECK(file.material == 0);
    CHECK(file.fit);
    CHECK(file.up == UpAxis::Y);
    CHECK(file.mesh.fileNormals);
    CHECK(!file.method);
    CHECK(ball.up == UpAxis::Z);
    CHECK(!ball.mesh.fileNormals);
}

TEST_CASE("parseScene: transforms apply in the order written", "[scene]") {
    const Scene s = parse(kCamera + "object cone rotate z 90 translate 1 0 0\nobject cone translate 1 0 0 rotate z 90\n"
                                    "object cone scale 1 2 3\n");
    CHECK(near(apply(s.objects[0].transform, {1, 0, 0}), {1, 1, 0}));  // rotated to (0,1,0), then moved
    CHECK(near(apply(s.objects[1].transform, {1, 0, 0}), {0, 2, 0}));  // moved to (2,0,0), then rotated
    CHECK(near(apply(s.objects[2].transform, {1, 1, 1}), {1, 2, 3}));
}

TEST_CASE("parseScene: defaults and redefining the default material", "[scene]") {
    const Scene s = parse(kCamera + "material default color 0.5\nobject torus\n");
    CHECK(s.bounces == 1);
    CHECK(s.lights.empty());
    CHECK(s.camera.up == glm::vec3(0, 0, 1));
    REQUIRE(s.materials.size() == 1);
    CHECK(s.materials[0].color == glm::vec3(0.5f));
    CHECK(s.objects[0].material == 0);
}

TEST_CASE("parseScene: bad input names the file, the line and what was expected", "[scene][bad input]") {
    struct Case {
        std::string text, message;
    };
    const Case cases[] = {
        {"", "t.scene: no 'camera' line"},
        {kCamera, "t.scene: no 'object' line"},
        {kCamera + "object ball\nlamp position 0 0 0", "t.scene:3: lamp: unknown statement"},
        {kCamera + kCamera + "object ball", "t.scene:2: camera: a second camera (the first is on line 1)"},
        {"camera position 0 0 0\nobject ball", "t.scene:1: camera: needs 'position X Y Z' and 'look_at X Y Z'"},
        {"camera position 0 0 0 look_at 0 0 0\nobject ball", "t.scene:1: camera: position and look_at are the same point"},
        {"camera position 0 -5 0 look_at 0 0 0 up 0 1 0\nobject ball", "up must not be zero nor parallel"},
        {"camera position 0 -5 0 look_at 0 0 0 fov 180\nobject ball", "fov (degrees) must be in [1, 179], got 180"},
        {"camera position 0 -5 x look_at 0 0 0\nobject ball", "t.scene:1: camera: expected position (3 numbers) (a finite number), got 'x'"},
        {"camera position 0 -5 nan look_at 0 0 0\nobject ball", "got 'nan'"},
        {"camera position 0 -5 0 look_at 0 0 0 position 1 1 1\nobject ball", "'position' given twice"},
        {"camera position 0 -5 0 look_at 0 0 0 zoom 2\nobject ball", "unknown key 'zoom'"},
        {kCamera + "light position 1 2 3\nobject ball", "t.scene:2: light: needs 'position X Y Z' and 'intensity I'"},
        {kCamera + "light position 1 2 3 intensity 1 2\nobject ball", "(1 or 3 numbers)"},
        {kCamera + "light position 1 2 3 intensity -1\nobject ball", "intensity must be in [0, 1e+06], got -1"},
        {kCamera + "ambient 1 1 1 1\nobject ball", "t.scene:2: ambient: unexpected text at the end of the line"},
        {kCamera + "bounces 1.5\nobject ball", "bounces must be a whole number"},
        {kCamera + "bounces 17\nobject ball", "must be in [0, 16]"},
        {kCamera + "material\nobject ball", "t.scene:2: material: expected a material name at the end of the line"},
        {kCamera + "material m color 2\nobject ball", "color must be in [0, 1], got 2"},
        {kCamera + "material m reflect\nobject ball", "expected reflect (a number) at the end of the line"},
        {kCamera + "material m\nmaterial m\nobject ball", "t.scene:3: material: material 'm' is defined twice"},
        {kCamera + "object", "t.scene:2: object: expected a generator (ball, torus, cone, icosphere, plane) or 'file PATH'"},
        {kCamera + "object sphere", "unknown mesh 'sphere'"},
        {kCamera + "object file", "expected the mesh file's path"},
        {kCamera + "object ball material gold\nmaterial gold", "t.scene:2: object: unknown material 'gold' (define it"},
        {kCamera + "object ball method gouraud", "unknown method 'gouraud'"},
        {kCamera + "object ball method subdiv:9", "1..5"},
        {kCamera + "object ball crease 200", "crease (degrees) must be in [0, 180]"},
        {kCamera + "object ball scale 0", "scale must not be zero"},
        {kCamera + "object ball scale 1 2", "(1 or 3 numbers)"},
        {kCamera + "object ball rotate w 90", "axis must be x, y or z"},
        {kCamera + "object ball translate 1 0 0 fit", "'fit' must come before scale, rotate and translate"},
        {kCamera + "object ball color 1 0 0", "unknown key 'color'"},
        {kCamera + "object ball up x", "up: expected y or z, got 'x'"},
        {kCamera + "object ball fit up y", "'up' must come before fit, scale, rotate and translate"},
        {kCamera + "object ball normals file", "normals: only a mesh file has normals of its own"},
        {kCamera + "object file a.obj normals vertex", "normals: expected computed or file, got 'vertex'"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        CHECK_THROWS_AS(parse(c.text), SceneError);
        CHECK_THROWS_WITH(parse(c.text), Contains(c.message));
    }
}

TEST_CASE("loadSceneFile: a missing file is an error naming it", "[scene][bad input]") {
    CHECK_THROWS_WITH(loadSceneFile("/nonexistent/x.scene"), Contains("/nonexistent/x.scene: cannot open"));
}

TEST_CASE("built-in scenes: the default scene and the stage parse", "[scene]") {
    const Scene d = defaultScene();
    REQUIRE(d.objects.size() == 4);
    CHECK(d.objects[1].mesh.name == "ball");
    CHECK(d.objects[2].mesh.kind == MeshSource::Kind::File);
    CHECK(d.objects[2].up == UpAxis::Y);
    CHECK(std::filesystem::is_regular_file(d.objects[2].mesh.path));  // found beside the program's data
    CHECK(d.objects[3].mesh.name == "torus");
    CHECK(d.objects[0].method == ShadingMethod{bsnormal::Method::Flat, 0});  // the floor
    CHECK(d.lights.size() == 2);

    const Scene stage = stageScene({.mesh = {MeshSource::Kind::Generator, "cone", {}}, .up = UpAxis::Y});
    REQUIRE(stage.objects.size() == 2);
    CHECK(stage.objects[1].mesh.name == "cone");
    CHECK(stage.objects[1].fit);
    CHECK(stage.objects[1].up == UpAxis::Y);
    CHECK(stage.materials[stage.objects[1].material].name == "model");
}

TEST_CASE("the shipped scene files parse to what they write: objects, lights, camera, materials", "[scene]") {
    const std::filesystem::path dir = std::filesystem::path(__FILE__).parent_path().parent_path() / "scenes";
    auto load = [&](const char* name) {
        INFO(name);
        Scene s;
        REQUIRE_NOTHROW(s = loadSceneFile(dir / name));
        return s;
    };
    auto materialOf = [](const Scene& s, std::size_t object) { return s.materials.at(s.objects.at(object).material).name; };

    SECTION("default.scene: plane, ball, the Monkey's file and torus under two lights") {
        const Scene s = load("default.scene");
        CHECK(s.camera.position == glm::vec3(0.f, -11.8f, 4.6f));
        CHECK(s.camera.fovDegrees == 30.f);
        CHECK(s.bounces == 1);
        REQUIRE(s.lights.size() == 2);
        CHECK(s.lights[0].intensity == glm::vec3(10.f));
        CHECK(s.lights[1].intensity == glm::vec3(3.5f, 3.5f, 4.f));
        CHECK(s.materials.size() == 5);  // the default one, floor, red, gold, blue
        REQUIRE(s.objects.size() == 4);
        CHECK(s.objects[0].mesh.name == "plane");
        CHECK(s.objects[0].method == ShadingMethod{bsnormal::Method::Flat, 0});
        CHECK(materialOf(s, 0) == "floor");
        CHECK(s.objects[1].mesh.name == "ball");
        CHECK(materialOf(s, 1) == "red");
        CHECK(s.objects[2].mesh.kind == MeshSource::Kind::File);
        CHECK(s.objects[2].mesh.path.filename() == "suzanne.obj");
        CHECK(s.objects[2].up == UpAxis::Y);
        CHECK(s.objects[2].fit);
        CHECK(materialOf(s, 2) == "blue");
        CHECK(s.objects[3].mesh.name == "torus");
        CHECK(materialOf(s, 3) == "gold");
        // The built-in default scene is this file compiled in.
        const Scene builtIn = defaultScene();
        CHECK(builtIn.objects.size() == s.objects.size());
        CHECK(builtIn.lights.size() == s.lights.size());
        CHECK(builtIn.camera.position == s.camera.position);
    }
    SECTION("example.scene: six objects, a mirror, two bounces") {
        const Scene s = load("example.scene");
        CHECK(s.camera.position == glm::vec3(1.5f, -9.f, 4.2f));
        CHECK(s.camera.fovDegrees == 32.f);
        CHECK(s.ambient == glm::vec3(0.9f, 0.9f, 1.f));
        CHECK(s.bounces == 2);
        REQUIRE(s.lights.size() == 2);
        CHECK(s.lights[1].intensity == glm::vec3(3.f, 2.6f, 2.2f));
        REQUIRE(s.materials.size() == 4);  // the default one (redefined), mirror, teal, plum
        CHECK(s.materials[0].color == glm::vec3(0.7f));
        CHECK(s.materials[1].reflect == 0.8f);
        REQUIRE(s.objects.size() == 6);
        CHECK(s.objects[0].mesh.name == "plane");
        CHECK(s.objects[0].material == 0);
        CHECK(materialOf(s, 1) == "mirror");
        CHECK(s.objects[2].mesh.name == "cone");
        CHECK(s.objects[3].mesh.name == "icosphere");
        CHECK(s.objects[4].mesh.name == "torus");
        CHECK(s.objects[4].creaseDegrees == 180.f);
        CHECK(s.objects[5].mesh.path.filename() == "suzanne.obj");
        CHECK(s.objects[5].mesh.fileNormals);
    }
    SECTION("terminator.scene: two coarse spheres on a floor, one light from the side, no bounce") {
        const Scene s = load("terminator.scene");
        CHECK(s.camera.fovDegrees == 28.f);
        CHECK(s.bounces == 0);
        REQUIRE(s.lights.size() == 1);
        CHECK(s.lights[0].position == glm::vec3(6.f, -1.5f, 2.5f));
        CHECK(s.materials.size() == 3);
        REQUIRE(s.objects.size() == 3);
        CHECK(s.objects[0].mesh.name == "plane");
        CHECK(s.objects[1].mesh.name == "icosphere");
        CHECK(s.objects[2].mesh.name == "ball");
        CHECK(materialOf(s, 2) == "white");
    }
    SECTION("stage.scene: only the floor, two lights and the material 'model' for the object added to it") {
        const Scene s = load("stage.scene");
        CHECK(s.camera.position == glm::vec3(0.f, -4.4f, 2.3f));
        CHECK(s.camera.fovDegrees == 31.f);
        CHECK(s.lights.size() == 2);
        REQUIRE(s.materials.size() == 3);
        CHECK(s.materials[2].name == "model");
        REQUIRE(s.objects.size() == 1);
        CHECK(s.objects[0].mesh.name == "plane");
        CHECK(materialOf(s, 0) == "floor");
    }
}
