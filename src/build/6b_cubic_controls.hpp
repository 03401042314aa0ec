#pragma once
// Step 6b, Method::Cubic only: the cubic Bezier controls of every face and the cross-derivative
// correction of every joined or cut smooth edge (docs/method.md, "The cubic method"). Runs on the final fans
// (the fold rule of step 5 already ran); of the topology it needs only findCubicEdges'.

#include "build/2_topology.hpp"
#include "build/3_face_geometry.hpp"
#include "build/4_fans.hpp"

#include "eval/records.hpp"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace bsnormal::detail {

/// What step 7 encodes into CubicFace records, in double. Corner c = 3 f + k, half-edge c runs
/// from corner c to the next corner of its face (common/indices.hpp).
struct CubicControls {
    /// The two inner controls of each edge as offsets from their own corner's normal, once per
    /// joined edge (both half-edges read the same two values, bit for bit) and once per half-edge
    /// elsewhere: pair p's [2 p] next to the start of the half-edge that computed it, [2 p + 1]
    /// next to its end. Once per edge, not per half-edge: 72 bytes a face instead of 144 on a
    /// closed mesh, the largest array of the build's peak after the correction.
    Buffer<glm::dvec3> edgePairs;
    /// Per half-edge: its pair; and 1 where it reads the pair the other way round (the higher
    /// half-edge of a joined edge).
    Buffer<std::uint32_t> pairOf;
    Buffer<std::uint8_t> reversed;
    /// Per half-edge, the correction V at t = 0, 1/2, 1 along it ([3 c + i]); zero where the edge
    /// is neither joined nor cut.
    Buffer<glm::dvec3> correction;
    /// Per face, the centre rule's fade x in [0, 1] (0: step kCubicCentreStep, 1: kCubicAdaptiveStep).
    Buffer<double> centre;

    /// Half-edge c's inner control next to its start (side 0) or next to its end (side 1).
    const glm::dvec3& edge(std::size_t c, int side) const {
        return edgePairs[2 * std::size_t(pairOf[c]) + std::size_t(side ^ int(reversed[c]))];
    }
};

/// The edges step 6b reads of the topology (the pipeline frees the topology after finding them,
/// before 6b's large arrays).
struct CubicEdges {
    /// Per half-edge: the other half-edge of a manifold, consistently wound edge where both faces
    /// are non-degenerate and have the same normal at both of its ends (the edges the field is
    /// continuous across, "joined"), kNone elsewhere.
    Buffer<std::uint32_t> joined;
    /// The smooth edges the field does not join: manifold, consistently wound, both faces
    /// non-degenerate and at most the crease angle apart, but a normal differs at an end (the
    /// fold rule of step 5 cut the edge, or a cancelled fan split). Each as its two half-edges,
    /// the lower first, in the topology's edge order. They get the correction too (docs/method.md,
    /// section 10, "Cut edges"); rare (none on a mesh without folds). An edge with a third,
    /// degenerate face is non-manifold to the fans (isSmoothEdge) and is never cut, though it
    /// may be joined (degenerate faces do not count there).
    std::vector<std::array<std::uint32_t, 2>> cut;
};

/// The joined and the cut edges.
CubicEdges findCubicEdges(std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry,
                          const EdgeTopology& topology, double creaseAngleRadians, unsigned threads = 1);

/// The corner normals the cubic interpolates: the fans' normals rounded to float, as the records
/// keep them.
glm::dvec3 cubicCornerNormal(const Fans& fans, std::size_t corner);

/// The largest length kept of a fitted tangent step S e: bounds the records' per-mesh edge scale
/// where a fit on degenerate geometry runs away. PN's own step 2 (m - n) is at most 4, but fitted
/// steps reach beyond 4 on the coarse armadillos and teapots of data/realasset (a bound of 4 moved
/// single faces there by up to 16 degrees from the prototype); none reaches 64.
inline constexpr double kCubicLargestStep = 64.0;

/// The two gates of docs/method.md, "The cubic method": a vertex group's fit residual rho (root
/// mean square over its edges of |S e - d| / |d|) weighs the midpoint shift and the kink target of
/// an edge by 1 / (1 + (rho / gate)^4), rho the larger of its two ends'. Chosen on the analytic
/// suite and data/realasset with the prototypes (bsn-prototypes, x:...;gpow=4;mgate=0.2;kgate=0.15:
/// docs/prototypes.md, section 7). Edges whose PN step |d| is at most kCubicSmallestStep (the float
/// rounding of two equal normals) do not count in rho: their relative residual says nothing of the fit.
inline constexpr double kCubicMidpointGate = 0.2;
inline constexpr double kCubicKinkGate = 0.15;
inline constexpr double kCubicSmallestStep = 1e-6;

/// The weight 1 / (1 + (rho / gate)^4) of a gate.
inline double cubicGate(double rho, double gate) {
    const double q = rho / gate;
    return 1.0 / (1.0 + (q * q) * (q * q));
}

/// `edges`: findCubicEdges' (freed on return).
CubicControls computeCubicControls(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                                   const Fans& fans, const FaceGeometry& geometry, CubicEdges edges,
                                   unsigned threads = 1);

/// The centre control of a face from its corner normals n, its six edge controls (absolute, in the
/// order edge 0 next to corner 0, next to corner 1, edge 1 ..., edge 2 ...) and its step s: the
/// control that makes the cubic's value at the centroid V + 2 s (E - V), with V and E the means of
/// the corner and edge controls.
glm::dvec3 cubicCentreControl(const glm::dvec3 n[3], const glm::dvec3 edge[6], double step);

/// The step s of the centre rule for the fade x.
inline double cubicCentreStep(double x) { return (1.0 - x) * kCubicCentreStep + x * kCubicAdaptiveStep; }

}  // namespace bsnormal::detail
