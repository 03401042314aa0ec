#pragma once
// Step 6: the compact per-face records the evaluation reads (src/field_storage.hpp).

#include "creases.hpp"
#include "edge_stencils.hpp"
#include "face_geometry.hpp"
#include "field_storage.hpp"

#include <glm/vec3.hpp>

#include <span>

namespace bsnormal::detail {

void buildFlatRecords(FieldStorage& storage, const FaceGeometry& geometry);
void buildPhongRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry);
void buildPNRecords(FieldStorage& storage, std::span<const glm::vec3> positions,
                    std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry);
void buildBSplineRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                         std::span<const EdgeDetail> details);

}  // namespace bsnormal::detail
