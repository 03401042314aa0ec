#pragma once
// Step 2: which half-edges of a triangle soup share an edge (corners and half-edges are numbered
// as common/indices.hpp says).

#include "common/buffer.hpp"
#include "common/indices.hpp"

#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace bsnormal::detail {

struct EdgeTopology {
    /// Per half-edge: its undirected edge, or kNone when both ends are the same vertex.
    Buffer<std::uint32_t> edgeOfHalfEdge;
    /// The half-edges of edge e are halfEdges[first[e]] .. halfEdges[first[e + 1] - 1], in
    /// increasing order. One half-edge: a boundary; two: manifold; more: non-manifold.
    Buffer<std::uint32_t> first;
    Buffer<std::uint32_t> halfEdges;

    std::size_t edgeCount() const { return first.size() - 1; }
    std::span<const std::uint32_t> halfEdgesOf(std::uint32_t edge) const {
        return {halfEdges.data() + first[edge], halfEdges.data() + first[edge + 1]};
    }
};

/// Groups the half-edges by undirected edge: a counting sort by the smaller end, then each
/// vertex's group sorted by the larger end (insertion sort on the few of a usual vertex,
/// std::sort on a hub's): O(V + F) time and memory on bounded valences, O(F log F) at worst; the
/// same result for any thread count. `withEdgeOfHalfEdge` false: edgeOfHalfEdge left empty (the
/// fans read the edges' half-edges alone; a mesh with no degenerate face needs no more).
EdgeTopology buildEdgeTopology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads = 1,
                               bool withEdgeOfHalfEdge = true);

/// Per half-edge: the lowest-numbered half-edge of its undirected edge (itself for the first),
/// kNone for a half-edge whose ends are one vertex. What lets a per-edge computation run once per
/// edge after the topology is freed: 4 bytes per corner instead of the topology's 8 and more.
Buffer<std::uint32_t> firstHalfEdgeOfEdges(const EdgeTopology& topology, unsigned threads = 1);

/// Options::seams: the triangles with seams closed, for the topology only. Wherever two
/// half-edges have their ends at the same positions (bit for bit, -0 = +0) and, with supplied
/// normals, the same normals, their end vertices are one vertex: each vertex is renamed to the
/// lowest-numbered vertex it is joined to, through any chain of such edges. Vertices that are
/// only coincident, sharing no edge (the corners of an eye), stay apart. Empty when nothing is
/// joined. A sort of the vertices and of the half-edges at coincident vertices: O(n log n).
Buffer<glm::uvec3> joinSeams(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                             std::span<const glm::vec3> normals);

}  // namespace bsnormal::detail
