#pragma once
// Step 3: per-face geometric normal and area, in double precision.

#include "common/buffer.hpp"

#include <glm/vec3.hpp>

#include <span>
#include <vector>

namespace bsnormal::detail {

struct EdgeTopology;

struct FaceGeometry {
    /// Unit geometric normal (counter-clockwise side). For a degenerate face, the fallback set by
    /// assignDegenerateNormals.
    Buffer<glm::dvec3> normal;
    /// Area; exactly 0 marks a degenerate face (its three points are collinear to within 1e-12 of
    /// its longest edge, or coincide), which has no normal of its own.
    Buffer<double> area;

    bool degenerate(std::size_t face) const { return area[face] == 0.0; }
};

FaceGeometry computeFaceGeometry(std::span<const glm::vec3> positions,
                                 std::span<const glm::uvec3> triangles, unsigned threads = 1);

/// Gives each degenerate face a normal so that Flat shading and fallbacks stay finite: the
/// normalized sum of the normals of the non-degenerate faces sharing an edge with it, else +Z.
void assignDegenerateNormals(FaceGeometry& geometry, std::span<const glm::uvec3> triangles,
                             const EdgeTopology& topology, unsigned threads = 1);

}  // namespace bsnormal::detail
