#pragma once
// The one definition of what a NormalField keeps: the per-face records of each method, how their
// fields are encoded, and how they are decoded. The build writes them (build/7_face_records.cpp);
// the kernels (eval/blend.hpp, eval/kernels.cpp) and NormalField::vertexNormal read them.
//
// Only the chosen method's arrays are filled. What one evaluation reads: Flat, PN and BSpline one
// record (PN and BSpline: one 64-byte cache line), Phong a record and three vertex normals, Cubic
// one record of two cache lines.

#include "common/buffer.hpp"

#include <bsnormal/options.hpp>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

namespace bsnormal::detail {

/// Full scale of the snorm16 encoding of unit vectors (PN's mid-edge normals) and of BSpline's
/// int16 mid vectors: value = stored / 32767 (times the field's mid scale for BSpline).
inline constexpr float kInt16Max = 32767.0f;
/// Full scale of BSpline's int8 skew vectors: value = stored * skew scale, |stored| <= 127.
inline constexpr float kInt8Max = 127.0f;

/// std::lround(x) (nearest, halves away from zero), bit for bit, without its library call: the
/// build rounds 46 values a Cubic face. Exact for |x| < 2^31: the truncation t and x - t are exact
/// there; other values (NaN included) take std::lround. Without branches on the rest: its sign
/// and size are data, and their mispredictions took half of step 7's time (38.5 -> 18.2 ms on an
/// 80K-face torus).
inline long roundHalfAway(double x) {
    if (!(std::abs(x) < 0x1p31)) return std::lround(x);
    const long t = static_cast<long>(x);
    const double rest = x - double(t);
    return t + long(rest >= 0.5) - long(rest <= -0.5);
}

/// PN's mid-edge normal components: snorm16 of a value clamped to [-1, 1], and back.
inline std::int16_t encodeSnorm16(double x) {
    return static_cast<std::int16_t>(roundHalfAway(std::clamp(x, -1.0, 1.0) * double(kInt16Max)));
}
inline double decodeSnorm16(std::int16_t stored) { return double(stored) / double(kInt16Max); }

/// BSpline's mid and skew components: `x` in units of `scale`, rounded and clamped to
/// [-limit, limit] (kInt16Max, kInt8Max); 0 where the scale is 0 (no detail in the whole mesh).
/// Decoded as stored * scale.
inline long encodeScaled(double x, float scale, float limit) {
    const long bound = long(limit);
    return scale > 0.0f ? std::clamp(roundHalfAway(x / double(scale)), -bound, bound) : 0l;
}

/// Phong: the indices of the face's three vertex normals in FieldStorage::vertexNormals (12
/// bytes). The first index carries kClampBit when the face takes the clamping path.
struct PhongFace {
    std::uint32_t normalIndex[3];

    static constexpr std::uint32_t kClampBit = 0x80000000u;
    static constexpr std::uint32_t kIndexMask = 0x7fffffffu;  ///< also the most vertex normals a field may have

    /// Only the first index carries the bit: the others need no mask on the hit path.
    std::uint32_t index(int corner) const { return corner == 0 ? normalIndex[0] & kIndexMask : normalIndex[corner]; }
    bool clamped() const { return (normalIndex[0] & kClampBit) != 0; }
};

/// Set in `flags` of a self-contained record (PN, BSpline) that takes the clamping path.
inline constexpr std::uint8_t kClampFlag = 1;

/// PN, one cache line: the three vertex normals, the unit mid-edge normals n_01, n_12, n_20 as
/// snorm16 (xyz each) and flags.
struct alignas(64) PNFace {
    float normal[3][3];
    std::int16_t mid[3][3];
    std::uint8_t padding[9];
    std::uint8_t flags;

    glm::vec3 vertexNormal(int corner) const { return {normal[corner][0], normal[corner][1], normal[corner][2]}; }
    bool clamped() const { return (flags & kClampFlag) != 0; }
};
static_assert(sizeof(PNFace) == 64);

/// BSpline, one cache line: the three vertex normals (float), then for edge k (corner k to
/// corner k + 1) its quadratic part mid_k as int16 in units of the field's mid scale and its
/// cubic part skew_k as int8 in units of the skew scale, then flags. One scale of each per mesh
/// keeps the two faces of an edge bit-identical along it (the skew only changes sign, which
/// rounding preserves). The skew is zero for quadratic fields, so its 8 bits cost nothing there.
/// The SIMD kernels rely on this layout: the skews are bytes 54..62, the flags byte 63.
struct alignas(64) BSplineFace {
    float normal[3][3];
    std::int16_t mid[3][3];
    std::int8_t skew[3][3];
    std::uint8_t flags;

    glm::vec3 vertexNormal(int corner) const { return {normal[corner][0], normal[corner][1], normal[corner][2]}; }
    bool clamped() const { return (flags & kClampFlag) != 0; }
};
static_assert(sizeof(BSplineFace) == 64);

/// CubicFace::flags above kClampFlag: the exponent E of the face's correction scale 2^(E - bias),
/// 0 for a face without a correction.
inline constexpr int kCubicCorrectionShift = 1;
inline constexpr int kCubicCorrectionBias = 100;
inline constexpr int kCubicCorrectionLargest = 127;  ///< the largest E (7 bits)
/// A face whose correction's largest value is below this (in units of the unit normal: 2^-16 of
/// float's rounding of it) keeps none (E = 0): such values are the double rounding of two faces'
/// derivatives that agree (flat regions), and their power-of-two scales (down to 2^-68) sent the
/// kernel's products into float's subnormal range, twice the time per hit.
inline constexpr double kCubicSmallestCorrection = 0x1p-40;

/// Cubic, two cache lines: a cubic Bezier triangle of normals plus a cross-derivative correction
/// (docs/method.md, "The cubic method"). The three vertex normals (float); for edge k (corner k
/// to corner k + 1) its two inner controls as offsets from their own corner's normal, edge[k][0]
/// next to corner k and edge[k][1] next to corner k + 1, int16 in units of the field's edge
/// scale (one scale per mesh: both faces of a joined edge store the same integers); the
/// correction's values V_k at t = 0, 1/2, 1 along edge k, int16 in units of the face's own
/// correction scale (a power of two: the correction is the face's own, and one outlier must not
/// coarsen every other face); the centre rule's fade x in [0, 1] as x * 255; flags (kClampFlag,
/// and the correction scale's exponent above it).
struct alignas(64) CubicFace {
    float normal[3][3];
    std::int16_t edge[3][2][3];
    std::int16_t correction[3][3][3];
    std::uint8_t centre;
    std::uint8_t flags;

    glm::vec3 vertexNormal(int corner) const { return {normal[corner][0], normal[corner][1], normal[corner][2]}; }
    bool clamped() const { return (flags & kClampFlag) != 0; }
    int correctionExponent() const { return flags >> kCubicCorrectionShift; }
    bool corrected() const { return correctionExponent() != 0; }
    /// 2^(E - bias), built from its bits (E - bias + 127 is in [28, 154]).
    float correctionScale() const {
        return std::bit_cast<float>(std::uint32_t(correctionExponent() - kCubicCorrectionBias + 127) << 23);
    }
};
static_assert(sizeof(CubicFace) == 128);

/// Cubic's centre rule (docs/method.md, "The cubic method"): the step s of the centroid value
/// V + 2 s (E - V) fades from kCubicCentreStep to kCubicAdaptiveStep as the largest angle between
/// the face's corner normals grows across kCubicSpreadDegrees.
inline constexpr double kCubicCentreStep = 0.5;
inline constexpr double kCubicAdaptiveStep = 0.25;
inline constexpr double kCubicSpreadDegrees[2] = {15.0, 45.0};
inline constexpr float kUint8Max = 255.0f;
/// Cubic's correction falloff (docs/method.md, "The cubic method"): the correction's blend
/// weight lambda_k = w_{k+2} becomes w_{k+2} (1 - f w_{k+2}), with f = kCubicCorrectionFalloff
/// (1 - x), x the centre rule's fade: the same cross derivative at the edge, less reach into the
/// faces whose corner normals agree (there the cubic is accurate without it), none where they
/// spread by kCubicSpreadDegrees[1] or more. f <= 1 keeps the weight in [0, w_{k+2}].
inline constexpr double kCubicCorrectionFalloff = 0.75;
/// f of a face from its stored fade: one multiply-add from the byte, like the centre step, so that
/// it is ready as early (it heads the correction's weights in the AVX2 kernels).
inline float cubicCorrectionFalloff(std::uint8_t centre) {
    return float(kCubicCorrectionFalloff) - float(centre) * float(kCubicCorrectionFalloff / double(kUint8Max));
}

struct FieldStorage {
    Method method = Method::Flat;
    std::uint32_t faceCount = 0;
    Buffer<glm::vec3> faceNormals;    ///< Flat: per face, unit
    Buffer<glm::vec4> vertexNormals;  ///< Phong: per smooth fan, unit, w = 0
    Buffer<PhongFace> phong;
    Buffer<PNFace> pn;
    Buffer<BSplineFace> bspline;
    Buffer<CubicFace> cubic;
    float edgeScale = 0.0f;  ///< Cubic: value of one unit of CubicFace::edge
    float midScale = 0.0f;   ///< BSpline: value of one unit of BSplineFace::mid
    float skewScale = 0.0f;  ///< BSpline: value of one unit of BSplineFace::skew
    /// Faces on the clamping path (PhongFace::kClampBit, kClampFlag), sorted, and their geometric
    /// normals.
    Buffer<std::uint32_t> clampedFaces;
    Buffer<glm::vec3> clampedNormals;

    /// The method's per-face array, which the kernels index by face.
    const void* records() const {
        switch (method) {
        case Method::Flat: return faceNormals.data();
        case Method::Phong: return phong.data();
        case Method::PN: return pn.data();
        case Method::BSpline: return bspline.data();
        case Method::Cubic: return cubic.data();
        }
        return nullptr;
    }

    /// The unit vertex normal at `corner` of `face`; the face normal for Flat.
    glm::vec3 vertexNormal(std::uint32_t face, int corner) const {
        switch (method) {
        case Method::Flat: return faceNormals[face];
        case Method::Phong: return glm::vec3(vertexNormals[phong[face].index(corner)]);
        case Method::PN: return pn[face].vertexNormal(corner);
        case Method::BSpline: return bspline[face].vertexNormal(corner);
        case Method::Cubic: return cubic[face].vertexNormal(corner);
        }
        return {0.0f, 0.0f, 1.0f};
    }

    /// The geometric normal of a face on the clamping path.
    const glm::vec3& clampNormal(std::uint32_t face) const {
        const auto at = std::lower_bound(clampedFaces.begin(), clampedFaces.end(), face);
        assert(at != clampedFaces.end() && *at == face);
        return clampedNormals[std::size_t(at - clampedFaces.begin())];
    }

    std::size_t memoryBytes() const {
        return heapBytes(faceNormals) + heapBytes(vertexNormals) + heapBytes(phong) + heapBytes(pn) +
               heapBytes(bspline) + heapBytes(cubic) + heapBytes(clampedFaces) + heapBytes(clampedNormals);
    }

private:
    template <class T>
    static std::size_t heapBytes(const Buffer<T>& v) {
        return v.capacity() * sizeof(T);
    }
};

}  // namespace bsnormal::detail
