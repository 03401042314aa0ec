#pragma once
// Step 6: the B-spline edge detail of every face edge (docs/method.md, sections 3 to 5).

#include "build/4_fans.hpp"

#include <glm/vec3.hpp>

#include <memory>
#include <span>
#include <vector>

namespace bsnormal::detail {

/// What one edge adds to the Phong blend of its face. For the edge from corner s to corner e of
/// a face, with barycentric weights ls, le of those corners, the unnormalized normal gains
///     ls * le * (mid + (le - ls) * skew).
/// It vanishes on the face's other two edges, and both faces of a smooth edge get the same curve
/// along it (their skews have opposite signs because they run the edge in opposite directions).
/// Single precision: the records keep 16 and 8 bits of it (computed in double, stored in float to
/// halve the largest temporary of a build).
struct EdgeDetail {
    // No member initializers: the array of them is left for its parallel loop to write (and to
    // touch first); EdgeDetail{} is zero.
    glm::vec3 mid;   ///< quadratic part: -(D_s + D_e) / 4
    glm::vec3 skew;  ///< cubic part: (D_s - D_e) / 12
};

/// One EdgeDetail per half-edge (corner c: the edge from corner c to the next corner of its face).
/// `normalsFromPositions`: the fans' normals were computed from the positions, so positions may
/// correct them (the midpoint pull); supplied normals are reproduced as given. `firstHalfEdge`
/// (firstHalfEdgeOfEdges): a half-edge whose edge's first half-edge has the same two vertex
/// normals (as stored, in float) gets that one's detail, with the skew's sign for its direction,
/// instead of computing it again: the faces of every joined edge agree along it. `groups`: the
/// fans' corner groups where the caller has them (fans.byFan, moved in so that they are freed
/// once read, before the details are computed); otherwise fans.byFan, or grouped here.
Buffer<EdgeDetail> computeEdgeDetails(std::span<const glm::vec3> positions,
                                      std::span<const glm::uvec3> triangles, const Fans& fans,
                                      const FaceGeometry& geometry, std::span<const std::uint32_t> firstHalfEdge,
                                      bool normalsFromPositions, unsigned threads = 1,
                                      std::shared_ptr<const CornerGroups> groups = nullptr);

}  // namespace bsnormal::detail
