#pragma once
// Step 7: the compact per-face records the evaluation reads (their layout: eval/records.hpp).

#include "build/4_fans.hpp"
#include "build/6_edge_details.hpp"
#include "build/6b_cubic_controls.hpp"
#include "build/3_face_geometry.hpp"
#include "eval/records.hpp"

#include <glm/vec3.hpp>

#include <span>

namespace bsnormal::detail {

// Each runs over the faces in parallel (`threads`); the records, the scales and the clamped
// faces' list are the same for any thread count.
void buildFlatRecords(FieldStorage& storage, const FaceGeometry& geometry, unsigned threads = 1);
/// Phong: `callerFace` (step 1b's, or empty) puts face f's record at callerFace[f], as
/// restoreCallerOrder would move it (the clamped faces' list stays by internal face).
void buildPhongRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry, unsigned threads = 1,
                       std::span<const std::uint32_t> callerFace = {});
void buildPNRecords(FieldStorage& storage, std::span<const glm::vec3> positions,
                    std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry,
                    unsigned threads = 1);
void buildBSplineRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                         std::span<const EdgeDetail> details, unsigned threads = 1);
void buildCubicRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                       const CubicControls& controls, unsigned threads = 1);

}  // namespace bsnormal::detail
