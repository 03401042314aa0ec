#pragma once
// Step 4: smooth fans. The corners around a vertex that are connected through smooth edges form
// one fan and share one vertex normal; hard edges, boundaries and non-manifold edges separate fans.

#include "build/3_face_geometry.hpp"
#include "build/2_topology.hpp"

#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace bsnormal::detail {

struct Fans {
    Buffer<std::uint32_t> fanOfCorner;  ///< per corner (3 F)
    Buffer<std::uint32_t> vertexOfFan;  ///< per fan
    Buffer<glm::dvec3> normal;          ///< per fan, unit; filled by computeVertexNormals

    std::size_t count() const { return vertexOfFan.size(); }
};

/// True when the two half-edges of a manifold edge join their faces smoothly: they run in
/// opposite directions (consistent winding), neither face is degenerate, and the dihedral angle
/// is at most the crease angle.
bool isSmoothEdge(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles,
                  const FaceGeometry& geometry, double creaseAngleRadians);

/// Partitions the corners into fans (union-find across smooth edges). Fans are numbered in the
/// order of their first corner, so the result depends only on the input.
Fans findFans(std::span<const glm::uvec3> triangles, const EdgeTopology& topology,
              const FaceGeometry& geometry, double creaseAngleRadians, unsigned threads = 1);

}  // namespace bsnormal::detail
