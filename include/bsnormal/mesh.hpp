#pragma once
// bsnormal::Mesh: an owning triangle mesh, e.g. what a loader or generator returns.

#include <bsnormal/mesh_view.hpp>

#include <glm/vec3.hpp>

#include <vector>

namespace bsnormal {

/// Owns the arrays a MeshView borrows. `normals` is empty or one per position.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
    std::vector<glm::vec3> normals;

    /// A view of this mesh's arrays; valid while the mesh lives and is not resized.
    MeshView view() const { return {positions, triangles, normals}; }
    /// The same view without the normals, so that a build computes them.
    MeshView viewWithoutNormals() const { return {positions, triangles, {}}; }
};

}  // namespace bsnormal
