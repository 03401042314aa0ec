#pragma once
// Step 4: smooth fans. The corners around a vertex that are connected through smooth edges form
// one fan and share one vertex normal; hard edges, boundaries and non-manifold edges separate fans.

#include "build/3_face_geometry.hpp"
#include "build/2_topology.hpp"

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace bsnormal::detail {

/// Corners grouped by fan, increasing within a fan: fan f's are corners[start[f]] ..
/// corners[start[f + 1] - 1].
struct CornerGroups {
    Buffer<std::uint32_t> corners, start;
};

struct Fans {
    Buffer<std::uint32_t> fanOfCorner;  ///< per corner (3 F)
    Buffer<std::uint32_t> vertexOfFan;  ///< per fan
    Buffer<glm::dvec3> normal;          ///< per fan, unit; filled by computeVertexNormals
    /// Optional (groupCornersByFan), valid where hasCornerGroups(): steps 5 and 6 group the
    /// corners themselves otherwise. Shared, read-only: a refit's copy of a Topology's fans
    /// shares their groups.
    std::shared_ptr<const CornerGroups> byFan;

    std::size_t count() const { return vertexOfFan.size(); }
    bool hasCornerGroups() const { return byFan && byFan->start.size() == count() + 1; }
};

/// The corners grouped by fan (a stable counting sort of the corners by fan).
std::shared_ptr<const CornerGroups> groupCornersByFan(const Fans& fans, unsigned threads = 1);

/// True when the two half-edges of an edge can join their faces: it has two, of two faces, that
/// run in opposite directions (consistent winding). Depends on the triangles only.
bool isJoinableEdge(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles);

/// True when the two half-edges of a manifold edge join their faces smoothly: the edge is
/// joinable, neither face is degenerate, and the dihedral angle is at most the crease angle.
bool isSmoothEdge(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles,
                  const FaceGeometry& geometry, double creaseAngleRadians);

/// Partitions the corners into fans (union-find across smooth edges). Fans are numbered in the
/// order of their first corner, so the result depends only on the input, not on `threads`.
/// `joinableFans` (optional, findJoinableFans of the same triangles): returned as they are when
/// every joinable edge is smooth, the partition they hold then (what a refit reuses).
Fans findFans(std::span<const glm::uvec3> triangles, const EdgeTopology& topology,
              const FaceGeometry& geometry, double creaseAngleRadians, unsigned threads = 1,
              const Fans* joinableFans = nullptr);

/// The fans across every joinable edge, the corners grouped by fan: findFans' result wherever all
/// joinable edges are smooth, from the triangles alone.
Fans findJoinableFans(std::span<const glm::uvec3> triangles, const EdgeTopology& topology, unsigned threads = 1);

}  // namespace bsnormal::detail
