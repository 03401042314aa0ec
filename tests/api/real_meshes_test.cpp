// Real third-party meshes (data/meshes), broken ones included: each loads with the
// counts SOURCES.md gives, and the broken ones build with every method and evaluate finite unit
// normals everywhere.

#include "mesh_files.hpp"
#include "metrics.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

using namespace bsnormal;
using bsnormal::test::degreesBetween;

namespace {

struct Counts {
    std::size_t vertices, triangles;
};

// The V and T columns of SOURCES.md's table, by file name.
std::map<std::string, Counts> sourceCounts() {
    std::ifstream in(test::meshDir() / "SOURCES.md");
    REQUIRE(in);
    std::map<std::string, Counts> counts;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| ", 0) != 0 || line.find(".obj |") == std::string::npos) continue;
        std::vector<std::string> cells;
        std::stringstream row(line.substr(1));
        for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
        REQUIRE(cells.size() >= 5);
        const auto trim = [](const std::string& s) {
            return s.substr(s.find_first_not_of(' '), s.find_last_not_of(' ') - s.find_first_not_of(' ') + 1);
        };
        counts[trim(cells[0])] = {std::stoul(cells[3]), std::stoul(cells[4])};
    }
    return counts;
}

// Every method, on the file's normals and on computed ones, at a grid of points of every face
// (vertices and edges included): finite unit normals, evaluateNormals bit for bit the same.
void checkEveryMethod(const Mesh& mesh) {
    const std::vector<glm::vec2> grid = test::closedTriangleGrid(4);
    std::vector<MeshView> views = {mesh.viewWithoutNormals()};
    if (!mesh.normals.empty()) views.push_back(mesh.view());
    for (const MeshView& view : views)
        for (const Method method : test::kMethods)
            for (const float crease : {180.0f, 45.0f}) {
                const auto field = NormalField::build(view, {method, VertexWeighting::Angle, crease});
                REQUIRE(field.faceCount() == mesh.triangles.size());
                std::vector<Hit> hits;
                for (std::uint32_t f = 0; f < field.faceCount(); ++f)
                    for (const glm::vec2 at : grid) hits.push_back({f, at});
                std::vector<glm::vec3> batch(hits.size());
                field.evaluateNormals(hits, batch);
                std::size_t bad = 0, different = 0;
                for (std::size_t i = 0; i < hits.size(); ++i) {
                    const glm::vec3 n = field.evaluateNormal(hits[i].face, hits[i].barycentric);
                    bad += !test::isUnit(n);
                    different += n != batch[i];
                }
                INFO("method " << int(method) << ", crease " << crease << ", file normals " << !view.normals.empty());
                CHECK(bad == 0);
                CHECK(different == 0);
            }
}

// The mesh with the vertices at identical positions merged (a plain map: the test's own way).
Mesh mergedByPosition(const Mesh& mesh) {
    std::map<std::array<float, 3>, std::uint32_t> first;
    std::vector<std::uint32_t> index(mesh.positions.size());
    Mesh merged;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::vec3& p = mesh.positions[v];
        const auto [at, added] = first.try_emplace({p.x, p.y, p.z}, std::uint32_t(merged.positions.size()));
        if (added) merged.positions.push_back(p);
        index[v] = at->second;
    }
    for (const glm::uvec3& t : mesh.triangles) merged.triangles.push_back({index[t.x], index[t.y], index[t.z]});
    return merged;
}

}  // namespace

TEST_CASE("Real meshes: every mesh in the folder loads with the counts SOURCES.md gives", "[real]") {
    const auto counts = sourceCounts();
    REQUIRE(counts.size() == 12);
    std::size_t loaded = 0;
    for (const auto& entry : std::filesystem::directory_iterator(test::meshDir())) {
        if (entry.path().extension() != ".obj") continue;
        const std::string name = entry.path().filename().string();
        INFO(name);
        REQUIRE(counts.count(name) == 1);
        const Mesh mesh = loadMesh(entry.path());
        CHECK(mesh.triangles.size() == counts.at(name).triangles);
        // With corner normals, vertices are the distinct (position, normal value) pairs the faces
        // use, counted from the files' f and vn lines (bunny's f lines name 19794 index pairs and
        // skull's 30936, a few of which repeat a pair by value); without, the file's own vertices,
        // as they are when its normals are dropped.
        const std::map<std::string, std::size_t> cornerPairs = {
            {"beetle.obj", 1254}, {"bunny.obj", 19788}, {"nefertiti.obj", 299}, {"skull_low_resolution.obj", 30924}};
        CHECK(mesh.positions.size() == (mesh.normals.empty() ? counts.at(name).vertices : cornerPairs.at(name)));
        CHECK(loadMesh(entry.path(), {.keepNormals = false}).positions.size() == counts.at(name).vertices);
        const auto field = NormalField::build(mesh.view());
        CHECK(test::isUnit(field.evaluateNormal(0, {0.25f, 0.25f})));
        ++loaded;
    }
    CHECK(loaded == counts.size());
}

TEST_CASE("Real meshes: dolphins (back-to-back duplicates, non-manifold) builds with every method", "[real]") {
    const Mesh mesh = loadMesh(test::meshDir() / "dolphins.obj");
    CHECK(mesh.positions.size() == 855);
    CHECK(mesh.triangles.size() == 1692);
    const auto edges = test::countEdges(mesh);
    CHECK(edges.nonManifold == 3);
    CHECK(edges.boundary == 18);
    checkEveryMethod(mesh);
}

TEST_CASE("Real meshes: beetle (non-manifold edges, slivers, vn) builds with every method", "[real]") {
    const Mesh mesh = loadMesh(test::meshDir() / "beetle.obj");
    CHECK(mesh.triangles.size() == 2053);
    REQUIRE(mesh.normals.size() == mesh.positions.size());
    // Vertices with two normals were split; merged back by position, the file's defects are all
    // there: nothing was repaired or lost.
    const Mesh merged = mergedByPosition(mesh);
    CHECK(merged.positions.size() == 1148);
    const auto edges = test::countEdges(merged);
    CHECK(edges.nonManifold == 47);
    CHECK(edges.boundary == 296);
    checkEveryMethod(mesh);
}

TEST_CASE("Real meshes: teapot (unwelded seams) builds with every method, welded or not", "[real]") {
    const Mesh stored = loadMesh(test::meshDir() / "teapot.obj");
    CHECK(test::countEdges(stored).boundary == 1036);
    checkEveryMethod(stored);
    const Mesh welded = loadMesh(test::meshDir() / "teapot.obj", {1e-5f});
    CHECK(test::countEdges(welded).boundary == 160);
    checkEveryMethod(welded);
}

TEST_CASE("Real meshes: suzanne (coincident vertices, quads, vn) builds with every method", "[real]") {
    const Mesh mesh = loadMesh(test::suzanne());
    CHECK(mesh.triangles.size() == 968);
    CHECK(test::countEdges(mesh).boundary == 42);
    checkEveryMethod(mesh);
}

TEST_CASE("Real meshes: nefertiti (CRLF, open base, vn) builds with every method", "[real]") {
    const Mesh mesh = loadMesh(test::meshDir() / "nefertiti.obj");
    CHECK(mesh.positions.size() == 299);
    CHECK(mesh.normals.size() == 299);
    CHECK(mesh.triangles.size() == 562);
    CHECK(test::countEdges(mesh).boundary == 34);
    checkEveryMethod(mesh);
}

namespace {

// Where a blend would point below its face, the field lifts it into the face plane (docs/method.md,
// section 7, "The hemisphere"): the result is then almost perpendicular to the face normal.
bool lifted(const glm::vec3& n, const glm::dvec3& ng) { return glm::dot(glm::dvec3(n), ng) < 1e-3; }

}  // namespace

// After the fold rule every vertex normal is above its faces, so a Phong or PN blend never needs
// lifting; only the B-spline's edge terms can still dip below a face on a joined edge (along edges
// with a large dihedral angle), and only there, and only for BSpline, a joined edge is checked
// short of the lifted points. The cubic's edge controls are kept above both faces of every joined
// edge (docs/method.md, section 10), so its joined edges are checked everywhere: beetle, dolphins
// and magnolia had gaps of up to 20 degrees there before (with uniform or area weighting).
TEST_CASE("Real meshes: every method interpolates its vertex normals at every corner and is continuous across "
          "every edge it joins, except where a B-spline blend is lifted above its face",
          "[real][properties]") {
    std::vector<std::filesystem::path> files = {test::suzanne()};
    for (const auto& entry : std::filesystem::directory_iterator(test::meshDir()))
        if (entry.path().extension() == ".obj") files.push_back(entry.path());
    std::size_t corners = 0, checkedEdges = 0, manifoldEdges = 0, liftedEdges = 0;
    for (const auto& file : files) {
        const Mesh mesh = loadMesh(file);
        const auto edges = suite::sharedEdges(mesh);
        std::vector<MeshView> views = {mesh.viewWithoutNormals()};
        if (!mesh.normals.empty()) views.push_back(mesh.view());
        for (const MeshView& view : views)
            for (const Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
                INFO(file.filename().string() << ", " << toString(method) << ", file normals " << !view.normals.empty());
                const NormalField field = NormalField::build(view, {method});
                double atCorner = 0.0, lowest = 1.0, jump = 0.0;
                for (std::uint32_t f = 0; f < field.faceCount(); ++f)
                    for (int k = 0; k < 3; ++k) {
                        ++corners;
                        const glm::vec3 n = field.vertexNormal(f, k);
                        atCorner = std::max(atCorner, degreesBetween(field.evaluateNormal(f, test::cornerBarycentric(k)), n));
                        // Every vertex normal is above its face (faces with a normal of their own).
                        if (const glm::dvec3 ng = test::faceNormal(mesh, f); ng != glm::dvec3(0.0))
                            lowest = std::min(lowest, glm::dot(glm::dvec3(n), ng));
                    }
                std::size_t joinedEdges = 0, consistent = 0;
                for (const auto& e : edges) {
                    consistent += e.consistent();
                    if (!suite::joins(field, e)) continue;
                    ++joinedEdges;
                    bool anyLifted = false;
                    const glm::dvec3 n0 = test::faceNormal(mesh, e.face[0]), n1 = test::faceNormal(mesh, e.face[1]);
                    for (float t = 0.0f; t <= 1.0f; t += 0.125f) {
                        const glm::vec3 a = field.evaluateNormal(e.face[0], test::edgeBarycentric(e.from[0], e.to[0], t));
                        const glm::vec3 b = field.evaluateNormal(e.face[1], test::edgeBarycentric(e.from[1], e.to[1], t));
                        if (method == Method::BSpline && (lifted(a, n0) || lifted(b, n1))) {
                            anyLifted = true;
                            continue;
                        }
                        jump = std::max(jump, degreesBetween(a, b));
                    }
                    liftedEdges += anyLifted;
                }
                checkedEdges += joinedEdges;
                manifoldEdges += consistent;
                CHECK(atCorner <= 1e-4);
                CHECK(lowest >= 1e-3 - 1e-6);  // the fold margin, less float rounding of the normal
                CHECK(jump <= 1e-4);
            }
    }
    CHECK(corners > 100000);
    CHECK(checkedEdges > 10000);
    // The fold rule unjoins few edges: the field joins 98% of the consistently wound ones.
    CHECK(double(checkedEdges) >= 0.98 * double(manifoldEdges));
    // The exception is rare: 19 joined edges over these meshes have a lifted B-spline point.
    CHECK(liftedEdges > 0);
    CHECK(liftedEdges <= 40);
    INFO("edges with a lifted B-spline or cubic point: " << liftedEdges << " of " << checkedEdges << " joined");
    CHECK(liftedEdges < checkedEdges / 1000);
}
