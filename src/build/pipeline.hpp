#pragma once
// A build, start to end: the steps of src/build/ in the order their file names give.

#include "build/2_topology.hpp"
#include "build/4_fans.hpp"
#include "eval/records.hpp"

#include <bsnormal/mesh_view.hpp>
#include <bsnormal/options.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace bsnormal::detail {

/// What a build computes from the triangles alone (bsnormal::Topology keeps it for refits): the
/// triangles themselves (to check that a refit gets the same ones), the vertex count, step 2's
/// topology, the B-spline's first half-edge of every edge, and the fans across every joinable
/// edge with their corners grouped (step 4's result, and step 5's groups, wherever every
/// joinable edge is smooth).
struct PreparedTopology {
    Buffer<glm::uvec3> triangles;
    std::size_t vertexCount = 0;
    EdgeTopology edges;
    Buffer<std::uint32_t> firstHalfEdge;
    Fans joinableFans;  // without normals

    std::size_t memoryBytes() const;
};

/// Validates the triangles (throws Error naming the lowest bad one) and prepares them.
PreparedTopology prepareTopology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads);

/// Everything NormalField::build does but wrap the result: validate (throws Error), topology,
/// face geometry, fans, vertex normals, edge details (BSpline) or cubic controls (Cubic), face
/// records. With `prepared` (whose triangles and vertex count the caller checked are the mesh's),
/// the triangles are not validated again and its topology is used instead of step 2's: the
/// result is the same, bit for bit.
std::unique_ptr<FieldStorage> buildFieldStorage(const MeshView& mesh, const Options& options,
                                                const PreparedTopology* prepared = nullptr);

}  // namespace bsnormal::detail
