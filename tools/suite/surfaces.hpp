#pragma once
// Analytic test surfaces: meshes whose vertices lie exactly on a known surface, with the exact
// normals, and the ground truth for a hit: the surface normal at the point of the surface closest
// to the hit point (docs/evaluation.md, section 2).

#include <bsnormal/mesh.hpp>

#include <glm/vec3.hpp>

#include <functional>
#include <string>
#include <vector>

namespace bsnormal::suite {

struct Surface {
    std::string name;        ///< e.g. "torus 48x12"
    Mesh mesh;               ///< positions on the surface; normals: the exact analytic ones
    /// Closest-point normal of a point near the surface (the truth a hit is measured against).
    std::function<glm::dvec3(const glm::dvec3&)> trueNormal;
    /// Faces on the smooth part of the surface, where hits are sampled (empty: all faces).
    std::vector<std::uint32_t> smoothFaces;
    /// Crease angle that keeps the surface's own sharp features hard (180: it has none).
    float creaseAngleDegrees = 180.0f;
};

/// Sphere of radius 1 centred at the origin: `segments` around the z axis, `rings` bands from
/// pole to pole (32 x 16 is the seed paper's Ball: 960 triangles).
Surface uvSphere(int segments, int rings);
/// Icosahedron subdivided `level` times, projected on the unit sphere (level 1: 80 triangles).
Surface icosphere(int level);
/// Torus around the z axis, major radius R, minor radius r (48 x 12, R 1, r 0.35: the paper's).
Surface torus(int segments, int sides, double R = 1.0, double r = 0.35);
/// An irregular torus: the grid's vertices jittered by up to 25% of a step in both parameters
/// and each quad split along a random diagonal (seeded), so that valences and shapes vary.
Surface irregularTorus(int segments, int sides, std::uint64_t seed, double R = 1.0, double r = 0.35);
/// Icosphere whose vertices are moved along the sphere by up to 25% of an edge (seeded).
Surface jitteredIcosphere(int level, std::uint64_t seed);
/// Ellipsoid with semi-axes (a, b, c), UV-parametrized like uvSphere. Truth: the closest point by
/// the 1-D root of Eberly ("Distance from a point to an ellipse, an ellipsoid, or a
/// hyperellipsoid", Geometric Tools, 2013), solved by bisection.
Surface ellipsoid(int segments, int rings, glm::dvec3 semiAxes = {1.0, 0.6, 0.35});
/// Open cylinder of radius 1 around the z axis, height 2, `segments` around, `stacks` along.
Surface cylinder(int segments, int stacks);
/// Cone of base radius 1, height 2, apex up, with a fan-triangulated base (32 segments: the
/// paper's Cone, 62 triangles). Apex and rim are creases: the apex is one vertex per side face
/// (so side faces share only rim vertices) and the rim is hard at the crease angle (60 degrees).
/// Smooth part: the side, sampled alone.
Surface cone(int segments);
/// Regular planar lattice in z = 0 with `n` x `n` unit squares, each split along the same
/// diagonal. Truth: +z.
Surface planarLattice(int n);
/// Axis-aligned cube [-1, 1]^3, each side split into `n` x `n` squares of two triangles; its 12
/// edges are creases (crease angle 45 degrees).
Surface cube(int n);

}  // namespace bsnormal::suite
