#pragma once
// The suite's metrics (docs/evaluation.md, section 2): angular error against the
// closest-point truth, continuity, vertex spread and cross-edge kink.

#include "surfaces.hpp"

#include <bsnormal/normal_field.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace bsnormal::suite {

/// Unit length (to `tolerance`) and finite: what every normal the library returns must be.
inline bool isUnit(const glm::vec3& n, double tolerance = 1e-5) {
    return std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) &&
           std::abs(glm::length(glm::dvec3(n)) - 1.0) <= tolerance;
}

/// A sampled point of a face: face and barycentric (u, v) as NormalField takes them (a bsnormal::Hit),
/// and the point they name, where the truth is evaluated.
struct SurfaceHit {
    std::uint32_t face;
    glm::vec2 barycentric;
    glm::dvec3 point;
};

/// Normal at a hit: a NormalField, or any other method under test.
using Evaluator = std::function<glm::vec3(std::uint32_t face, glm::vec2 barycentric)>;

/// `count` hits uniformly distributed by area over `faces` (all faces when empty), from `seed`.
std::vector<SurfaceHit> sampleHits(const Mesh& mesh, std::span<const std::uint32_t> faces, std::size_t count,
                            std::uint64_t seed);

/// `count` hits for NormalField::evaluateNormals: faces uniform over 0..faceCount-1 (not by
/// area), barycentrics uniform over the triangle, in random order, from `seed`. For timings and
/// for checks that need only valid hits.
std::vector<bsnormal::Hit> uniformFaceHits(std::size_t faceCount, std::size_t count, std::uint64_t seed);

struct ErrorStats {
    double mean = 0.0, p95 = 0.0, max = 0.0;  // degrees
};

/// The truth at each hit, computed once for all methods measured on the same hits.
std::vector<glm::dvec3> truthAt(std::span<const SurfaceHit> hits, const std::function<glm::dvec3(const glm::dvec3&)>& truth);

/// Angle between the evaluated normal and the truth at each hit (`truths` from truthAt).
/// Precondition: finite evaluated normals and truths (a NaN makes the statistics meaningless).
ErrorStats angularError(std::span<const SurfaceHit> hits, const Evaluator& evaluate, std::span<const glm::dvec3> truths);

/// An edge with exactly two faces, seen from each: the corner indices (0..2) of the edge's first
/// and second vertex (the smaller and the larger index) in each face.
struct EdgeSides {
    std::uint32_t face[2];
    int from[2], to[2];

    /// Whether the two faces run the edge in opposite directions (consistent winding).
    bool consistent() const { return (to[0] == (from[0] + 1) % 3) != (to[1] == (from[1] + 1) % 3); }
};

/// Every edge with exactly two faces, in the order of its vertex pair.
std::vector<EdgeSides> sharedEdges(const Mesh& mesh);

/// Whether `field` joins the two faces of edge `e`: they run it in opposite directions and give the
/// same vertex normal (bit for bit) at both ends. Creases, and corners the fold rule detaches
/// (docs/method.md, section 2, "Folds"), leave edges unjoined; continuity is promised on the rest.
bool joins(const NormalField& field, const EdgeSides& e);

/// Those of `edges` (e.g. sharedEdges or smoothEdges of the field's mesh) that `field` joins
/// (joins), in their order: the edges its C0 gap is measured over.
std::vector<EdgeSides> joinedEdges(std::span<const EdgeSides> edges, const NormalField& field);

/// The mesh's smooth edges as the metrics see them: shared edges with consistent winding, both
/// faces in `faces` (all when empty), dihedral angle at most `creaseDegrees`.
std::vector<EdgeSides> smoothEdges(const Mesh& mesh, std::span<const std::uint32_t> faces, float creaseDegrees);

/// Largest angle (degrees) between the two faces' normals at the same point of a smooth edge, at
/// `samples` (>= 2) points an edge evenly spaced from end to end (9: every eighth of it).
double continuityJump(const Mesh& mesh, std::span<const EdgeSides> edges, const Evaluator& evaluate,
                      int samples = 9);

/// Largest angle (degrees) between the normal one face around a vertex gives at that vertex and
/// the first face's (not pairwise: two faces 80 degrees apart on either side of the first count
/// 40), over vertices all of whose edges are smooth (docs/evaluation.md, section 2.4).
double vertexSpread(const Mesh& mesh, std::span<const EdgeSides> edges, const Evaluator& evaluate);

/// The kink's difference step, as a fraction of the edge's length (docs/evaluation.md, 2.5).
inline constexpr double kKinkStep = 0.02;

/// Mean over smooth edges of |dn/dw_1 + dn/dw_2| (radians per unit length): w_s is the unit
/// vector in face s's plane perpendicular to the edge, pointing into the face; a field with a
/// continuous derivative across the edge gives 0. Second-order one-sided differences just inside
/// each face, at three points along the edge, with steps of `step` times the edge's length (their
/// error is of order step^2: docs/evaluation.md, 2.5, "The step").
double crossEdgeKink(const Mesh& mesh, std::span<const EdgeSides> edges, const Evaluator& evaluate,
                     double step = kKinkStep);

/// The same kink measured on the truth itself (the closest-point normal of the flat mesh's points).
double crossEdgeKink(const Mesh& mesh, std::span<const EdgeSides> edges,
                     const std::function<glm::dvec3(const glm::dvec3&)>& truth, double step = kKinkStep);

}  // namespace bsnormal::suite
