#include "build/3_face_geometry.hpp"

#include "build/2_topology.hpp"
#include "common/parallel.hpp"

#include <glm/geometric.hpp>

#include <algorithm>

namespace bsnormal::detail {

FaceGeometry computeFaceGeometry(std::span<const glm::vec3> positions,
                                 std::span<const glm::uvec3> triangles, unsigned threads) {
    FaceGeometry geometry;
    geometry.normal.resize(triangles.size());
    geometry.area.resize(triangles.size());
    forEachChunk(threads, triangles.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) {
            // Differences of floats are exact in double, so the cross product is accurate even for
            // slivers and for meshes far from the origin.
            const glm::dvec3 a(positions[triangles[f][0]]);
            const glm::dvec3 e1 = glm::dvec3(positions[triangles[f][1]]) - a;
            const glm::dvec3 e2 = glm::dvec3(positions[triangles[f][2]]) - a;
            const glm::dvec3 e3 = e2 - e1;
            const glm::dvec3 c = glm::cross(e1, e2);
            const double twiceArea = glm::length(c);
            const double longest = std::max({glm::dot(e1, e1), glm::dot(e2, e2), glm::dot(e3, e3)});
            if (longest > 0.0 && twiceArea > 1e-12 * longest) {
                geometry.normal[f] = c / twiceArea;
                geometry.area[f] = 0.5 * twiceArea;
            } else {
                geometry.normal[f] = glm::dvec3(0.0);
                geometry.area[f] = 0.0;
            }
        }
    });
    return geometry;
}

void assignDegenerateNormals(FaceGeometry& geometry, std::span<const glm::uvec3> triangles,
                             const EdgeTopology& topology, unsigned threads) {
    // In parallel: a degenerate face's normal is written by its own chunk and read by none (only
    // non-degenerate faces' normals are summed).
    forEachChunk(threads, triangles.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) {
            if (!geometry.degenerate(f)) continue;
            glm::dvec3 sum(0.0);
            for (std::uint32_t c = static_cast<std::uint32_t>(3 * f); c < 3 * f + 3; ++c) {
                const std::uint32_t edge = topology.edgeOfHalfEdge[c];
                if (edge == kNone) continue;
                for (std::uint32_t h : topology.halfEdgesOf(edge))
                    if (!geometry.degenerate(h / 3)) sum += geometry.normal[h / 3];
            }
            const double length = glm::length(sum);
            geometry.normal[f] = length > 1e-6 ? sum / length : glm::dvec3(0.0, 0.0, 1.0);
        }
    });
}

}  // namespace bsnormal::detail
