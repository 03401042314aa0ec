#pragma once
// bsnormal's option types: what NormalField::build is asked to do, and one shading query.
// Plain values with no behaviour, so that the library's internals can use them without the facade.

#include <glm/vec2.hpp>

#include <cstdint>
#include <string_view>

namespace bsnormal {

/// How the normal inside a face is computed. Chosen at build time; the field stores only what
/// the chosen method reads.
enum class Method : std::uint8_t {
    Flat,     ///< the face's geometric normal: faceted
    Phong,    ///< normalized linear blend of the three vertex normals: continuous, not smooth
    /// Phong plus a uniform cubic B-spline detail along each edge (the seed paper's method):
    /// exact wherever Phong is, 64 bytes per face, about half Cubic's time per hit
    /// and a build about 3 times faster; on coarse real meshes about Phong's smoothness, and PN's
    /// accuracy or worse.
    BSpline,
    PN,       ///< quadratic normals of curved PN triangles (Vlachos et al. 2001), a baseline
    /// A cubic Bezier triangle of normals from per-vertex Jacobians fitted to PN's edges, with a
    /// cross-derivative averaging correction (docs/method.md, "The cubic method"): on coarse real
    /// meshes the smoothest across edges and the closest to the surface's normals; 128 bytes per
    /// face. The default (docs/method.md, section 10, "Choice of the default method").
    Cubic,
};

/// How computed vertex normals weight the normals of the faces around a vertex. Ignored when the
/// mesh supplies normals.
enum class VertexWeighting : std::uint8_t {
    Uniform,  ///< plain average of the unit face normals (the seed paper's choice)
    Area,     ///< weighted by face area
    Angle,    ///< weighted by the face's corner angle at the vertex (Thurmer and Wuthrich 1998)
};

/// Which split vertices the field joins (Options::seams). Two vertices are joined where two
/// faces have an edge whose two ends are at bit-identical positions (-0 = +0), and, with supplied
/// normals, have bit-identical normals too (different normals make a hard edge); through chains of
/// such edges. Coincident vertices that share no such edge (the corners of an eye, two bodies
/// touching at a point) always stay apart. A joined edge is then smoothed or kept hard by the
/// crease angle, as if the arrays had one vertex there.
enum class SeamJoining : std::uint8_t {
    None,         ///< the arrays' own topology: every split is a boundary
    SameNormals,  ///< with supplied normals only, where they agree: a seam, never a hard edge
    /// With computed normals too: every split along coincident edges, including one made on
    /// purpose to keep a point or an edge hard (a cone's apex with a vertex per side face)
    SamePositions,
};

struct Options {
    /// Default chosen by measurement on real and held-out meshes: docs/method.md, section 10.
    Method method = Method::Cubic;
    /// Default chosen by measurement: docs/generated/results.md, "Choice of the default weighting".
    VertexWeighting weighting = VertexWeighting::Angle;
    /// An edge whose dihedral angle (the angle between its two face normals) exceeds this stays
    /// hard: the faces on either side get separate vertex normals and nothing is smoothed across
    /// it. In [0, 180]; 180 keeps every manifold, consistently wound edge smooth.
    float creaseAngleDegrees = 180.0f;
    /// Which vertices that the arrays split at one position (texture or material seams) the
    /// field joins for its smoothness (docs/method.md, section 2, "Seams"). The caller's indices
    /// are kept: faces, corners and vertexNormal(face, corner) are per the caller's triangles.
    /// Default chosen by measurement (docs/method.md): joins texture seams of supplied normals,
    /// never a deliberate split of computed ones.
    SeamJoining seams = SeamJoining::SameNormals;
    /// Threads the build may use: 1 builds on the calling thread alone; 0 uses every hardware
    /// thread (std::thread::hardware_concurrency()). The field is bit for bit the same for any
    /// count, and so is what a bad input throws (docs/method.md, "The parallel build and
    /// refits"). Only the build uses them; they have all ended when build returns. A step with
    /// fewer than 8192 items (corners, faces, edges or vertex normals) runs on the calling thread
    /// whatever the count: a thread would cost more than it saves.
    unsigned threads = 1;
};

/// One shading query for NormalField::evaluateNormals: the same arguments as evaluateNormal.
struct Hit {
    std::uint32_t face;      ///< index into MeshView::triangles, < faceCount()
    glm::vec2 barycentric;   ///< (u, v): weights of the face's second and third vertex
};

/// The enumerator's name as written in C++ ("Flat", "Phong", "BSpline", "PN", "Cubic"); "?" for a value
/// outside the enumeration.
constexpr std::string_view toString(Method method) noexcept {
    switch (method) {
    case Method::Flat: return "Flat";
    case Method::Phong: return "Phong";
    case Method::BSpline: return "BSpline";
    case Method::PN: return "PN";
    case Method::Cubic: return "Cubic";
    }
    return "?";
}

/// The enumerator's name as written in C++ ("None", "SameNormals", "SamePositions"); "?" outside it.
constexpr std::string_view toString(SeamJoining seams) noexcept {
    switch (seams) {
    case SeamJoining::None: return "None";
    case SeamJoining::SameNormals: return "SameNormals";
    case SeamJoining::SamePositions: return "SamePositions";
    }
    return "?";
}

/// The enumerator's name as written in C++ ("Uniform", "Area", "Angle"); "?" outside it.
constexpr std::string_view toString(VertexWeighting weighting) noexcept {
    switch (weighting) {
    case VertexWeighting::Uniform: return "Uniform";
    case VertexWeighting::Area: return "Area";
    case VertexWeighting::Angle: return "Angle";
    }
    return "?";
}

}  // namespace bsnormal
