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

}  // namespace

SceneMesh loadSceneMesh(const MeshSource& source) {
    if (source.kind == MeshSource::Kind::File)
        throw std::runtime_error(source.path.string() + ": mesh files need bsnormal::loadMesh (not merged yet); "
                                 "use a built-in generator (ball, torus, cone, icosphere, plane)");
    // The seed paper's models, at the paper's resolutions (its Tables 1-4).
    if (source.name == "ball") return fromSurface(bsnormal::suite::uvSphere(32, 16));
    if (source.name == "torus") return fromSurface(bsnormal::suite::torus(48, 12));
    if (source.name == "cone") return fromSurface(bsnormal::suite::cone(32));
    if (source.name == "icosphere") return fromSurface(bsnormal::suite::icosphere(1));
    if (source.name == "plane") return plane();
    throw std::runtime_error("unknown generator '" + source.name + "'");
}

}  // namespace bsn_render
