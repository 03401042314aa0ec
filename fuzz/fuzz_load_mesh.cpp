// libFuzzer target: arbitrary bytes through each of the four readers as loadMesh runs them
// (content check, reader, weld). Any reader may reject the bytes with Error, whose message must
// name the file; what one accepts must be a consistent mesh (faces, indices in range, finite
// positions, normals one per vertex, finite and non-zero) that NormalField::build accepts with
// every method (Flat, Phong, PN, BSpline on the mesh as loaded, and BSpline on computed normals
// when the mesh has its own), each field with one face per triangle. Each field is evaluated on
// at most 256 faces (every face of smaller meshes, else evenly spaced ones) at the three corners,
// the three edge midpoints and the centroid: every result and every vertex normal must be a
// finite unit vector (|length - 1| <= 1e-5), and evaluateNormals must give evaluateNormal's bits.
// Work per input is bounded by the file's size (build is linear) and by the face cap.

#include "io/mesh_readers.hpp"
#include "metrics.hpp"

#include <bsnormal/bsnormal.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace bsnormal;

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_load_mesh: %s\n", what);
    std::abort();
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// At most this many faces of each field are evaluated, so that large files stay cheap.
constexpr std::uint32_t kMaxFaces = 256;

// A built field of a loaded mesh: unit normals at corners, edge midpoints and centroid, the
// batch form bit for bit.
void checkField(const Mesh& mesh, const MeshView& view, Method method) {
    NormalField field;
    try {
        field = NormalField::build(view, {method});
    } catch (const Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        broken("NormalField::build rejected a mesh loadMesh accepted");
    }
    if (field.faceCount() != mesh.triangles.size()) broken("faceCount differs from the triangle count");
    const glm::vec2 points[] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {0.5f, 0.0f},
                                {0.5f, 0.5f}, {0.0f, 0.5f}, {1.0f / 3.0f, 1.0f / 3.0f}};
    const auto faceCount = static_cast<std::uint32_t>(field.faceCount());
    const std::uint32_t step = (faceCount + kMaxFaces - 1) / kMaxFaces;  // 1 up to kMaxFaces faces
    std::vector<Hit> hits;
    hits.reserve(std::size(points) * kMaxFaces);
    for (std::uint32_t f = 0; f < faceCount; f += step) {
        for (const glm::vec2 at : points) hits.push_back({f, at});
        for (int k = 0; k < 3; ++k)
            if (!suite::isUnit(field.vertexNormal(f, k))) broken("a vertex normal is not unit");
    }
    std::vector<glm::vec3> batch(hits.size());
    field.evaluateNormals(hits, batch);
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const glm::vec3 n = field.evaluateNormal(hits[i].face, hits[i].barycentric);
        if (!suite::isUnit(n)) broken("a normal is not unit");
        if (std::memcmp(&n, &batch[i], sizeof n) != 0) broken("evaluateNormals differs from evaluateNormal");
    }
}

// What loadMesh promises about a mesh it returns.
void checkLoaded(const Mesh& mesh) {
    if (mesh.triangles.empty()) broken("a mesh without faces was accepted");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) broken("normals are not one per vertex");
    for (const glm::vec3& p : mesh.positions)
        if (!finite(p)) broken("a position is not finite");
    for (const glm::vec3& n : mesh.normals)
        if (!finite(n) || (double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z) == 0.0)
            broken("a normal is not finite or has zero length");
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (t[k] >= mesh.positions.size()) broken("a triangle indexes past the vertices");

    for (const Method method : {Method::Flat, Method::Phong, Method::PN, Method::BSpline, Method::Cubic})
        checkField(mesh, mesh.view(), method);
    if (!mesh.normals.empty()) checkField(mesh, mesh.viewWithoutNormals(), Method::BSpline);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    // The input stays a plain file (so that real files seed the corpus); its size picks the weld.
    const float welds[] = {-1.0f, 0.0f, 1e-3f, 0.5f};
    const LoadOptions options{welds[size % 4]};
    using detail::MeshFormat;
    for (const MeshFormat format : {MeshFormat::Obj, MeshFormat::Ply, MeshFormat::Off, MeshFormat::Stl}) {
        Mesh mesh;
        try {
            mesh = detail::parseMesh(bytes, format, "fuzz", options);
        } catch (const Error& e) {
            // Every message names the file.
            if (std::string_view(e.what()).find("fuzz") == std::string_view::npos) broken("a message without the file");
            continue;
        }
        checkLoaded(mesh);
    }
    return 0;
}
