#pragma once
// Step 5: one unit normal per smooth fan.

#include "build/4_fans.hpp"
#include "build/3_face_geometry.hpp"

#include <bsnormal/options.hpp>

#include <glm/vec3.hpp>

#include <span>

namespace bsnormal::detail {

/// Fills fans.normal. Supplied normals (non-empty `supplied`) are normalized and given to every
/// fan of their vertex. Otherwise each fan averages the unit normals of its non-degenerate faces
/// with the chosen weights. Where that sum cancels (|sum| <= 1e-6 of the summed weights: a fin
/// folded flat, or a fan of degenerate faces only) the fan is split: each of its corners becomes
/// a fan of its own with its face's normal, so the faces stay flat there instead of getting an
/// arbitrary direction.
void computeVertexNormals(Fans& fans, std::span<const glm::vec3> positions,
                          std::span<const glm::uvec3> triangles, const FaceGeometry& geometry,
                          VertexWeighting weighting, std::span<const glm::vec3> supplied);

}  // namespace bsnormal::detail
