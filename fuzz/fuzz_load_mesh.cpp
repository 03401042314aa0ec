// libFuzzer target: arbitrary bytes through each of the four readers as loadMesh runs them
// (content check, reader, weld). Any reader may reject the bytes with Error; what one accepts
// must be a consistent mesh that NormalField::build accepts and that evaluates to unit normals.

#include "io/mesh_readers.hpp"
#include "metrics.hpp"

#include <bsnormal/bsnormal.hpp>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

using namespace bsnormal;

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_load_mesh: %s\n", what);
    std::abort();
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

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

    NormalField field;
    try {
        field = NormalField::build(mesh.view());
    } catch (const Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        broken("NormalField::build rejected a mesh loadMesh accepted");
    }
    const std::uint32_t step = std::uint32_t(field.faceCount() / 16) + 1;  // at most 16 faces
    for (std::uint32_t f = 0; f < field.faceCount(); f += step) {
        const glm::vec3 n = field.evaluateNormal(f, {1.0f / 3.0f, 1.0f / 3.0f});
        if (!suite::isUnit(n)) broken("a normal is not unit");
    }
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
