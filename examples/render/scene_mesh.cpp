#include "scene_mesh.hpp"

#include "surfaces.hpp"

#include <stdexcept>

namespace bsn_render {
namespace {

// The generators' exact analytic normals are dropped: bsnormal computes vertex normals from the
// positions, as the seed paper does and as it must for a mesh that comes without normals.
SceneMesh fromSurface(bsnormal::suite::Surface surface) {
    SceneMesh result;
    result.mesh.positions = std::move(surface.mesh.positions);
    result.mesh.triangles = std::move(surface.mesh.triangles);
    result.creaseDegrees = surface.creaseAngleDegrees;
    return result;
}

SceneMesh plane() {
    SceneMesh result;
    result.mesh.positions = {{-1.f, -1.f, 0.f}, {1.f, -1.f, 0.f}, {1.f, 1.f, 0.f}, {-1.f, 1.f, 0.f}};
    result.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};  // counter-clockwise seen from +z
    return result;
}

// Every vertex the file writes is kept (no welding): the file's own topology, seams included.
// Its normals are used only when asked for; otherwise the loader drops them before they split
// any vertex (an OBJ's corner normals would), and bsnormal computes normals over the file's
// topology, like the generators'.
SceneMesh fromFile(const MeshSource& source) {
    SceneMesh result;
    result.mesh = bsnormal::loadMesh(source.path, {.keepNormals = source.fileNormals});
    if (source.fileNormals && result.mesh.normals.empty())
        throw std::runtime_error(source.path.string() + ": 'normals file', but the file has no normal for every vertex "
                                 "(or face corner); leave the normals to bsnormal");
    return result;
}

}  // namespace

SceneMesh loadSceneMesh(const MeshSource& source) {
    if (source.kind == MeshSource::Kind::File) return fromFile(source);
    // The seed paper's models, at the paper's resolutions (its Tables 1-4).
    if (source.name == "ball") return fromSurface(bsnormal::suite::uvSphere(32, 16));
    if (source.name == "torus") return fromSurface(bsnormal::suite::torus(48, 12));
    if (source.name == "cone") return fromSurface(bsnormal::suite::cone(32));
    if (source.name == "icosphere") return fromSurface(bsnormal::suite::icosphere(1));
    if (source.name == "plane") return plane();
    throw std::runtime_error("unknown generator '" + source.name + "'");
}

std::vector<SceneMesh> loadSceneMeshes(const Scene& scene) {
    std::vector<SceneMesh> meshes;
    meshes.reserve(scene.objects.size());
    for (const SceneObject& object : scene.objects) {
        try {
            meshes.push_back(loadSceneMesh(object.mesh));
        } catch (const std::exception& e) {
            throw std::runtime_error(describe(object) + ": " + e.what());
        }
    }
    return meshes;
}

}  // namespace bsn_render
