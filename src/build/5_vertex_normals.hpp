#pragma once
// Step 5: one unit normal per smooth fan.

#include "build/4_fans.hpp"
#include "build/3_face_geometry.hpp"
#include "build/2_topology.hpp"

#include <bsnormal/options.hpp>

#include <glm/vec3.hpp>

#include <span>

namespace bsnormal::detail {

/// How far above each of its non-degenerate faces every vertex normal is after computeVertexNormals:
/// its component along the face normal is at least this (the normal is at least 0.057 degrees
/// above the face plane). The same margin as the face records' hemisphere test (step 7), so that a
/// Phong blend never needs it.
inline constexpr double kFoldMargin = 1e-3;

/// Fills fans.normal, and splits fans where the rules below say (docs/method.md, section 2).
/// Supplied normals (non-empty `supplied`) are normalized and given to every fan of their vertex;
/// a corner of a non-degenerate face whose supplied normal is less than kFoldMargin above that
/// face becomes a fan of its own with the face's normal. Otherwise each fan averages the unit
/// normals of its non-degenerate faces with the chosen weights. Where that sum cancels (|sum| <=
/// 1e-6 of the summed weights: a fin folded flat, or a fan of degenerate faces only) the fan is
/// split: each of its corners becomes a fan of its own with its face's normal, so the faces stay
/// flat there instead of getting an arbitrary direction. Where the normal is less than
/// kFoldMargin above one of the fan's faces (a fold), the fold rule splits the fan until no fan
/// is: the corner of the lowest such face leaves (a fan of its own with its face's normal), the
/// rest is regrouped by the smooth edges (`topology`, `creaseAngleRadians`, as findFans) left
/// between its corners, and each group gets its own average (`topology`: the triangles'; null:
/// built here from them when a fold is found: the same topology, so the same fans, and a build
/// that frees its topology before this step holds it only for the rare mesh with a fold). Fans that are not folded keep their
/// numbers and normals; the new fans are numbered after them. `keepCornerGroups`: leave the
/// corners grouped by fan in fans.byFan wherever no fan is split (step 6 of the B-spline reads
/// them); without it they may be left unset.
void computeVertexNormals(Fans& fans, std::span<const glm::vec3> positions,
                          std::span<const glm::uvec3> triangles, const FaceGeometry& geometry,
                          VertexWeighting weighting, std::span<const glm::vec3> supplied,
                          const EdgeTopology* topology, double creaseAngleRadians, unsigned threads = 1,
                          bool keepCornerGroups = true);

}  // namespace bsnormal::detail
