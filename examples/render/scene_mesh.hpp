#pragma once
// The one place where an object's triangles come from: a built-in generator now, a mesh file
// through bsnormal::loadMesh once the loader is merged.

#include "scene.hpp"

#include <bsnormal/mesh.hpp>

namespace bsn_render {

struct SceneMesh {
    bsnormal::Mesh mesh;           ///< object space; positions and triangles (normals left to bsnormal)
    float creaseDegrees = 180.f;   ///< the source's own sharp features (cone: 60), 180: none
};

/// Loads the triangles of `source`. Throws std::runtime_error naming the source when it cannot.
SceneMesh loadSceneMesh(const MeshSource& source);

}  // namespace bsn_render
