#pragma once
// The records a NormalField keeps. Only the chosen method's arrays are filled. What one
// evaluation reads: Flat and PN and BSpline one record (BSpline and PN: one 64-byte cache line),
// Phong a record and three vertex normals.

#include <bsnormal/normal_field.hpp>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cstdint>
#include <vector>

namespace bsnormal {

namespace detail {

/// Set in a Phong face's first normal index when its blend may leave the face's hemisphere
/// (vertex normals far from the face normal): such faces take a slower, clamping path.
inline constexpr std::uint32_t kClampBit = 0x80000000u;
inline constexpr std::uint32_t kIndexMask = 0x7fffffffu;

/// Phong: the face's three vertex-normal indices (12 bytes).
struct PhongFace {
    std::uint32_t normal[3];
};

/// Flag bits of a self-contained record (PN, BSpline).
inline constexpr std::uint8_t kClampFlag = 1;

/// PN, one cache line: the three vertex normals, the unit mid-edge normals n_01, n_12, n_20 as
/// snorm16 (xyz each) and flags.
struct alignas(64) PNFace {
    float normal[3][3];
    std::int16_t mid[3][3];
    std::uint8_t padding[9];
    std::uint8_t flags;
};
static_assert(sizeof(PNFace) == 64);

/// BSpline, one cache line: the three vertex normals (float), then for edge k (corner k to
/// corner k + 1) its quadratic part mid_k as int16 in units of the field's mid scale and its
/// cubic part skew_k as int8 in units of the skew scale, then flags. One scale of each per mesh
/// keeps the two faces of an edge bit-identical along it (the skew only changes sign, which
/// rounding preserves). The skew is zero for quadratic fields, so its 8 bits cost nothing there.
struct alignas(64) BSplineFace {
    float normal[3][3];
    std::int16_t mid[3][3];
    std::int8_t skew[3][3];
    std::uint8_t flags;
};
static_assert(sizeof(BSplineFace) == 64);

struct FieldStorage {
    Method method = Method::Flat;
    std::uint32_t faceCount = 0;
    std::vector<glm::vec3> faceNormals;    ///< Flat: per face, unit
    std::vector<glm::vec4> vertexNormals;  ///< Phong: per smooth fan, unit, w = 0
    std::vector<detail::PhongFace> phong;
    std::vector<detail::PNFace> pn;
    std::vector<detail::BSplineFace> bspline;
    float midScale = 0.0f;   ///< BSpline: value of one unit of BSplineFace::mid
    float skewScale = 0.0f;  ///< BSpline: value of one unit of BSplineFace::skew
    /// Faces carrying kClampBit or kClampFlag, sorted, and their geometric normals.
    std::vector<std::uint32_t> clampedFaces;
    std::vector<glm::vec3> clampedNormals;

    std::size_t memoryBytes() const;
    /// The geometric normal of a clamped face.
    const glm::vec3& clampNormal(std::uint32_t face) const;
};

}  // namespace detail
}  // namespace bsnormal
