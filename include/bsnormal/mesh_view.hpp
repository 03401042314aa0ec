#pragma once
// bsnormal::MeshView: the caller's triangle arrays, borrowed for the duration of a build.

#include <glm/vec3.hpp>

#include <span>

namespace bsnormal {

/// A non-owning view of an indexed triangle mesh. Nothing is copied until NormalField::build,
/// which reads the arrays once and keeps none of them.
///
/// Any triangle soup is accepted: boundaries, non-manifold edges, inconsistent winding, duplicate
/// and zero-area triangles, unreferenced vertices. What is rejected is listed at NormalField::build.
/// Faces are joined through shared vertex indices; vertices split at one position (seams) are
/// joined as Options::seams says.
struct MeshView {
    /// Vertex positions in object space, any unit. Must be finite.
    std::span<const glm::vec3> positions;
    /// One entry per triangle: three indices into `positions`, counter-clockwise seen from the
    /// side the normals point to. Triangle i is face i of the field.
    std::span<const glm::uvec3> triangles;
    /// Optional per-vertex normals (same length as `positions`): finite, non-zero, any length
    /// (they are normalized). Empty: bsnormal computes them from the positions.
    std::span<const glm::vec3> normals = {};
};

}  // namespace bsnormal
