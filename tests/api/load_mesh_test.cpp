// loadMesh: good files of each format give exactly the faces they write; every kind of bad file
// gets an Error naming the file, the line (or byte offset) and the problem; welding is opt-in.

#include "mesh_files.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace bsnormal;
using bsnormal::test::Binary;
using bsnormal::test::Face;
using bsnormal::test::faces;
using bsnormal::test::loadText;
using Catch::Matchers::Contains;

namespace {

const std::string kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";  // four OBJ vertices

// The error loading `bytes` as `name` gives; fails the test when there is none.
std::string errorOf(const std::string& name, std::string_view bytes, const LoadOptions& options = {}) {
    try {
        loadText(name, bytes, options);
    } catch (const Error& e) {
        return e.what();
    }
    FAIL("no Error for " << name);
    return {};
}

// Checks that loading fails with a message that names file and line and contains `problem`.
void checkLineError(const std::string& name, std::string_view bytes, int line, const std::string& problem) {
    const std::string message = errorOf(name, bytes);
    INFO(message);
    CHECK(message.rfind("bsnormal: ", 0) == 0);
    CHECK_THAT(message, Contains(name + ":" + std::to_string(line) + ": ") && Contains(problem));
}

void checkByteError(const std::string& name, std::string_view bytes, std::size_t offset, const std::string& problem) {
    const std::string message = errorOf(name, bytes);
    INFO(message);
    CHECK_THAT(message, Contains(name + ": byte " + std::to_string(offset) + ": ") && Contains(problem));
}

void checkFileError(const std::string& name, std::string_view bytes, const std::string& problem) {
    const std::string message = errorOf(name, bytes);
    INFO(message);
    CHECK_THAT(message, Contains(name + ": ") && Contains(problem));
}

bool sameFaces(const std::vector<Face>& a, const std::vector<Face>& b) { return a == b; }

const glm::vec3 P0{0, 0, 0}, P1{1, 0, 0}, P2{1, 1, 0}, P3{0, 1, 0};

}  // namespace

// ---- OBJ: what is accepted ----

TEST_CASE("loadMesh OBJ: triangles and quads give the faces the file writes", "[load][obj]") {
    const Mesh mesh = loadText("quad.obj", kSquare + "f 1 2 3\nf 1 2 3 4\n");
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.normals.empty());
    CHECK(sameFaces(faces(mesh), {{P0, P1, P2}, {P0, P1, P2}, {P0, P2, P3}}));
}

TEST_CASE("loadMesh OBJ: an n-gon becomes the fan from its first vertex", "[load][obj]") {
    std::string text;
    const int n = 7;
    for (int i = 0; i < n; ++i)
        text += "v " + std::to_string(std::cos(i * 0.8)) + " " + std::to_string(std::sin(i * 0.8)) + " 0\n";
    text += "f 1 2 3 4 5 6 7\n";
    const Mesh mesh = loadText("heptagon.obj", text);
    REQUIRE(mesh.triangles.size() == n - 2);
    for (std::uint32_t i = 0; i < n - 2; ++i) CHECK(mesh.triangles[i] == glm::uvec3(0, i + 1, i + 2));
}

TEST_CASE("loadMesh OBJ: negative indices count back from the last vertex so far", "[load][obj]") {
    const Mesh relative = loadText("relative.obj", kSquare + "f -4 -3 -2\nv 5 5 5\nf -1 -5 -4\n");
    const glm::vec3 p5(5, 5, 5);
    CHECK(sameFaces(faces(relative), {{P0, P1, P2}, {p5, P0, P1}}));
}

TEST_CASE("loadMesh OBJ: CRLF, comments, blank lines, tabs, groups and materials are accepted", "[load][obj]") {
    const std::string text =
        "# a comment\r\n\r\nmtllib scene.mtl\r\no thing\r\ng part\r\ns 1\r\nusemtl red\r\n"
        "v\t0 0 0 # trailing comment\r\nv 1 0 0\r\n  v 1 1 0\r\nvt 0.5 0.5\r\n"
        "f 1/1 2/1 3/1\r\nl 1 2\r\np 3\r\n";
    const Mesh mesh = loadText("crlf.obj", text);
    CHECK(sameFaces(faces(mesh), {{P0, P1, P2}}));
}

TEST_CASE("loadMesh OBJ: mtllib names no file that is opened", "[load][obj]") {
    // Followed, /dev/zero would never end; a missing file would be an error.
    const Mesh mesh = loadText(
        "mtllib.obj", "mtllib ../../../../../../dev/zero\nmtllib missing.mtl\n" + kSquare + "usemtl x\nf 1 2 3\n");
    CHECK(mesh.triangles.size() == 1);
}

TEST_CASE("loadMesh OBJ: v with w or with a color, +signs and exponents", "[load][obj]") {
    const Mesh mesh = loadText("numbers.obj", "v 0 0 0 1\nv +1.0 0e3 -0 0.5 0.5 0.5\nv 1E0 .1e1 0.\nf 1 2 3\n");
    CHECK(sameFaces(faces(mesh), {{P0, P1, P2}}));
}

TEST_CASE("loadMesh OBJ: vn is used, and a vertex with two normals becomes two vertices", "[load][obj]") {
    // Two triangles share the edge 1-3; vertex 1 has normal 1 in one face and 2 in the other.
    const std::string text = kSquare +
                             "vn 0 0 1\nvn 0 0.6 0.8\nvn 0 0 1\n"
                             "f 1//1 2//1 3//1\nf 1//2 3//3 4//2\n";
    const Mesh mesh = loadText("normals.obj", text);
    REQUIRE(mesh.normals.size() == mesh.positions.size());
    CHECK(sameFaces(faces(mesh), {{P0, P1, P2}, {P0, P2, P3}}));
    // Vertex 1 twice (two normals); vertex 3 once, because vn 1 and vn 3 are the same vector.
    CHECK(mesh.positions.size() == 5);
    CHECK(mesh.triangles[0] == glm::uvec3(0, 1, 2));
    CHECK(mesh.triangles[1] == glm::uvec3(3, 2, 4));
    const glm::vec3 expected[][3] = {{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, {{0, 0.6f, 0.8f}, {0, 0, 1}, {0, 0.6f, 0.8f}}};
    for (int t = 0; t < 2; ++t)
        for (int k = 0; k < 3; ++k) CHECK(mesh.normals[mesh.triangles[t][k]] == expected[t][k]);
    // The same vertices, whatever the build does with them.
    CHECK(test::isUnit(NormalField::build(mesh.view()).evaluateNormal(1, {0.2f, 0.3f})));
}

TEST_CASE("loadMesh: keepNormals false drops the file's normals before they split vertices", "[load][obj][ply]") {
    // The OBJ of the test above: with its normals, vertex 1 would be two vertices.
    const std::string obj = kSquare + "v 5 5 5\nvn 0 0 1\nvn 0 0.6 0.8\nf 1//1 2//1 3//1\nf 1//2 3//1 4//2\n";
    const Mesh mesh = loadText("normals.obj", obj, {.keepNormals = false});
    CHECK(mesh.normals.empty());
    CHECK(mesh.positions.size() == 5);  // the file's vertices, the unused one included
    CHECK(mesh.triangles[0] == glm::uvec3(0, 1, 2));
    CHECK(mesh.triangles[1] == glm::uvec3(0, 2, 3));
    // Still read and checked: a zero-length normal or a bad normal index is an error.
    CHECK_THAT(errorOf("zero.obj", kSquare + "vn 0 0 0\nf 1//1 2//1 3//1\n", {.keepNormals = false}),
               Contains("zero.obj:5:") && Contains("normal has zero length"));
    CHECK_THAT(errorOf("index.obj", kSquare + "vn 0 0 1\nf 1//1 2//2 3//1\n", {.keepNormals = false}),
               Contains("index.obj:6:"));

    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
    CHECK(loadText("normals.ply", ply).normals.size() == 3);
    const Mesh plain = loadText("normals.ply", ply, {.keepNormals = false});
    CHECK(plain.normals.empty());
    CHECK(plain.positions.size() == 3);
}

TEST_CASE("loadMesh OBJ: v/vt/vn corners, with normals dropped when some corners have none", "[load][obj]") {
    const std::string head = kSquare + "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n";
    const Mesh all = loadText("all.obj", head + "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/2/1\n");
    CHECK(all.normals.size() == 4);
    CHECK(sameFaces(faces(all), {{P0, P1, P2}, {P0, P2, P3}}));
    const Mesh some = loadText("some.obj", head + "f 1/1/1 2/2/1 3/3/1\nf 1/1 3/3 4/2\n");
    CHECK(some.normals.empty());
    CHECK(some.positions.size() == 4);
    CHECK(sameFaces(faces(some), {{P0, P1, P2}, {P0, P2, P3}}));
}

TEST_CASE("loadMesh OBJ: a degenerate face is kept as written", "[load][obj]") {
    const Mesh mesh = loadText("degenerate.obj", kSquare + "f 1 1 2\nf 1 2 3\n");
    CHECK(mesh.triangles.size() == 2);
    CHECK(mesh.triangles[0] == glm::uvec3(0, 0, 1));
}

// The cost of this and the next two inputs is measured in benchmarks/load_benchmark.cpp (time per
// element at two sizes), not timed here.
TEST_CASE("loadMesh OBJ: a 100000-vertex polygon loads as one fan", "[load][obj]") {
    const int n = 100000;
    std::string text;
    for (int i = 0; i < n; ++i)
        text += "v " + std::to_string(std::cos(i * 6.283185 / n)) + " " + std::to_string(std::sin(i * 6.283185 / n)) +
                " 0\n";
    text += "f";
    for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
    text += "\n";
    const Mesh mesh = loadText("huge_polygon.obj", text);
    CHECK(mesh.triangles.size() == n - 2);
    CHECK(mesh.triangles.back() == glm::uvec3(0, n - 2, n - 1));
}

TEST_CASE("loadMesh OBJ: one very long line is loaded or rejected like a short one", "[load][obj]") {
    const std::size_t length = 8u << 20;  // 8 MiB
    CHECK(
        loadText("long_comment.obj", "#" + std::string(length, 'x') + "\n" + kSquare + "f 1 2 3\n").triangles.size() ==
        1);
    checkLineError("long_garbage.obj", "v 1 2 " + std::string(length, '7') + "x\n", 1, "bad number '777");
    std::string face = kSquare + "f";
    while (face.size() < length) face += " 1 2 3 4";
    CHECK(loadText("long_face.obj", face + "\n").triangles.size() == (face.size() - kSquare.size() - 1) / 2 - 2);
}

// ---- OBJ: what is rejected ----

TEST_CASE("loadMesh OBJ: bad numbers name file, line and record", "[load][obj][bad input]") {
    checkLineError("abc.obj", kSquare + "v 1 abc 3\nf 1 2 3\n", 5, "bad number 'abc' in vertex");
    checkLineError("suffix.obj", "v 1 2 3x\n", 1, "bad number '3x' in vertex");
    checkLineError("hex.obj", "v 0x10 2 3\n", 1, "bad number '0x10' in vertex");
    checkLineError("exponent.obj", "v 1e 2 3\n", 1, "bad number '1e' in vertex");
    checkLineError("comma.obj", "v 1,5 2 3\n", 1, "bad number '1,5' in vertex");
    checkLineError("signs.obj", "v +-1 2 3\n", 1, "bad number '+-1' in vertex");
    checkLineError("vn.obj", "vn 0 zero 1\n", 1, "bad number 'zero' in normal");
    checkLineError("vt.obj", "vt 0.5 half\n", 1, "bad number 'half' in texture coordinate");
    checkLineError("index.obj", kSquare + "f 1 2 three\n", 5, "bad number 'three' in vertex index of face");
}

TEST_CASE("loadMesh OBJ: NaN, infinity and overflow are rejected", "[load][obj][bad input]") {
    for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "+inf", "nan(1)"})
        checkLineError("nan.obj", kSquare + "v 0 " + bad + " 0\n", 5,
                       "'" + std::string(bad) + "' in vertex is not a finite number");
    checkLineError("overflow.obj", "v 1e39 0 0\n", 1, "number '1e39' in vertex is out of range");
    checkLineError("overflow.obj", "v 1e999 0 0\n", 1, "number '1e999' in vertex is out of range");
    checkLineError("nan_normal.obj", "vn nan 0 1\n", 1, "'nan' in normal is not a finite number");
    checkLineError("big_index.obj", kSquare + "f 1 2 99999999999999999999\n", 5, "out of range");
    // Below float's range is a number float cannot resolve: it rounds, to zero here.
    CHECK(loadText("tiny.obj", "v 1e-50 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n").positions[0].x == 0.0f);
}

TEST_CASE("loadMesh OBJ: index 0 and out-of-range indices are rejected", "[load][obj][bad input]") {
    checkLineError("zero.obj", kSquare + "f 0 1 2\n", 5, "vertex index 0 in face: OBJ indices start at 1");
    checkLineError("high.obj", kSquare + "f 1 2 5\n", 5, "vertex index 5 in face is out of range: 4 vertices so far");
    checkLineError("low.obj", kSquare + "f -1 -2 -5\n", 5,
                   "vertex index -5 in face is out of range: 4 vertices so far");
    // A face may not use a vertex defined after it.
    checkLineError("later.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 1 1 0\n", 3, "vertex index 3 in face is out of range");
    // The cases that write out of bounds in OpenMesh's reader.
    checkLineError("vt.obj", kSquare + "vt 0 0\nf 1/1 2/1 99/1\n", 6, "vertex index 99 in face is out of range");
    checkLineError("vt_index.obj", kSquare + "vt 0 0\nf 1/1 2/1 3/2\n", 6,
                   "texture coordinate index 2 in face is out of range: 1 texture coordinates so far");
    checkLineError("vn_neg.obj", kSquare + "vn 0 0 1\nf 1//1 2//1 -99//1\n", 6,
                   "vertex index -99 in face is out of range");
    checkLineError("vn_index.obj", kSquare + "vn 0 0 1\nf 1//1 2//1 3//-2\n", 6,
                   "normal index -2 in face is out of range: 1 normals so far");
    checkLineError("vn_zero.obj", kSquare + "vn 0 0 1\nf 1//1 2//0 3//1\n", 6,
                   "normal index 0 in face: OBJ indices start at 1");
    checkLineError("segv.obj", kSquare + "vt 0 0\nf 1/1 2/1 2000000000/1\n", 6,
                   "vertex index 2000000000 in face is out of range");
}

TEST_CASE("loadMesh OBJ: malformed face vertices are rejected", "[load][obj][bad input]") {
    checkLineError("slash.obj", kSquare + "vt 0 0\nvn 0 0 1\nf /1/1 /1/1 /1/1\n", 7,
                   "face vertex '/1/1' has no vertex index");
    checkLineError("trailing.obj", kSquare + "f 1/ 2/ 3/\n", 5, "bad face vertex '1/'");
    checkLineError("empty_vn.obj", kSquare + "f 1// 2// 3//\n", 5, "bad face vertex '1//'");
    checkLineError("four.obj", kSquare + "vt 0 0\nvn 0 0 1\nf 1/1/1/1 2 3\n", 7, "bad face vertex '1/1/1/1'");
}

TEST_CASE("loadMesh OBJ: faces with fewer than 3 vertices are rejected", "[load][obj][bad input]") {
    checkLineError("two.obj", kSquare + "f 1 2\n", 5, "face has 2 vertices, at least 3 needed");
    checkLineError("one.obj", kSquare + "f 1\n", 5, "face has 1 vertex, at least 3 needed");
    checkLineError("none.obj", kSquare + "f\n", 5, "face has 0 vertices, at least 3 needed");
}

TEST_CASE("loadMesh OBJ: truncated lines are rejected", "[load][obj][bad input]") {
    checkLineError("v.obj", kSquare + "v 1 2\nf 1 2 3\n", 5, "truncated line: vertex has 2 coordinates, 3 expected");
    checkLineError("v0.obj", "v\n", 1, "truncated line: vertex has 0 coordinates");
    checkLineError("vn.obj", "vn 0 1\n", 1, "truncated line: normal has 2 numbers, 3 expected");
    checkLineError("vt.obj", "vt\n", 1, "truncated line: texture coordinate has no numbers");
    checkLineError("v5.obj", "v 1 2 3 4 5\n", 1, "vertex has 5 numbers");
    checkLineError("v7.obj", "v 1 2 3 4 5 6 7\n", 1, "vertex has more than 6 numbers");
    checkLineError("vn4.obj", "vn 1 2 3 4\n", 1, "normal has more than 3 numbers");
}

TEST_CASE("loadMesh OBJ: one malformed v line fails instead of shifting later faces", "[load][obj][bad input]") {
    // OpenMesh drops such a line silently, and every later index then names the wrong vertex.
    checkLineError("shift.obj", "v 0 0 0\nv 1 0 0\nv 1 O 0\nv 0 1 0\nf 1 2 4\n", 3, "bad number 'O' in vertex");
    checkLineError("shift.obj", "v 0 0 0\nv 1 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 4\n", 3, "not a finite number");
}

TEST_CASE("loadMesh OBJ: a zero-length normal is rejected", "[load][obj][bad input]") {
    checkLineError("zero_normal.obj", kSquare + "vn 0 0 0\nf 1//1 2//1 3//1\n", 5, "normal has zero length");
}

TEST_CASE("loadMesh OBJ: unknown statements, free-form geometry and continuations are rejected",
          "[load][obj][bad input]") {
    checkLineError("unknown.obj", kSquare + "vx 1 2 3\n", 5, "unknown statement 'vx'");
    checkLineError("curve.obj", kSquare + "cstype bspline\n", 5, "free-form geometry ('cstype') is not supported");
    checkLineError("continued.obj", kSquare + "f 1 2 \\\n 3\n", 5, "line continuation");
}

TEST_CASE("loadMesh OBJ: empty files, comments only and binary garbage are rejected", "[load][obj][bad input]") {
    checkFileError("empty.obj", "", "empty file");
    checkFileError("comments.obj", "# nothing\n\n# here\n", "no faces");
    checkFileError("points.obj", kSquare, "no faces (4 vertices and no face)");
    checkLineError("nul.obj", kSquare + "f 1 2 3\n" + std::string("\0\x01\x02", 3), 6, "unexpected byte 0x00");
    checkLineError("cr.obj", "v 0 0 0\rv 1 0 0\n", 1, "unexpected byte 0x0d");
    // Random bytes: always an error (which one depends on the bytes), never a mesh.
    std::mt19937 random(7);
    for (int trial = 0; trial < 50; ++trial) {
        std::string garbage(200, '\0');
        for (char& c : garbage) c = static_cast<char>(random());
        CHECK_THAT(errorOf("garbage.obj", garbage), Contains("garbage.obj"));
    }
    checkLineError("utf8.obj", "\xc3\xa9t\xc3\xa9 1 2 3\n", 1, "unknown statement '\\xc3\\xa9t\\xc3\\xa9'");
}

TEST_CASE("loadMesh OBJ: messages quote at most 40 bytes of a token", "[load][obj][bad input]") {
    const std::string message = errorOf("long_token.obj", "v " + std::string(1000, 'z') + " 0 0\n");
    CHECK_THAT(message, Contains("'" + std::string(40, 'z') + "...'"));
    CHECK(message.size() < 200);
}

// ---- PLY ----

namespace {

const std::string kPlyAsciiHeader =
    "ply\nformat ascii 1.0\ncomment made by hand\n"
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";

// A square (as a quad) in binary PLY, positions as `Coordinate`, indices as `Index`.
template <class Coordinate, class Index>
std::string binaryPlySquare(bool bigEndian, const char* indexName = "vertex_indices") {
    Binary b;
    b.bigEndian = bigEndian;
    const char* coordinate = sizeof(Coordinate) == 8 ? "double" : "float";
    const char* index = std::is_signed_v<Index> ? "int" : "uint";
    b.text(std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") + " 1.0\n");
    b.text("element vertex 4\nproperty " + std::string(coordinate) + " x\nproperty " + coordinate + " y\nproperty " +
           coordinate + " z\nproperty uchar red\n");
    b.text("element face 1\nproperty list uchar " + std::string(index) + " " + indexName + "\nend_header\n");
    for (const glm::vec3& p : {P0, P1, P2, P3})
        b.put(Coordinate(p.x)).put(Coordinate(p.y)).put(Coordinate(p.z)).put(std::uint8_t(200));
    b.put(std::uint8_t(4)).put(Index(0)).put(Index(1)).put(Index(2)).put(Index(3));
    return b.bytes;
}

}  // namespace

TEST_CASE("loadMesh PLY: ASCII with normals, extra properties and elements", "[load][ply]") {
    const std::string text =
        "ply\r\nformat ascii 1.0\r\nobj_info test\r\n"
        "element vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
        "property float nx\r\nproperty float ny\r\nproperty float nz\r\nproperty uchar red\r\n"
        "property list uchar float extra\r\n"
        "element face 2\r\nproperty list uchar int vertex_indices\r\nproperty list uchar float texcoord\r\n"
        "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nend_header\r\n"
        "0 0 0 0 0 1 255 0\r\n1 0 0 0 0 1 0 2 0.5 0.5\r\n1 1 0 0 0 2 7 1 3\r\n0 1 0 0 0 1 1 0\r\n"
        "3 0 1 2 6 0 0 1 0 1 1\r\n4 0 1 2 3 0\r\n\r\n0 1\r\n";
    const Mesh mesh = loadText("ascii.ply", text);
    CHECK(sameFaces(faces(mesh), {{P0, P1, P2}, {P0, P1, P2}, {P0, P2, P3}}));
    REQUIRE(mesh.normals.size() == 4);
    CHECK(mesh.normals[2] == glm::vec3(0, 0, 2));
}

TEST_CASE("loadMesh PLY: binary little- and big-endian, float and double, int and uint", "[load][ply]") {
    const std::vector<Face> square = {{P0, P1, P2}, {P0, P2, P3}};
    CHECK(sameFaces(faces(loadText("le.ply", binaryPlySquare<float, std::int32_t>(false))), square));
    CHECK(sameFaces(faces(loadText("be.ply", binaryPlySquare<float, std::int32_t>(true))), square));
    CHECK(sameFaces(faces(loadText("le_double.ply", binaryPlySquare<double, std::uint32_t>(false))), square));
    CHECK(sameFaces(faces(loadText("be_double.ply", binaryPlySquare<double, std::uint32_t>(true, "vertex_index"))),
                    square));
}

TEST_CASE("loadMesh PLY: header errors name the line", "[load][ply][bad input]") {
    checkFileError("magic.ply", "plyx\nformat ascii 1.0\n", "not a PLY file: it does not start with 'ply'");
    checkFileError("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 0\n",
                   "truncated PLY header: no end_header line");
    checkLineError("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", 2,
                   "unsupported PLY format 'binary_middle_endian'");
    checkLineError("version.ply", "ply\nformat ascii 2.0\nend_header\n", 2, "unsupported PLY version '2.0'");
    checkLineError("no_format.ply", "ply\nelement vertex 0\nend_header\n", 2, "no format line");
    checkLineError("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", 4,
                   "unknown PLY type 'float128'");
    checkLineError("count.ply", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", 3, "negative element count");
    checkLineError("count.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n", 3,
                   "bad number 'many' in element count");
    checkLineError("no_x.ply",
                   "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n0 0\n", 3,
                   "vertex has no property x");
    checkLineError("nx.ply", kPlyAsciiHeader + "property float nx\nend_header\n", 4,
                   "some of nx, ny, nz but not all three");
    checkLineError("faces.ply",
                   kPlyAsciiHeader + "element face 1\nproperty list uchar float vertex_indices\nend_header\n", 8,
                   "is not a list of integers");
    checkLineError("no_list.ply", kPlyAsciiHeader + "element face 1\nproperty int vertex_indices\nend_header\n", 8,
                   "is not a list of integers");
    checkLineError("strips.ply",
                   kPlyAsciiHeader + "element tristrips 1\nproperty list int int vertex_indices\nend_header\n", 8,
                   "triangle strips ('tristrips') are not supported");
    checkLineError("dup.ply", kPlyAsciiHeader + "property float x\nend_header\n", 8, "second property named 'x'");
    checkLineError("unknown.ply", kPlyAsciiHeader + "elephant 3\nend_header\n", 8,
                   "unknown PLY header line 'elephant'");
}

TEST_CASE("loadMesh PLY: counts the file cannot hold allocate nothing and end in truncated", "[load][ply][bad input]") {
    const std::string binaryHeader =
        "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n";
    checkByteError("claims.ply", binaryHeader + std::string(100, '\0'), binaryHeader.size() + 100,
                   "truncated: the file ends inside vertex 8");
    checkFileError("claims.ply",
                   kPlyAsciiHeader +
                       "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n"
                       "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n",
                   "truncated: the file ends before face 1 (the header says 4000000000)");
    checkLineError("huge.ply",
                   "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n",
                   3, "more than 4294967295 vertices");
    checkLineError("max.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\nend_header\n",
                   3, "out of range");
}

TEST_CASE("loadMesh PLY: ASCII records are one per line, checked value by value", "[load][ply][bad input]") {
    const std::string faces1 = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const std::string good = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    CHECK(loadText("good.ply", kPlyAsciiHeader + faces1 + good + "3 0 1 2\n").triangles.size() == 1);
    checkLineError("short.ply", kPlyAsciiHeader + faces1 + "0 0 0\n1 0\n0 1 0\n1 1 0\n3 0 1 2\n", 12,
                   "truncated line: property z of vertex 1 is missing");
    checkLineError("long.ply", kPlyAsciiHeader + faces1 + "0 0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n", 11,
                   "extra value '0' on the line of vertex 0");
    checkLineError("nan.ply", kPlyAsciiHeader + faces1 + "0 0 0\n1 nan 0\n1 1 0\n0 1 0\n3 0 1 2\n", 12,
                   "'nan' in property y of vertex 1 is not a finite number");
    checkLineError("abc.ply", kPlyAsciiHeader + faces1 + good + "3 0 1 abc\n", 15, "bad number 'abc'");
    checkLineError("index.ply", kPlyAsciiHeader + faces1 + good + "3 0 1 4\n", 15,
                   "face 0 refers to vertex 4, but the file has 4 vertices");
    checkLineError("negative.ply", kPlyAsciiHeader + faces1 + good + "3 0 -1 2\n", 15, "face 0 refers to vertex -1");
    checkLineError("two.ply", kPlyAsciiHeader + faces1 + good + "2 0 1\n", 15,
                   "face 0 has 2 vertices, at least 3 needed");
    checkLineError("few.ply", kPlyAsciiHeader + faces1 + good + "4 0 1 2\n", 15, "truncated line");
    checkLineError("uchar.ply", kPlyAsciiHeader + faces1 + good + "300 0 1 2\n", 15, "out of range for uchar");
    checkLineError("float.ply", kPlyAsciiHeader + faces1 + good + "3 0 1 2.5\n", 15, "bad number '2.5'");
    checkFileError("missing.ply", kPlyAsciiHeader + faces1 + good,
                   "truncated: the file ends before face 0 (the header says 1)");
    checkLineError("after.ply", kPlyAsciiHeader + faces1 + good + "3 0 1 2\n3 0 1 2\n", 16,
                   "unexpected data after the last element");
    const std::string doubles =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
        "property double z\n" +
        faces1;
    checkLineError("range.ply", doubles + "0 0 0\n1e300 0 0\n1 1 0\n3 0 1 2\n", 11,
                   "position of vertex 1 is out of float range (1e+300)");
}

TEST_CASE("loadMesh PLY: binary errors give the byte offset", "[load][ply][bad input]") {
    std::string bytes = binaryPlySquare<float, std::int32_t>(false);
    const std::size_t body = bytes.find("end_header\n") + 11;
    checkByteError("cut.ply", bytes.substr(0, bytes.size() - 3), bytes.size() - 4,
                   "truncated: the file ends inside face 0");
    checkByteError("extra.ply", bytes + "xyz", bytes.size(), "3 bytes after the last element");
    std::string nan = bytes;
    const float quietNaN = std::numeric_limits<float>::quiet_NaN();
    nan.replace(body + 13 + 4, 4, std::string(reinterpret_cast<const char*>(&quietNaN), 4));  // y of vertex 1
    checkByteError("nan.ply", nan, body + 13 + 4, "position of vertex 1 is not finite");
    std::string index = bytes;
    index[bytes.size() - 4] = 9;  // the last index
    checkByteError("index.ply", index, bytes.size() - 4, "face 0 refers to vertex 9, but the file has 4 vertices");
    std::string count = bytes;
    count[bytes.size() - 17] = 2;  // the face's vertex count
    checkByteError("count.ply", count, bytes.size() - 17, "face 0 has 2 vertices, at least 3 needed");
}

TEST_CASE("loadMesh PLY: a zero-length normal is rejected", "[load][ply][bad input]") {
    const std::string header =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    checkLineError("zero.ply", header + "0 0 0 0 0 1\n1 0 0 0 0 0\n1 1 0 0 0 1\n3 0 1 2\n", 14,
                   "normal of vertex 1 has zero length");
}

// ---- OFF ----

TEST_CASE("loadMesh OFF: with and without the keyword, comments, colors, polygons", "[load][off]") {
    const std::vector<Face> square = {{P0, P1, P2}, {P0, P2, P3}};
    CHECK(sameFaces(faces(loadText("a.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")), square));
    CHECK(sameFaces(faces(loadText("b.off", "# header-less\n4 2\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n")),
                    square));
    CHECK(sameFaces(faces(loadText("c.off",
                                   "OFF 4 1 4 # counts on the keyword line\r\n\r\n0 0 0\r\n1 0 0 # a vertex\r\n"
                                   "1 1 0\r\n0 1 0\r\n4 0 1 2 3 1 0 0 1\r\n")),
                    square));
    CHECK(sameFaces(
        faces(loadText("d.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2 7\n3 0 2 3 0.5 0.5 0.5\n")), square));
    const Mesh normals = loadText("n.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 1 0\n3 0 1 2\n");
    CHECK(normals.normals == std::vector<glm::vec3>{{0, 0, 1}, {0, 0, 1}, {0, 1, 0}});
}

TEST_CASE("loadMesh OFF: bad files are rejected with file and line", "[load][off][bad input]") {
    const std::string verts = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    checkLineError("counts.off", "OFF\n1000000000000 1 0\n0 0 0\n", 2, "more than 4294967295 vertices");
    // A false count allocates nothing: the lines run out.
    checkFileError("claims.off", "OFF\n4000000000 1 0\n0 0 0\n",
                   "truncated: the file ends after 1 of 4000000000 vertices");
    checkFileError("claims.off", "OFF\n3 1000000000000000 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n",
                   "truncated: the file ends after 1 of 1000000000000000 faces");
    checkLineError("counts.off", "OFF\n4\n" + verts, 2, "bad counts line");
    checkLineError("negative.off", "OFF\n-4 1 0\n", 2, "negative count");
    checkFileError("truncated.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n",
                   "truncated: the file ends after 0 of 1 faces");
    checkFileError("truncated.off", "OFF\n4 0 0\n0 0 0\n1 0 0\n1 1 0\n",
                   "truncated: the file ends after 3 of 4 vertices");
    checkLineError("short.off", "OFF\n4 1 0\n0 0 0\n1 0\n1 1 0\n0 1 0\n3 0 1 2\n", 4,
                   "truncated line: vertex 1 has 2 numbers, 3 expected");
    checkLineError("long.off", "OFF\n4 1 0\n0 0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n", 3,
                   "vertex 0 has more than 3 numbers");
    checkLineError("nan.off", "OFF\n4 1 0\n0 0 0\n1 0 inf\n1 1 0\n0 1 0\n3 0 1 2\n", 4,
                   "'inf' in vertex 1 is not a finite number");
    checkLineError("index.off", "OFF\n4 1 0\n" + verts + "3 0 1 4\n", 7,
                   "face 0 refers to vertex 4, but the file has 4 vertices");
    checkLineError("index.off", "OFF\n4 1 0\n" + verts + "3 0 -1 2\n", 7, "face 0 refers to vertex -1");
    checkLineError("two.off", "OFF\n4 1 0\n" + verts + "2 0 1\n", 7, "face 0 has 2 vertices, at least 3 needed");
    checkLineError("few.off", "OFF\n4 1 0\n" + verts + "4 0 1 2\n", 7,
                   "truncated line: face 0 has 3 of its 4 vertex indices");
    checkLineError("color.off", "OFF\n4 1 0\n" + verts + "3 0 1 2 1 1\n", 7, "face 0 has 2 numbers after its indices");
    checkLineError("after.off", "OFF\n4 1 0\n" + verts + "3 0 1 2\n3 0 1 2\n", 8,
                   "unexpected data after the last face");
    checkLineError("coff.off", "COFF\n4 1 0\n", 1, "unsupported OFF variant 'COFF'");
    checkLineError("binary.off", "OFF BINARY\n", 1, "binary OFF is not supported");
    checkLineError("what.off", "hello\n", 1, "not an OFF file: it starts with 'hello'");
    checkFileError("comments.off", "# only\n# comments\n", "nothing but comments");
    checkLineError("zero.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 0\n1 1 0 0 1 0\n3 0 1 2\n", 4,
                   "normal of vertex 1 has zero length");
}

// ---- STL ----

namespace {

std::string binaryStl(const std::vector<Face>& triangles, std::string header = "binary STL") {
    Binary b;
    header.resize(80, ' ');
    b.text(header).put(std::uint32_t(triangles.size()));
    for (const Face& f : triangles) {
        b.put(0.0f).put(0.0f).put(1.0f);
        for (const glm::vec3& p : f) b.put(p.x).put(p.y).put(p.z);
        b.put(std::uint16_t(0));
    }
    return b.bytes;
}

const std::string kAsciiStl =
    "solid square\n"
    "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
    "      vertex 1 1 0\n    endloop\n  endfacet\n"
    "  FACET NORMAL -nan 0 1\n    OUTER LOOP\n      VERTEX 0 0 0\n      VERTEX 1 1 0\n"
    "      VERTEX 0 1 0\n    ENDLOOP\n  ENDFACET\n"
    "endsolid square\n";

}  // namespace

TEST_CASE("loadMesh STL: ASCII and binary, with corners at one position become one vertex", "[load][stl]") {
    const std::vector<Face> square = {{P0, P1, P2}, {P0, P2, P3}};
    const Mesh ascii = loadText("ascii.stl", kAsciiStl);
    CHECK(sameFaces(faces(ascii), square));
    CHECK(ascii.positions.size() == 4);
    CHECK(ascii.normals.empty());
    const Mesh binary = loadText("binary.stl", binaryStl(square));
    CHECK(sameFaces(faces(binary), square));
    CHECK(binary.positions.size() == 4);
    // Binary, although its header starts with "solid".
    CHECK(sameFaces(faces(loadText("solid.stl", binaryStl(square, "solid made by an exporter"))), square));
    // Two solids in one file, and -0 is the same position as 0.
    const Mesh two = loadText("two.stl", kAsciiStl +
                                             "solid\nfacet normal 0 0 1\nouter loop\nvertex -0 0 0\nvertex 1 0 0\n"
                                             "vertex 0 0 1\nendloop\nendfacet\nendsolid\n");
    CHECK(two.triangles.size() == 3);
    CHECK(two.positions.size() == 5);
}

TEST_CASE("loadMesh STL: bad files are rejected", "[load][stl][bad input]") {
    const std::string bytes = binaryStl({{P0, P1, P2}, {P0, P2, P3}});
    checkFileError("cut.stl", bytes.substr(0, bytes.size() - 1),
                   "truncated binary STL: its header says 2 triangles, 184 bytes, but the file has 183");
    checkFileError("extra.stl", bytes + "x", "binary STL with extra bytes");
    checkFileError("short.stl", "abc", "not an STL file: 3 bytes are too few for binary STL");
    std::string nan = bytes;
    const float inf = std::numeric_limits<float>::infinity();
    nan.replace(84 + 50 + 12 + 12 + 8, 4, std::string(reinterpret_cast<const char*>(&inf), 4));
    checkByteError("nan.stl", nan, 84 + 50 + 12 + 12 + 8, "vertex 1 of triangle 1 is not finite (inf)");
    checkFileError("binary_solid.stl", binaryStl({{P0, P1, P2}}, "solid").substr(0, 120), "truncated binary STL");
    checkFileError("noend.stl", kAsciiStl.substr(0, kAsciiStl.find("endsolid")),
                   "truncated: the file ends inside a solid");
    checkFileError("cut_facet.stl", kAsciiStl.substr(0, kAsciiStl.find("    endloop")),
                   "truncated: the file ends inside a facet");
    const auto replaced = [](std::string s, const std::string& from, const std::string& to) {
        return s.replace(s.find(from), from.size(), to);
    };
    checkLineError("four.stl", replaced(kAsciiStl, "      vertex 1 1 0\n", "      vertex 1 1 0\n      vertex 2 2 0\n"),
                   7, "facet has more than 3 vertices; STL facets are triangles");
    checkLineError("two.stl", replaced(kAsciiStl, "      vertex 1 1 0\n", ""), 6, "facet has 2 vertices");
    checkLineError("abc.stl", replaced(kAsciiStl, "vertex 1 0 0", "vertex 1 abc 0"), 5, "bad number 'abc' in vertex");
    checkLineError("nan.stl", replaced(kAsciiStl, "vertex 1 0 0", "vertex 1 nan 0"), 5,
                   "'nan' in vertex is not a finite number");
    checkLineError("coords.stl", replaced(kAsciiStl, "vertex 1 0 0", "vertex 1 0"), 5,
                   "truncated line: vertex has 2 coordinates");
    checkLineError("normal.stl", replaced(kAsciiStl, "facet normal 0 0 1", "facet normal 0 x 1"), 2,
                   "bad number 'x' in facet normal");
    checkLineError("loop.stl", replaced(kAsciiStl, "outer loop", "inner loop"), 3, "expected 'outer loop'");
    checkLineError("junk.stl", kAsciiStl + "junk\n", 17, "expected 'solid', found 'junk'");
}

// ---- The loader itself ----

TEST_CASE("loadMesh: files that are not the format their name says", "[load][bad input]") {
    const std::string obj = kSquare + "f 1 2 3\n";
    checkFileError("obj.ply", obj, "the file is OBJ, not PLY as its name says");
    checkFileError("obj.stl", obj, "the file is OBJ, not STL as its name says");
    checkFileError("ply.obj", kPlyAsciiHeader + "end_header\n", "the file is PLY, not OBJ as its name says");
    checkFileError("off.obj", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n",
                   "the file is OFF, not OBJ as its name says");
    checkFileError("stl.off", kAsciiStl, "the file is STL, not OFF as its name says");
    checkFileError("stl.obj", binaryStl({{P0, P1, P2}}), "the file is STL, not OBJ as its name says");
    checkFileError("text.ply", "hello\n", "not a PLY file");
}

TEST_CASE("loadMesh: the extension picks the format, in any case", "[load]") {
    CHECK(loadText("upper.OBJ", kSquare + "f 1 2 3\n").triangles.size() == 1);
    CHECK(loadText("mixed.Off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n").triangles.size() == 1);
    checkFileError("mesh.3ds", "", "unsupported file type '.3ds' (.obj, .ply, .off or .stl expected)");
    checkFileError("mesh", "", "unsupported file type ''");
}

TEST_CASE("loadMesh: only regular files are opened", "[load][bad input]") {
    const std::filesystem::path missing = test::scratchDir() / "missing.obj";
    CHECK_THROWS_WITH(loadMesh(missing), Contains(missing.string()) && Contains("cannot read the file"));
    const std::filesystem::path folder = test::scratchDir() / "folder.obj";
    std::filesystem::create_directories(folder);
    CHECK_THROWS_WITH(loadMesh(folder), Contains("folder.obj: not a regular file"));
    if (std::filesystem::exists("/dev/zero")) {
        const std::filesystem::path link = test::scratchDir() / "zero.obj";
        std::filesystem::remove(link);
        std::filesystem::create_symlink("/dev/zero", link);
        CHECK_THROWS_WITH(loadMesh(link), Contains("zero.obj: not a regular file"));
    }
}

TEST_CASE("loadMesh: weldDistance must be finite", "[load][bad input]") {
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()})
        CHECK_THROWS_WITH(loadText("weld.obj", kSquare + "f 1 2 3\n", {bad}),
                          Contains("LoadOptions::weldDistance must be finite, got "));
}

// ---- Welding ----

namespace {

// Two triangles that touch along an edge written twice: vertices 2, 3 repeat 1, 0 (3 a little off).
const std::string kSeam = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 0.00001 0 0\nv 1 -1 0\nf 1 2 3\nf 5 6 4\n";

}  // namespace

TEST_CASE("loadMesh welding: off by default, 0 merges identical positions, > 0 near ones", "[load][weld]") {
    const Mesh kept = loadText("seam.obj", kSeam);
    CHECK(kept.positions.size() == 6);
    CHECK(test::countEdges(kept).boundary == 6);

    const Mesh exact = loadText("seam.obj", kSeam, {0.0f});
    CHECK(exact.positions.size() == 5);
    CHECK(faces(exact) == faces(kept));  // only the identical positions merged: same geometry

    const Mesh near = loadText("seam.obj", kSeam, {1e-4f});
    CHECK(near.positions.size() == 4);
    CHECK(test::countEdges(near).boundary == 4);  // the seam is an interior edge now
    CHECK(near.triangles[1] == glm::uvec3(0, 3, 1));
    CHECK(near.positions[0] == glm::vec3(0, 0, 0));  // the first vertex keeps its position

    CHECK(loadText("seam.obj", kSeam, {1e-6f}).positions.size() == 5);
}

TEST_CASE("loadMesh welding: merges do not chain, and the lowest index within reach wins", "[load][weld]") {
    // 0.6 apart along x: 1 merges into 0, 2 is 1.2 from 0 and stays, 3 merges into 2.
    const std::string text = "v 0 0 0\nv 0.6 0 0\nv 1.2 0 0\nv 1.8 0 0\nv 0 2 0\nf 1 2 5\nf 2 3 5\nf 3 4 5\n";
    const Mesh mesh = loadText("chain.obj", text, {1.0f});
    CHECK(mesh.positions == std::vector<glm::vec3>{{0, 0, 0}, {1.2f, 0, 0}, {0, 2, 0}});
    CHECK(mesh.triangles == std::vector<glm::uvec3>{{0, 0, 2}, {0, 1, 2}, {1, 1, 2}});
}

TEST_CASE("loadMesh welding: vertices with different normals stay apart", "[load][weld]") {
    const std::string text =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0\nv 0 -1 0\n"
        "vn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//1\nf 4//2 5//2 2//2\nf 4//1 5//1 2//1\n";
    const Mesh mesh = loadText("normals.obj", text, {0.5f});
    // Each position once per normal it has: nothing merges but the repeated (0,0,0) with vn 1.
    CHECK(mesh.positions.size() == 7);
    CHECK(mesh.normals.size() == 7);
    for (const glm::uvec3& t : mesh.triangles) CHECK(mesh.normals[t.x] == mesh.normals[t.y]);
}

TEST_CASE("loadMesh welding: many vertices in one place weld into one", "[load][weld]") {
    // 200000 vertices within 1e-3 of each other with weld distance 1: one search each.
    std::string text;
    for (int i = 0; i < 200000; ++i)
        text += "v " + std::to_string((i % 1000) * 1e-6) + " " + std::to_string(i * 1e-9) + " 0\n";
    text += "f 1 2 3\n";
    const Mesh mesh = loadText("cluster.obj", text, {1.0f});  // its cost: benchmarks/load_benchmark.cpp
    CHECK(mesh.positions.size() == 1);
}

TEST_CASE("loadMesh welding: Suzanne's coincident vertices are not welded by default", "[load][weld][real]") {
    const Mesh mesh = loadMesh(test::suzanne());
    CHECK(mesh.positions.size() == 507);
    CHECK(mesh.normals.size() == 507);
    CHECK(mesh.triangles.size() == 968);
    std::size_t coincident = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        for (std::size_t j = i + 1; j < mesh.positions.size(); ++j)
            coincident += mesh.positions[i] == mesh.positions[j];
    CHECK(coincident == 2);
    // Their normals differ, so even welding keeps them: welding them pinches the eyes.
    CHECK(loadMesh(test::suzanne(), {1e-5f}).positions.size() == 507);
}

TEST_CASE("loadMesh welding: the teapot's patch seams close with the option", "[load][weld][real]") {
    const Mesh stored = loadMesh(test::meshDir() / "teapot.obj");
    CHECK(stored.positions.size() == 3644);
    CHECK(test::countEdges(stored).boundary == 1036);
    const Mesh welded = loadMesh(test::meshDir() / "teapot.obj", {1e-5f});
    CHECK(welded.positions.size() == 3241);
    CHECK(test::countEdges(welded).boundary == 160);
    CHECK(faces(welded) == faces(stored));  // its duplicates are exact: welding moved nothing
}
