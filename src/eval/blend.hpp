#pragma once
// The per-method blends: each turns one face's record and a hit's weights into an unnormalized
// normal, and finish() makes it unit. Scalar and SSE2 forms of the same arithmetic; the kernels
// (eval/kernels.cpp) call them, and add AVX2 forms of their own.
//
// On x86-64 the vectors are SSE2 registers holding (x, y, z, junk): the records are laid out for
// that (eval/records.hpp). Elsewhere a plain scalar version of the same arithmetic runs;
// tests/internal/kernels_test.cpp checks the two against each other.

#include "eval/records.hpp"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define BSNORMAL_SSE2 1
#endif

namespace bsnormal::detail {

struct Weights {
    float a, b, c;  // of corners 0, 1, 2
};

inline Weights weightsOf(float u, float v) { return {1.0f - u - v, u, v}; }

/// The six edge weights of the B-spline detail, with the record's units folded in: ls le for
/// the mid vectors and ls le (le - ls) for the skews, edges 0-1, 1-2, 2-0.
struct EdgeWeights {
    float e[6];
};

inline EdgeWeights edgeWeightsOf(const Weights& w, float midScale, float skewScale) {
    const float ab = w.a * w.b, bc = w.b * w.c, ca = w.c * w.a;
    return {{ab * midScale, bc * midScale, ca * midScale, ab * (w.b - w.a) * skewScale,
             bc * (w.c - w.b) * skewScale, ca * (w.a - w.c) * skewScale}};
}

// Unit result on the counter-clockwise side of a face whose blend may leave it. A blend that
// points below the face plane is projected onto it and lifted by 1e-5 of its length, so that
// rounding cannot leave it below (continuous across the boundary); a blend with no direction
// left gives the face normal.
inline glm::vec3 finishClamped(glm::vec3 n, const glm::vec3& faceNormal) {
    const float below = glm::dot(n, faceNormal);
    if (below < 0.0f) n += (1e-5f * std::sqrt(glm::dot(n, n)) - below) * faceNormal;
    const float lengthSquared = glm::dot(n, n);
    if (!(lengthSquared > 1e-24f)) return faceNormal;
    return n * (1.0f / std::sqrt(lengthSquared));
}

// ---- Scalar reference ---------------------------------------------------------------------

inline glm::vec3 xyz(const glm::vec4& v) { return {v.x, v.y, v.z}; }

inline glm::vec3 phongBlendScalar(const PhongFace& r, const glm::vec4* normals, const Weights& w) {
    return w.a * xyz(normals[r.index(0)]) + w.b * xyz(normals[r.index(1)]) + w.c * xyz(normals[r.index(2)]);
}

// Curved PN triangles' quadratic Bernstein blend; the factor 2 on the mid-edge terms is what keeps
// linear precision (docs/method.md, "Other methods"). Mid-edge normals are snorm16.
inline glm::vec3 pnBlendScalar(const PNFace& r, const Weights& w) {
    constexpr float unit = 1.0f / kInt16Max;
    auto mid = [&](int k) { return unit * glm::vec3(float(r.mid[k][0]), float(r.mid[k][1]), float(r.mid[k][2])); };
    return (w.a * w.a) * r.vertexNormal(0) + (w.b * w.b) * r.vertexNormal(1) + (w.c * w.c) * r.vertexNormal(2) +
           2.0f * ((w.a * w.b) * mid(0) + (w.b * w.c) * mid(1) + (w.c * w.a) * mid(2));
}

// Phong plus, per edge s -> e, ls le (mid + (le - ls) skew) (docs/method.md, "The edge detail").
inline glm::vec3 bsplineBlendScalar(const BSplineFace& r, float midScale, float skewScale, const Weights& w) {
    const EdgeWeights e = edgeWeightsOf(w, midScale, skewScale);
    glm::vec3 n = w.a * r.vertexNormal(0) + w.b * r.vertexNormal(1) + w.c * r.vertexNormal(2);
    for (int k = 0; k < 3; ++k) {
        n += e.e[k] * glm::vec3(float(r.mid[k][0]), float(r.mid[k][1]), float(r.mid[k][2]));
        n += e.e[3 + k] * glm::vec3(float(r.skew[k][0]), float(r.skew[k][1]), float(r.skew[k][2]));
    }
    return n;
}

// The cubic Bezier triangle of normals plus the cross-derivative correction (docs/method.md,
// "The cubic method"). The centre control is folded into the others' weights: with the centre
// step s, it is ((8 - 18 s) (sum of corners) + (9 s - 3) (sum of edge controls)) / 6, whose weight
// is 6 abc; each edge control is its corner's normal plus a stored offset.
inline glm::vec3 cubicBlendScalar(const CubicFace& r, float edgeScale, const Weights& w) {
    const float x[3] = {w.a, w.b, w.c};
    const float abc = w.a * w.b * w.c;
    const float s = (1.0f - float(r.centre) / kUint8Max) * float(kCubicCentreStep) +
                    float(r.centre) / kUint8Max * float(kCubicAdaptiveStep);
    const float atCorner = abc * (8.0f - 18.0f * s), atEdge = abc * (9.0f * s - 3.0f);
    glm::vec3 n(0.0f), offsets(0.0f);
    float corner[3];
    for (int k = 0; k < 3; ++k) corner[k] = x[k] * x[k] * x[k] + atCorner;
    for (int k = 0; k < 3; ++k) {
        const int l = k == 2 ? 0 : k + 1;
        const float near = 3.0f * x[k] * x[k] * x[l] + atEdge, far = 3.0f * x[k] * x[l] * x[l] + atEdge;
        corner[k] += near;
        corner[l] += far;
        const std::int16_t* a = r.edge[k][0];
        const std::int16_t* b = r.edge[k][1];
        offsets += near * glm::vec3(float(a[0]), float(a[1]), float(a[2])) + far * glm::vec3(float(b[0]), float(b[1]), float(b[2]));
    }
    for (int k = 0; k < 3; ++k) n += corner[k] * r.vertexNormal(k);
    n += edgeScale * offsets;
    if (r.corrected()) {
        // E = sum_k omega_k lambda_k V_k(t_k): omega_k = a_k^2 / sum a_j^2 with a_k = w_k w_{k+1},
        // lambda_k = w_{k+2} (1 - f w_{k+2}) (f: cubicCorrectionFalloff), t_k = w_{k+1} / (w_k + w_{k+1}).
        // Zero on every edge.
        const float falloff = cubicCorrectionFalloff(r.centre);
        float a2[3], sum = 0.0f;
        for (int k = 0; k < 3; ++k) {
            const float a = x[k] * x[k == 2 ? 0 : k + 1];
            a2[k] = a * a;
            sum += a2[k];
        }
        if (sum > 0.0f) {
            glm::vec3 e(0.0f);
            for (int k = 0; k < 3; ++k) {
                if (a2[k] == 0.0f) continue;
                const float next = x[k == 2 ? 0 : k + 1], along = x[k] + next;
                // t in [0, 1]: up to 1e-6 outside the triangle, next to a corner where the two
                // weights nearly cancel, it would run to about -1e6 (docs/method.md, section 10,
                // "Hemisphere"). Inside, next / along is in [0, 1] already.
                const float t = along > 0.0f ? std::clamp(next / along, 0.0f, 1.0f) : 0.5f;
                const float lambda = x[k == 0 ? 2 : k - 1];
                const float weight = a2[k] / sum * (lambda * (1.0f - falloff * lambda));
                const float l0 = (1.0f - t) * (1.0f - 2.0f * t), l1 = 4.0f * t * (1.0f - t), l2 = t * (2.0f * t - 1.0f);
                const std::int16_t(&v)[3][3] = r.correction[k];
                for (int i = 0; i < 3; ++i)
                    e[i] += weight * (l0 * float(v[0][i]) + l1 * float(v[1][i]) + l2 * float(v[2][i]));
            }
            n += r.correctionScale() * e;
        }
    }
    return n;
}

#if BSNORMAL_SSE2
// ---- SSE2 ---------------------------------------------------------------------------------

inline __m128 loadNormal(const glm::vec4& n) { return _mm_loadu_ps(&n.x); }

inline __m128 blend3(float a, __m128 x, float b, __m128 y, float c, __m128 z) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(a), x), _mm_mul_ps(_mm_set1_ps(b), y)),
                      _mm_mul_ps(_mm_set1_ps(c), z));
}

inline glm::vec3 toVec3(__m128 v) {
#if defined(__GNUC__) || defined(__clang__)
    return {v[0], v[1], v[2]};  // lane reads: no trip through memory
#else
    return {_mm_cvtss_f32(v), _mm_cvtss_f32(_mm_shuffle_ps(v, v, 1)), _mm_cvtss_f32(_mm_movehl_ps(v, v))};
#endif
}

// n / |n| over x, y, z (lane 3 may hold anything).
inline glm::vec3 normalizeXyz(__m128 n) {
    const __m128 sq = _mm_mul_ps(n, n);
    const __m128 sum = _mm_add_ss(_mm_add_ss(sq, _mm_shuffle_ps(sq, sq, _MM_SHUFFLE(1, 1, 1, 1))),
                                  _mm_shuffle_ps(sq, sq, _MM_SHUFFLE(2, 2, 2, 2)));
    const __m128 inverse = _mm_div_ss(_mm_set_ss(1.0f), _mm_sqrt_ss(sum));
    return toVec3(_mm_mul_ps(n, _mm_shuffle_ps(inverse, inverse, 0)));
}

inline __m128 phongBlendSse2(const PhongFace& r, const glm::vec4* normals, const Weights& w) {
    return blend3(w.a, loadNormal(normals[r.index(0)]), w.b, loadNormal(normals[r.index(1)]), w.c,
                  loadNormal(normals[r.index(2)]));
}

// The record's three float normals as (x, y, z, junk): 16-byte loads at bytes 0 and 12, and the
// third shifted down from bytes 20..35 so that no load reaches past its record's own floats.
inline void loadRecordNormals(const float (&n)[3][3], __m128& n0, __m128& n1, __m128& n2) {
    const float* p = &n[0][0];
    n0 = _mm_loadu_ps(p);
    n1 = _mm_loadu_ps(p + 3);
    n2 = _mm_castsi128_ps(_mm_srli_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 5)), 4));
}

// Three consecutive int16 at p as floats (lane 3: the next int16, finite).
inline __m128 int16x3(const std::int16_t* p) {
    const __m128i q = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
    return _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(q, q), 16));
}

inline __m128 pnBlendSse2(const PNFace& r, const Weights& w) {
    __m128 n0, n1, n2;
    loadRecordNormals(r.normal, n0, n1, n2);
    const float m = 2.0f / kInt16Max;
    return _mm_add_ps(blend3(w.a * w.a, n0, w.b * w.b, n1, w.c * w.c, n2),
                      blend3(m * w.a * w.b, int16x3(r.mid[0]), m * w.b * w.c, int16x3(r.mid[1]), m * w.c * w.a,
                             int16x3(r.mid[2])));
}

inline __m128 bsplineBlendSse2(const BSplineFace& r, float midScale, float skewScale, const Weights& w) {
    __m128 n0, n1, n2;
    loadRecordNormals(r.normal, n0, n1, n2);
    const EdgeWeights e = edgeWeightsOf(w, midScale, skewScale);
    // Three independent sums (Phong, quadratic, cubic) keep the dependency chains short.
    const __m128 mids = blend3(e.e[0], int16x3(r.mid[0]), e.e[1], int16x3(r.mid[1]), e.e[2], int16x3(r.mid[2]));
    // The nine skew bytes end the record one byte before its last: load the record's last 16
    // bytes and widen each triple (int8 -> int32 by unpacking into the top byte, then shifting).
    const __m128i tail = _mm_load_si128(reinterpret_cast<const __m128i*>(&r) + 3);
    const __m128i skews = _mm_srli_si128(tail, 6);  // skew bytes now at 0..8
    auto skew = [&](__m128i bytes) {
        const __m128i words = _mm_unpacklo_epi8(bytes, bytes);
        return _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(words, words), 24));
    };
    const __m128 cubic = blend3(e.e[3], skew(skews), e.e[4], skew(_mm_srli_si128(skews, 3)), e.e[5],
                                skew(_mm_srli_si128(skews, 6)));
    return _mm_add_ps(_mm_add_ps(blend3(w.a, n0, w.b, n1, w.c, n2), mids), cubic);
}
#endif

// ---- What evaluateNormal calls ------------------------------------------------------------

// Faces not flagged for clamping (PhongFace::clamped(), kClampFlag) were shown at build time to keep their
// blend well inside the hemisphere, so normalizing is all that is left.
#if BSNORMAL_SSE2
inline glm::vec3 finish(__m128 n, bool clamped, const FieldStorage& storage, std::uint32_t face) {
    if (clamped) [[unlikely]]
        return finishClamped(toVec3(n), storage.clampNormal(face));
    return normalizeXyz(n);
}
#endif
inline glm::vec3 finish(const glm::vec3& n, bool clamped, const FieldStorage& storage, std::uint32_t face) {
    if (clamped) [[unlikely]]
        return finishClamped(n, storage.clampNormal(face));
    return n * (1.0f / std::sqrt(glm::dot(n, n)));
}

// One face's normal, for each method and instruction set: the blend, then finish().
inline glm::vec3 evaluatePhongScalar(const PhongFace& r, const FieldStorage& s, std::uint32_t face, const Weights& w) {
    return finish(phongBlendScalar(r, s.vertexNormals.data(), w), r.clamped(), s, face);
}
inline glm::vec3 evaluatePNScalar(const PNFace& r, const FieldStorage& s, std::uint32_t face, const Weights& w) {
    return finish(pnBlendScalar(r, w), r.clamped(), s, face);
}
inline glm::vec3 evaluateBSplineScalar(const BSplineFace& r, const FieldStorage& s, std::uint32_t face,
                                       const Weights& w) {
    return finish(bsplineBlendScalar(r, s.midScale, s.skewScale, w), r.clamped(), s, face);
}

inline glm::vec3 evaluateCubicScalar(const CubicFace& r, const FieldStorage& s, std::uint32_t face, const Weights& w) {
    return finish(cubicBlendScalar(r, s.edgeScale, w), r.clamped(), s, face);
}

// With SSE2 (every x86-64), the same with the vector blends; elsewhere the scalar ones. Cubic has
// no SSE2 form: its scalar one serves there, and kernels.cpp adds an AVX2 one.
inline glm::vec3 evaluatePhong(const PhongFace& r, const FieldStorage& s, std::uint32_t face, const Weights& w) {
#if BSNORMAL_SSE2
    return finish(phongBlendSse2(r, s.vertexNormals.data(), w), r.clamped(), s, face);
#else
    return evaluatePhongScalar(r, s, face, w);
#endif
}

inline glm::vec3 evaluatePN(const PNFace& r, const FieldStorage& s, std::uint32_t face, const Weights& w) {
#if BSNORMAL_SSE2
    return finish(pnBlendSse2(r, w), r.clamped(), s, face);
#else
    return evaluatePNScalar(r, s, face, w);
#endif
}

inline glm::vec3 evaluateBSpline(const BSplineFace& r, const FieldStorage& s, std::uint32_t face, const Weights& w) {
#if BSNORMAL_SSE2
    return finish(bsplineBlendSse2(r, s.midScale, s.skewScale, w), r.clamped(), s, face);
#else
    return evaluateBSplineScalar(r, s, face, w);
#endif
}

}  // namespace bsnormal::detail
