#pragma once
// The one place where an object's triangles come from: a built-in generator, or a mesh file read
// by bsnormal::loadMesh.

#include "scene.hpp"

#include <bsnormal/mesh.hpp>

#include <vector>

namespace bsn_render {

struct SceneMesh {
    /// Object space. `normals` are the file's when the source asks for them (MeshSource::fileNormals),
    /// else empty: bsnormal computes them from the positions.
    bsnormal::Mesh mesh;
    float creaseDegrees = 180.f;   ///< the source's own sharp features (cone: 60), 180: none
};

/// Loads the triangles of `source`. Throws std::runtime_error naming the source when it cannot
/// (a bsnormal::Error from the loader, naming the file and the line).
SceneMesh loadSceneMesh(const MeshSource& source);

/// The meshes of every object of `scene`, in order: read once per run, however many methods are
/// rendered from them. Throws std::runtime_error naming the object (describe) and what is wrong.
std::vector<SceneMesh> loadSceneMeshes(const Scene& scene);

}  // namespace bsn_render
