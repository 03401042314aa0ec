#pragma once
// How a test sees whether a mesh is closed: its undirected edges counted by their number of faces.

#include <glm/vec3.hpp>

#include <algorithm>
#include <cstdint>
#include <map>
#include <span>
#include <utility>

namespace bsn_render::test {

/// Faces per edge -> number of edges with that many: {1: open boundary, 2: manifold, 3+: more}.
inline std::map<int, int> edgesByFaceCount(std::span<const glm::uvec3> triangles) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> faces;
    for (const glm::uvec3& t : triangles)
        for (int k = 0; k < 3; ++k) ++faces[std::minmax(t[k], t[(k + 1) % 3])];
    std::map<int, int> edges;
    for (const auto& [edge, n] : faces) ++edges[n];
    return edges;
}

/// Edges with one face: the mesh's open boundary.
inline int boundaryEdges(std::span<const glm::uvec3> triangles) { return edgesByFaceCount(triangles)[1]; }

}  // namespace bsn_render::test
