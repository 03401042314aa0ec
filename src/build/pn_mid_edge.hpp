#pragma once
// The PN method's per-edge data (Vlachos, Peters, Boyd, Mitchell 2001, "Curved PN Triangles").

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace bsnormal::detail {

/// The mid-edge normal of edge i-j: the average normal reflected in the plane perpendicular to
/// the chord, n_ij = normalize(n_i + n_j - v (P_j - P_i)), v = 2 (P_j - P_i).(n_i + n_j) / |P_j - P_i|^2.
/// The same for both directions of the edge. When the reflected sum vanishes (opposite normals on
/// a chord-perpendicular plane), the plain average is used, and if that vanishes too, n_i.
inline glm::dvec3 pnMidEdgeNormal(const glm::dvec3& pi, const glm::dvec3& ni, const glm::dvec3& pj,
                                  const glm::dvec3& nj) {
    const glm::dvec3 chord = pj - pi;
    const double chordSquared = glm::dot(chord, chord);
    const glm::dvec3 sum = ni + nj;
    const glm::dvec3 reflected = chordSquared > 0.0 ? sum - (2.0 * glm::dot(chord, sum) / chordSquared) * chord : sum;
    for (const glm::dvec3& candidate : {reflected, sum}) {
        const double length = glm::length(candidate);
        if (length > 1e-12) return candidate / length;
    }
    return ni;
}

}  // namespace bsnormal::detail
