// Where an object's triangles come from: generators at the paper's face counts, mesh files through
// bsnormal::loadMesh, their normals dropped before they split vertices unless they are asked for.
#include "scene_mesh.hpp"

#include "edge_counts.hpp"
#include "temp_file.hpp"

#include <catch2/catch.hpp>

using namespace bsn_render;
using bsn_render::test::TempFile;
using Catch::Matchers::Contains;

namespace {

// A tetrahedron with one normal per face, as an exporter writes flat shading: every corner names
// its face's normal, so the loader makes three vertices of each face's own.
constexpr std::string_view kFaceNormalTetrahedron = R"(v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
vn 0 0 -1
vn 0 -1 0
vn -1 0 0
vn 0.57735 0.57735 0.57735
f 1//1 3//1 2//1
f 1//2 2//2 4//2
f 1//3 4//3 3//3
f 2//4 3//4 4//4
)";

MeshSource file(const TempFile& f, bool fileNormals = false) {
    return {MeshSource::Kind::File, f.path().filename().string(), f.path(), fileNormals};
}


}  // namespace

TEST_CASE("loadSceneMesh: the paper's models at the paper's face counts", "[scene mesh]") {
    auto faces = [](const char* name) { return loadSceneMesh({MeshSource::Kind::Generator, name, {}}).mesh.triangles.size(); };
    CHECK(faces("ball") == 960);
    CHECK(faces("torus") == 1152);
    CHECK(faces("cone") == 62);
    CHECK(faces("icosphere") == 80);
    CHECK(faces("plane") == 2);
    CHECK(loadSceneMesh({MeshSource::Kind::Generator, "cone", {}}).creaseDegrees == 60.f);
}

TEST_CASE("loadSceneMesh: a file's per-face normals are dropped and split no vertex", "[scene mesh]") {
    const TempFile obj("tetrahedron.obj", kFaceNormalTetrahedron);
    const SceneMesh computed = loadSceneMesh(file(obj));
    CHECK(computed.mesh.positions.size() == 4);
    CHECK(computed.mesh.triangles.size() == 4);
    CHECK(computed.mesh.normals.empty());   // bsnormal computes them
    CHECK(test::boundaryEdges(computed.mesh.triangles) == 0);  // closed: smooth across every edge
    CHECK(computed.creaseDegrees == 180.f);
}

TEST_CASE("loadSceneMesh: 'normals file' keeps the file's normals and the vertices they split", "[scene mesh]") {
    const TempFile obj("tetrahedron.obj", kFaceNormalTetrahedron);
    const SceneMesh own = loadSceneMesh(file(obj, true));
    CHECK(own.mesh.positions.size() == 12);
    REQUIRE(own.mesh.normals.size() == 12);
    CHECK(own.mesh.normals[0] == glm::vec3(0, 0, -1));
    CHECK(test::boundaryEdges(own.mesh.triangles) == 12);  // the file's hard edges stay hard
}

TEST_CASE("loadSceneMesh: bad mesh files are errors naming the file", "[scene mesh][bad input]") {
    const TempFile noNormals("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK(loadSceneMesh(file(noNormals)).mesh.triangles.size() == 1);
    CHECK_THROWS_WITH(loadSceneMesh(file(noNormals, true)), Contains("plain.obj") && Contains("no normal for every vertex"));

    const TempFile broken("broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    CHECK_THROWS_WITH(loadSceneMesh(file(broken)), Contains("broken.obj:4: vertex index 9"));  // file, line, what
    CHECK_THROWS_WITH(loadSceneMesh({MeshSource::Kind::File, "missing.obj", "/nonexistent/missing.obj"}),
                      Contains("/nonexistent/missing.obj"));
}

TEST_CASE("loadSceneMeshes: one mesh per object, and a failure names the object", "[scene mesh][bad input]") {
    const TempFile broken("broken.obj", "v 0 0 0\nf 1 1 1 1\nf 1 2\n");
    const Scene scene = parseScene("camera position 0 -5 0 look_at 0 0 0\nobject ball\nobject file " +
                                       broken.path().filename().string() + "\n",
                                   "t.scene", broken.path().parent_path());
    CHECK_THROWS_WITH(loadSceneMeshes(scene), Contains("object on line 3 (" + broken.path().filename().string() + ")"));
    const Scene two = parseScene("camera position 0 -5 0 look_at 0 0 0\nobject ball\nobject torus\n", "t", ".");
    const auto meshes = loadSceneMeshes(two);
    REQUIRE(meshes.size() == 2);
    CHECK(meshes[1].mesh.triangles.size() == 1152);
}

TEST_CASE("loadSceneMesh: the paper's Monkey (suzanne.obj) as the default scene ships it", "[scene mesh]") {
    const std::filesystem::path path = std::filesystem::path(__FILE__).parent_path().parent_path() / "models/suzanne.obj";
    const SceneMesh monkey = loadSceneMesh({MeshSource::Kind::File, "suzanne.obj", path});
    CHECK(monkey.mesh.triangles.size() == 968);  // the paper's count
    CHECK(monkey.mesh.normals.empty());
    // The file's 42 open boundary edges (around the eyes), none more: its per-corner normals split
    // no vertex, and the two eye corners that only touch stay apart, as the file has them.
    CHECK(test::boundaryEdges(monkey.mesh.triangles) == 42);
}
