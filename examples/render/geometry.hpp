#pragma once
// A scene's objects made ready to trace for one shading method: triangles in world space, the
// bsnormal field over them, the material.

#include "method.hpp"
#include "scene.hpp"
#include "scene_mesh.hpp"

#include <bsnormal/bsnormal.hpp>

#include <cstddef>
#include <vector>

namespace bsn_render {

struct TraceObject {
    /// World space. The object's transform is baked into the positions before the field is built,
    /// so the field's normals are world-space normals of the transformed shape (a non-uniform
    /// scale included) and the tracer needs no normal matrix.
    bsnormal::Mesh mesh;
    bsnormal::NormalField field;  ///< over `mesh`, with the object's method's normals
    bool ownMethod = false;  ///< the scene names this object's method (a floor: flat), not the run
    double fieldSeconds = 0;  ///< wall time of the NormalField::build of `field`
    Material material;
};

/// Subdivides (subdiv:K), places (up, fit, transforms) and builds the field of every object of
/// `scene` from its mesh, `meshes[i]` for `scene.objects[i]` (loadSceneMeshes), each with its own
/// method if it names one, else with `runMethod`; the fields are built with `threads` threads
/// (Options::threads: 0 every hardware thread; the field is the same for any count). Throws
/// std::runtime_error naming the object.
std::vector<TraceObject> prepareObjects(const Scene& scene, const std::vector<SceneMesh>& meshes,
                                        const ShadingMethod& runMethod, unsigned threads = 1);

/// Total triangles of the objects shaded by the run's method (a floor that keeps its own is not
/// counted): what a comparison of methods compares.
std::size_t triangleCount(const std::vector<TraceObject>& objects);

}  // namespace bsn_render
