// The kernels: each reads one face's record and returns its unit normal. Scalar and SSE2 forms
// come from eval/blend.hpp; the AVX2 + FMA forms are here, with the batch loops and the choice.

#include "eval/kernels.hpp"

#include "eval/blend.hpp"

#include <cassert>
#include <bit>
#include <cstring>

#if BSNORMAL_SSE2 && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define BSNORMAL_AVX2 1
#endif

namespace bsnormal::detail {
namespace {

glm::vec3 emptyKernel(const void*, const FieldStorage*, std::uint32_t, glm::vec2) noexcept { return {0.0f, 0.0f, 1.0f}; }

glm::vec3 flatKernel(const void* records, const FieldStorage* s, std::uint32_t face, glm::vec2) noexcept {
    assert(face < s->faceCount);
    (void)s;
    return static_cast<const glm::vec3*>(records)[face];
}

// A kernel from a per-record evaluation: the one place where the untyped record array gets its type.
template <class Record, glm::vec3 (*evaluate)(const Record&, const FieldStorage&, std::uint32_t, const Weights&)>
glm::vec3 recordKernel(const void* records, const FieldStorage* s, std::uint32_t face, glm::vec2 uv) noexcept {
    assert(face < s->faceCount);
    return evaluate(static_cast<const Record*>(records)[face], *s, face, weightsOf(uv.x, uv.y));
}

// SSE2 where available; plain C++ (what runs where there is no SSE2; on x86-64 the reference the
// tests compare with).
constexpr Kernel phongKernel = &recordKernel<PhongFace, evaluatePhong>;
constexpr Kernel pnKernel = &recordKernel<PNFace, evaluatePN>;
constexpr Kernel bsplineKernel = &recordKernel<BSplineFace, evaluateBSpline>;
constexpr Kernel phongKernelScalar = &recordKernel<PhongFace, evaluatePhongScalar>;
constexpr Kernel pnKernelScalar = &recordKernel<PNFace, evaluatePNScalar>;
constexpr Kernel bsplineKernelScalar = &recordKernel<BSplineFace, evaluateBSplineScalar>;
// Cubic: the scalar kernel serves SSE2 too (the AVX2 one is below).
constexpr Kernel cubicKernel = &recordKernel<CubicFace, evaluateCubicScalar>;
// How far ahead evaluateMany prefetches Cubic's records (both of their cache lines).
constexpr std::size_t kCubicPrefetchDistance = 8;

#if BSNORMAL_AVX2
// The same arithmetic with AVX2 + FMA (three-operand forms, sign-extending loads, fused
// multiply-adds). The target attribute stays on these functions: the SSE2 helpers of eval/blend.hpp
// they call are inlined into them (and re-encoded), and no function of external linkage is ever
// compiled with AVX2, so nothing can leak these instructions to processors without them.
#define BSNORMAL_TARGET __attribute__((target("avx2,fma")))

BSNORMAL_TARGET inline __m128 int16x3Avx2(const std::int16_t* p) {
    return _mm_cvtepi32_ps(_mm_cvtepi16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}

// The fourth byte read is the next triple's (or the flags): a junk lane.
BSNORMAL_TARGET inline __m128 int8x3Avx2(const std::int8_t* p) {
    return _mm_cvtepi32_ps(_mm_cvtepi8_epi32(_mm_loadu_si32(p)));
}

template <int lane>
BSNORMAL_TARGET inline __m128 broadcastAvx2(__m128 v) {
    return _mm_permute_ps(v, _MM_SHUFFLE(lane, lane, lane, lane));
}

BSNORMAL_TARGET inline glm::vec3 normalizedAvx2(__m128 n) {
    return toVec3(_mm_div_ps(n, _mm_sqrt_ps(_mm_dp_ps(n, n, 0x7f))));
}

// Kept out of line so that the fast path needs no stack frame.
[[gnu::noinline, gnu::cold]] glm::vec3 clampedAvx2(float x, float y, float z, const FieldStorage& s,
                                                   std::uint32_t face) noexcept {
    return finishClamped({x, y, z}, s.clampNormal(face));
}

// The blend made a unit normal; faces flagged at build time take the clamping path.
BSNORMAL_TARGET inline glm::vec3 finishAvx2(__m128 n, bool clamped, const FieldStorage& s, std::uint32_t face) noexcept {
    if (clamped) [[unlikely]] {
        const glm::vec3 v = toVec3(n);
        return clampedAvx2(v.x, v.y, v.z, s, face);
    }
    return normalizedAvx2(n);
}

// The corner weights (a, b, c, 0) = (1 - u - v, u, v, 0) in one register, from (u, v) without a
// trip through memory.
BSNORMAL_TARGET inline __m128 cornerWeightsAvx2(glm::vec2 uv) {
    const __m128 bc = _mm_castsi128_ps(_mm_cvtsi64_si128(std::bit_cast<long long>(uv)));  // (b, c, 0, 0)
    const __m128 a = _mm_sub_ss(_mm_sub_ss(_mm_set_ss(1.0f), bc), _mm_movehdup_ps(bc));    // (a, ., ., .)
    return _mm_move_ss(_mm_shuffle_ps(bc, bc, _MM_SHUFFLE(3, 1, 0, 3)), a);               // (a, b, c, 0)
}

BSNORMAL_TARGET glm::vec3 bsplineKernelAvx2(const void* records, const FieldStorage* s, std::uint32_t face,
                                            glm::vec2 uv) noexcept {
    assert(face < s->faceCount);
    const BSplineFace& r = static_cast<const BSplineFace*>(records)[face];
    // Edge weights for edges (0-1, 1-2, 2-0) at once: products (ab, bc, ca) and differences
    // (b - a, c - b, a - c) of the corner weights and their rotation (b, c, a).
    const __m128 w = cornerWeightsAvx2(uv);
    const __m128 next = _mm_permute_ps(w, _MM_SHUFFLE(3, 0, 2, 1));
    const __m128 products = _mm_mul_ps(w, next);
    const __m128 mids = _mm_mul_ps(products, _mm_set1_ps(s->midScale));
    const __m128 skews = _mm_mul_ps(_mm_mul_ps(products, _mm_sub_ps(next, w)), _mm_set1_ps(s->skewScale));
    __m128 n0, n1, n2;
    loadRecordNormals(r.normal, n0, n1, n2);
    // Three independent sums (Phong, quadratic, cubic): a chain of nine dependent FMAs would make
    // the kernel latency-bound.
    __m128 phong = _mm_mul_ps(broadcastAvx2<0>(w), n0);
    __m128 quadratic = _mm_mul_ps(broadcastAvx2<0>(mids), int16x3Avx2(r.mid[0]));
    __m128 cubic = _mm_mul_ps(broadcastAvx2<0>(skews), int8x3Avx2(r.skew[0]));
    phong = _mm_fmadd_ps(broadcastAvx2<1>(w), n1, phong);
    quadratic = _mm_fmadd_ps(broadcastAvx2<1>(mids), int16x3Avx2(r.mid[1]), quadratic);
    cubic = _mm_fmadd_ps(broadcastAvx2<1>(skews), int8x3Avx2(r.skew[1]), cubic);
    phong = _mm_fmadd_ps(broadcastAvx2<2>(w), n2, phong);
    quadratic = _mm_fmadd_ps(broadcastAvx2<2>(mids), int16x3Avx2(r.mid[2]), quadratic);
    cubic = _mm_fmadd_ps(broadcastAvx2<2>(skews), int8x3Avx2(r.skew[2]), cubic);
    const __m128 n = _mm_add_ps(phong, _mm_add_ps(quadratic, cubic));
    return finishAvx2(n, r.clamped(), *s, face);
}

BSNORMAL_TARGET glm::vec3 pnKernelAvx2(const void* records, const FieldStorage* s, std::uint32_t face,
                                       glm::vec2 uv) noexcept {
    assert(face < s->faceCount);
    const PNFace& r = static_cast<const PNFace*>(records)[face];
    const float b = uv.x, c = uv.y, a = 1.0f - b - c;
    const float m = 2.0f / kInt16Max;
    __m128 n0, n1, n2;
    loadRecordNormals(r.normal, n0, n1, n2);
    __m128 n = _mm_mul_ps(_mm_set1_ps(a * a), n0);
    n = _mm_fmadd_ps(_mm_set1_ps(b * b), n1, n);
    n = _mm_fmadd_ps(_mm_set1_ps(c * c), n2, n);
    n = _mm_fmadd_ps(_mm_set1_ps(m * a * b), int16x3Avx2(r.mid[0]), n);
    n = _mm_fmadd_ps(_mm_set1_ps(m * b * c), int16x3Avx2(r.mid[1]), n);
    n = _mm_fmadd_ps(_mm_set1_ps(m * c * a), int16x3Avx2(r.mid[2]), n);
    return finishAvx2(n, r.clamped(), *s, face);
}

BSNORMAL_TARGET inline glm::vec3 phongAvx2(const PhongFace& r, const glm::vec4* normals, const FieldStorage& s,
                                           std::uint32_t face, glm::vec2 uv) noexcept {
    const float b = uv.x, c = uv.y, a = 1.0f - b - c;
    __m128 n = _mm_mul_ps(_mm_set1_ps(a), _mm_loadu_ps(&normals[r.index(0)].x));
    n = _mm_fmadd_ps(_mm_set1_ps(b), _mm_loadu_ps(&normals[r.index(1)].x), n);
    n = _mm_fmadd_ps(_mm_set1_ps(c), _mm_loadu_ps(&normals[r.index(2)].x), n);
    return finishAvx2(n, r.clamped(), s, face);
}

BSNORMAL_TARGET glm::vec3 phongKernelAvx2(const void* records, const FieldStorage* s, std::uint32_t face,
                                          glm::vec2 uv) noexcept {
    assert(face < s->faceCount);
    return phongAvx2(static_cast<const PhongFace*>(records)[face], s->vertexNormals.data(), *s, face, uv);
}

template <int lane>
BSNORMAL_TARGET inline __m256 broadcastPair(__m256 v) {
    return _mm256_permute_ps(v, _MM_SHUFFLE(lane, lane, lane, lane));
}

// Two consecutive int16 triples at p as eight floats: p[0..2] in lanes 0-2, p[3..5] in lanes
// 3-5 (lanes 6, 7: p[6], p[7], finite and unused). The load reads p[0..7]: callers keep that in
// the record. With the weights placed to match (tripleWeights) instead of the values moved to the
// halves, a pair of triples takes a load, a widening and a conversion.
BSNORMAL_TARGET inline __m256 int16x8Avx2(const std::int16_t* p) {
    return _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
}

// Lane k of each half of `pair` for int16x8Avx2's layout: the low half's in lanes 0-2, the high
// half's in lanes 3-5 (6, 7: anything).
template <int k>
BSNORMAL_TARGET inline __m256 tripleWeights(__m256 pair) {
    return _mm256_permutevar8x32_ps(pair, _mm256_setr_epi32(k, k, k, 4 + k, 4 + k, 4 + k, k, k));
}

// Lanes 0-2 of int16x8Avx2's layout, and lanes 3-5 moved to lanes 0-2.
BSNORMAL_TARGET inline __m128 tripleLow(__m256 v) { return _mm256_castps256_ps128(v); }
BSNORMAL_TARGET inline __m128 tripleHigh(__m256 v) {
    return _mm256_castps256_ps128(_mm256_permutevar8x32_ps(v, _mm256_setr_epi32(3, 4, 5, 6, 7, 7, 7, 7)));
}

// Lanes 0-2 of `sums` plus lanes 3-5, in lanes 0-2.
BSNORMAL_TARGET inline __m128 tripleSum(__m256 sums) { return _mm_add_ps(tripleLow(sums), tripleHigh(sums)); }

// finishAvx2's normalization with the squared length summed as _mm_dp_ps(n, n, 0x7f) sums it,
// ((x x + y y) + z z), hence the same bits, in fewer operations than a dot-product instruction.
// (rsqrtps and a Newton step, whose bits would differ between processor makers, measured no
// faster here.)
BSNORMAL_TARGET inline __m128 unitAvx2(__m128 n) {
    const __m128 sq = _mm_mul_ps(n, n);
    const __m128 sum = _mm_add_ss(_mm_add_ss(sq, _mm_movehdup_ps(sq)), _mm_movehl_ps(sq, sq));
    return _mm_div_ps(n, _mm_sqrt_ps(_mm_broadcastss_ps(sum)));
}

BSNORMAL_TARGET inline glm::vec3 finishCubicAvx2(__m128 n, bool clamped, const FieldStorage& s, std::uint32_t face) noexcept {
    if (clamped) [[unlikely]] {
        const glm::vec3 v = toVec3(n);
        return clampedAvx2(v.x, v.y, v.z, s, face);
    }
    return toVec3(unitAvx2(n));
}

// The scaled correction's form is taken where its scale M (below) is at least this: M^2 |N|^2 is
// then far from float's underflow, so that the normalization sees a normal float. M is below it
// only within about 1e-3 of a corner (M ~ eps^4 there), where the divided form runs.
constexpr float kCubicScaledLeast = 0x1p-40f;

// The cubic part N of cubicBlendScalar (the Bezier triangle with the centre folded in).
BSNORMAL_TARGET inline __m128 cubicPartAvx2(const CubicFace& r, const FieldStorage& s, __m128 x, __m128 next, glm::vec2 uv) {
    const float abc = uv.x * uv.y * (1.0f - uv.x - uv.y);
    // The centre step, from kCubicCentreStep at centre 0 to kCubicAdaptiveStep at 255, by a
    // multiply-add instead of cubicBlendScalar's division (a long latency at the head of the kernel).
    constexpr float kStepPerUnit = float((kCubicAdaptiveStep - kCubicCentreStep) / kUint8Max);
    const float step = float(kCubicCentreStep) + float(r.centre) * kStepPerUnit;
    const __m128 atCorner = _mm_set1_ps(abc * (8.0f - 18.0f * step)), atEdge = _mm_set1_ps(abc * (9.0f * step - 3.0f));
    const __m128 xx = _mm_mul_ps(x, x);
    // Per edge k: the weights of its control next to corner k (near, 3 x_k^2 x_{k+1}) and next to
    // corner k + 1 (far, 3 x_k x_{k+1}^2), from one product 3 x_k x_{k+1}.
    const __m128 products3 = _mm_mul_ps(_mm_set1_ps(3.0f), _mm_mul_ps(x, next));
    const __m128 near = _mm_fmadd_ps(products3, x, atEdge);
    const __m128 far = _mm_fmadd_ps(products3, next, atEdge);
    // Each corner's normal carries its own cubic term, the centre's share and both edge controls
    // beside it (each is the corner's normal plus an offset): near of its edge, far of the one before.
    const __m128 farBefore = _mm_permute_ps(far, _MM_SHUFFLE(3, 1, 0, 2));
    const __m128 corner = _mm_add_ps(_mm_fmadd_ps(xx, x, atCorner), _mm_add_ps(near, farBefore));
    __m128 n0, n1, n2;
    loadRecordNormals(r.normal, n0, n1, n2);
    __m128 normals = _mm_mul_ps(broadcastAvx2<0>(corner), n0);
    normals = _mm_fmadd_ps(broadcastAvx2<1>(corner), n1, normals);
    normals = _mm_fmadd_ps(broadcastAvx2<2>(corner), n2, normals);
    // Lanes 0-2: the controls next to corner k times near_k; lanes 3-5: next to k + 1 times far_k.
    const __m256 nearFar = _mm256_set_m128(far, near);
    __m256 offsets = _mm256_mul_ps(tripleWeights<0>(nearFar), int16x8Avx2(r.edge[0][0]));
    offsets = _mm256_fmadd_ps(tripleWeights<1>(nearFar), int16x8Avx2(r.edge[1][0]), offsets);
    offsets = _mm256_fmadd_ps(tripleWeights<2>(nearFar), int16x8Avx2(r.edge[2][0]), offsets);
    return _mm_fmadd_ps(_mm_set1_ps(s.edgeScale), tripleSum(offsets), normals);
}

// The correction's stored values of each edge k weighted by its Lagrange weights (lane k of l0,
// l1, l2): at t = 0 and 1/2 in lanes 0-2 and 3-5 of at01 (int16x8Avx2's layout), at t = 1 in at1.
struct CorrectionSums {
    __m256 at01;
    __m128 at1;
};
BSNORMAL_TARGET inline CorrectionSums correctionSumsAvx2(const CubicFace& r, __m128 l0, __m128 l1, __m128 l2) {
    const __m256 l01 = _mm256_set_m128(l1, l0);
    __m256 at01 = _mm256_mul_ps(tripleWeights<0>(l01), int16x8Avx2(r.correction[0][0]));
    __m128 at1 = _mm_mul_ps(broadcastAvx2<0>(l2), int16x3Avx2(r.correction[0][2]));
    at01 = _mm256_fmadd_ps(tripleWeights<1>(l01), int16x8Avx2(r.correction[1][0]), at01);
    at1 = _mm_fmadd_ps(broadcastAvx2<1>(l2), int16x3Avx2(r.correction[1][2]), at1);
    at01 = _mm256_fmadd_ps(tripleWeights<2>(l01), int16x8Avx2(r.correction[2][0]), at01);
    at1 = _mm_fmadd_ps(broadcastAvx2<2>(l2), int16x3Avx2(r.correction[2][2]), at1);
    return {at01, at1};
}

// The correction's falloff factor 1 - f w_{k+2} of lambda_k = w_{k+2} (1 - f w_{k+2}), from
// `previous` (w_{k+2} in lane k).
BSNORMAL_TARGET inline __m128 falloffAvx2(const CubicFace& r, __m128 previous) {
    return _mm_fnmadd_ps(_mm_set1_ps(cubicCorrectionFalloff(r.centre)), previous, _mm_set1_ps(1.0f));
}

// N plus cubicBlendScalar's correction as it writes it, with its divisions (dividedCubicAvx2).
BSNORMAL_TARGET inline __m128 dividedCorrectionAvx2(const CubicFace& r, __m128 n, __m128 x, __m128 next) noexcept {
    const __m128 previous = _mm_permute_ps(x, _MM_SHUFFLE(3, 1, 0, 2));
    const __m128 products = _mm_mul_ps(x, next);
    const __m128 a2 = _mm_mul_ps(products, products);  // lane 3: 0
    const float sum = a2[0] + a2[1] + a2[2];
    if (!(sum > 0.0f)) return n;
    const __m128 along = _mm_add_ps(x, next);
    const __m128 quotients = _mm_div_ps(next, along);  // lane 3: 0 / 0, unused
    // Divided by the sum, not times its reciprocal: about 1e-20 from a corner the sum is
    // subnormal, its reciprocal overflows, and an edge with a_k = 0 got 0 * inf (NaN normals
    // before).
    const __m128 weight = _mm_div_ps(_mm_mul_ps(a2, _mm_mul_ps(previous, falloffAvx2(r, previous))), _mm_set1_ps(sum));
    // t = 1/2 where the edge has no weight at all (its term has weight 0 then); in [0, 1] as
    // cubicBlendScalar's std::clamp has it (a NaN and a -0 kept: maxps and minps return their
    // second operand then).
    const __m128 t = _mm_blendv_ps(_mm_set1_ps(0.5f), _mm_min_ps(_mm_set1_ps(1.0f), _mm_max_ps(_mm_setzero_ps(), quotients)),
                                   _mm_cmpgt_ps(along, _mm_setzero_ps()));
    const __m128 one = _mm_set1_ps(1.0f), two = _mm_set1_ps(2.0f);
    const __m128 rest = _mm_sub_ps(one, t);
    // The quadratic Lagrange weights at t = 0, 1/2, 1, times omega lambda.
    const __m128 l0 = _mm_mul_ps(weight, _mm_mul_ps(rest, _mm_fnmadd_ps(two, t, one)));
    const __m128 l1 = _mm_mul_ps(weight, _mm_mul_ps(_mm_set1_ps(4.0f), _mm_mul_ps(t, rest)));
    const __m128 l2 = _mm_mul_ps(weight, _mm_mul_ps(t, _mm_fmsub_ps(two, t, one)));
    const CorrectionSums e = correctionSumsAvx2(r, l0, l1, l2);
    return _mm_fmadd_ps(_mm_set1_ps(r.correctionScale()), _mm_add_ps(tripleLow(e.at01), _mm_add_ps(tripleHigh(e.at01), e.at1)), n);
}

// The kernel with cubicBlendScalar's correction as it writes it, with its divisions: t_k =
// x_{k+1} / (x_k + x_{k+1}) and 1 / sum of a_j^2. For the points the scaled form leaves (near the
// corners), the faces on the clamping path, whose rule needs the blend at its own scale, and the
// faces without a correction (the cubic part alone). Out of line, and called last, so that the
// fast path needs no stack frame.
[[gnu::noinline, gnu::cold]] BSNORMAL_TARGET glm::vec3 dividedCubicAvx2(const CubicFace& r, const FieldStorage& s, std::uint32_t face,
                                                                       glm::vec2 uv) noexcept {
    const __m128 x = cornerWeightsAvx2(uv);
    const __m128 next = _mm_permute_ps(x, _MM_SHUFFLE(3, 0, 2, 1));
    const __m128 n = cubicPartAvx2(r, s, x, next, uv);
    return finishCubicAvx2(r.corrected() ? dividedCorrectionAvx2(r, n, x, next) : n, r.clamped(), s, face);
}

// Cubic with AVX2 + FMA: cubicBlendScalar's arithmetic with the three corners, edges and
// correction terms in the lanes of one register each, so that the weights take a few vector
// operations instead of scalar loops. The two sums over each edge's controls (near, far) and two
// of the three over the correction's values (t = 0, 1/2) run in lanes 0-2 and 3-5 of one 256-bit
// register: the same operations per lane as one 128-bit register each, in half the instructions.
//
// The correction without divisions (docs/method.md, "Evaluation"): with s_k = x_k + x_{k+1}, the
// Lagrange weights at t_k are x_k (x_k - x_{k+1}) / s_k^2, 4 x_k x_{k+1} / s_k^2 and
// x_{k+1} (x_{k+1} - x_k) / s_k^2, so the blend times M = (sum of a_j^2) s_0^2 s_1^2 s_2^2 is
// M N + sum_k a_k^2 lambda_k s_{k+1}^2 s_{k+2}^2 (those three terms' numerators), the same
// direction, which the normalization keeps and the scale it drops. The divisions sat on a long
// dependency chain (about a tenth of the time per coherent hit here).
BSNORMAL_TARGET inline glm::vec3 cubicAvx2(const CubicFace& r, const FieldStorage& s, std::uint32_t face,
                                           glm::vec2 uv) noexcept {
    // x = (a, b, c, 0); edge k runs from corner k to `next` (k + 1), `previous` is corner k + 2.
    const __m128 x = cornerWeightsAvx2(uv);
    const __m128 next = _mm_permute_ps(x, _MM_SHUFFLE(3, 0, 2, 1));
    const __m128 previous = _mm_permute_ps(x, _MM_SHUFFLE(3, 1, 0, 2));
    const __m128 products = _mm_mul_ps(x, next);
    const __m128 a2 = _mm_mul_ps(products, products);  // lane 3: 0
    // sum = (a2_0 + a2_1) + a2_2 and M = sum (s2_0 (s2_1 s2_2)) in lane 0, as cubicPairAvx2 has them.
    const __m128 sum = _mm_add_ps(_mm_add_ps(a2, broadcastAvx2<1>(a2)), broadcastAvx2<2>(a2));
    const __m128 along = _mm_add_ps(x, next);
    const __m128 s2 = _mm_mul_ps(along, along);
    const __m128 others = _mm_mul_ps(_mm_permute_ps(s2, _MM_SHUFFLE(3, 0, 2, 1)), _mm_permute_ps(s2, _MM_SHUFFLE(3, 1, 0, 2)));
    const __m128 scale = broadcastAvx2<0>(_mm_mul_ps(_mm_mul_ps(s2, others), sum));
    // Faces without a correction take the divided form too, which skips it.
    if (r.clamped() || !r.corrected() || !(scale[0] >= kCubicScaledLeast)) [[unlikely]]
        return dividedCubicAvx2(r, s, face, uv);
    const __m128 n = cubicPartAvx2(r, s, x, next, uv);
    // The correction's scale (a power of two) and the falloff's factor ride on lambda, off the
    // longest chain (the factor last: it waits for the centre byte).
    const __m128 lambda = _mm_mul_ps(_mm_mul_ps(previous, _mm_set1_ps(r.correctionScale())), falloffAvx2(r, previous));
    const __m128 c = _mm_mul_ps(_mm_mul_ps(a2, lambda), others);
    const __m128 difference = _mm_sub_ps(x, next);
    const __m128 l0 = _mm_mul_ps(c, _mm_mul_ps(x, difference));
    const __m128 l1 = _mm_mul_ps(c, _mm_mul_ps(_mm_set1_ps(4.0f), products));
    const __m128 l2 = _mm_mul_ps(c, _mm_mul_ps(next, _mm_sub_ps(next, x)));
    const CorrectionSums e = correctionSumsAvx2(r, l0, l1, l2);
    const __m128 scaled = _mm_add_ps(tripleSum(e.at01), _mm_add_ps(e.at1, _mm_mul_ps(scale, n)));
    return toVec3(unitAvx2(scaled));
}

BSNORMAL_TARGET glm::vec3 cubicKernelAvx2(const void* records, const FieldStorage* s, std::uint32_t face,
                                          glm::vec2 uv) noexcept {
    assert(face < s->faceCount);
    return cubicAvx2(static_cast<const CubicFace*>(records)[face], *s, face, uv);
}

// How far ahead evaluateMany prefetches the records of scattered hits.
constexpr std::size_t kPrefetchDistance = 8;

// Two records' three float normals, one hit per 128-bit half (see loadRecordNormals).
BSNORMAL_TARGET inline void loadRecordNormalsPair(const float (&a)[3][3], const float (&b)[3][3], __m256& n0,
                                                  __m256& n1, __m256& n2) {
    const float *p = &a[0][0], *q = &b[0][0];
    n0 = _mm256_set_m128(_mm_loadu_ps(q), _mm_loadu_ps(p));
    n1 = _mm256_set_m128(_mm_loadu_ps(q + 3), _mm_loadu_ps(p + 3));
    const __m256i high = _mm256_set_m128i(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 5)),
                                          _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 5)));
    n2 = _mm256_castsi256_ps(_mm256_srli_si256(high, 4));
}

BSNORMAL_TARGET inline __m256 int16x3Pair(const std::int16_t* p, const std::int16_t* q) {
    return _mm256_cvtepi32_ps(_mm256_set_m128i(_mm_cvtepi16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q))),
                                               _mm_cvtepi16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)))));
}

BSNORMAL_TARGET inline __m256 int8x3Pair(const std::int8_t* p, const std::int8_t* q) {
    return _mm256_cvtepi32_ps(_mm256_set_m128i(_mm_cvtepi8_epi32(_mm_loadu_si32(q)), _mm_cvtepi8_epi32(_mm_loadu_si32(p))));
}

// cornerWeightsAvx2 for two hits: (a, b, c, 0) per half.
BSNORMAL_TARGET inline __m256 cornerWeightsPair(glm::vec2 first, glm::vec2 second) {
    const __m256 bc = _mm256_castsi256_ps(_mm256_set_m128i(_mm_cvtsi64_si128(std::bit_cast<long long>(second)),
                                                           _mm_cvtsi64_si128(std::bit_cast<long long>(first))));
    const __m256 a = _mm256_sub_ps(_mm256_sub_ps(_mm256_set1_ps(1.0f), bc), _mm256_movehdup_ps(bc));  // lane 0
    return _mm256_blend_ps(_mm256_permute_ps(bc, _MM_SHUFFLE(3, 1, 0, 3)), a, 0x11);
}

BSNORMAL_TARGET inline void storePair(__m256 v, glm::vec3* out) {
    out[0] = toVec3(_mm256_castps256_ps128(v));
    out[1] = toVec3(_mm256_extractf128_ps(v, 1));
}

// cubicAvx2 for two hits at once, one per 128-bit half: the same operations per lane, hence the
// same bits, with the weights, the correction's coefficients and the normalization shared by two
// hits. Where the two sums of a pair stay apart they are two registers here (offsets and
// offsetsFar; e0, e1 and e2), as in the single-hit form's lanes 0-2 and 3-5. Pairs with a face on the clamping
// path or without a correction, or a hit whose correction's scale is below kCubicScaledLeast, take
// cubicAvx2 per hit.
BSNORMAL_TARGET inline bool cubicPairAvx2(const CubicFace& r, const CubicFace& q, const FieldStorage& s, glm::vec2 uv,
                                          glm::vec2 uw, glm::vec3* out) noexcept {
    if (((r.flags | q.flags) & kClampFlag) || !r.corrected() || !q.corrected()) return false;
    const __m256 x = cornerWeightsPair(uv, uw);
    const __m256 next = _mm256_permute_ps(x, _MM_SHUFFLE(3, 0, 2, 1));
    const __m256 products = _mm256_mul_ps(x, next);
    const __m256 a2 = _mm256_mul_ps(products, products);
    const __m256 sum = _mm256_add_ps(_mm256_add_ps(a2, broadcastPair<1>(a2)), broadcastPair<2>(a2));
    const __m256 along = _mm256_add_ps(x, next);
    const __m256 s2 = _mm256_mul_ps(along, along);
    const __m256 others = _mm256_mul_ps(_mm256_permute_ps(s2, _MM_SHUFFLE(3, 0, 2, 1)), _mm256_permute_ps(s2, _MM_SHUFFLE(3, 1, 0, 2)));
    const __m256 scale = broadcastPair<0>(_mm256_mul_ps(_mm256_mul_ps(s2, others), sum));
    if (_mm256_movemask_ps(_mm256_cmp_ps(scale, _mm256_set1_ps(kCubicScaledLeast), _CMP_GE_OQ)) != 0xff) return false;
    const __m256 previous = _mm256_permute_ps(x, _MM_SHUFFLE(3, 1, 0, 2));
    const float abcR = uv.x * uv.y * (1.0f - uv.x - uv.y);
    const float abcQ = uw.x * uw.y * (1.0f - uw.x - uw.y);
    constexpr float kStepPerUnit = float((kCubicAdaptiveStep - kCubicCentreStep) / kUint8Max);
    const float stepR = float(kCubicCentreStep) + float(r.centre) * kStepPerUnit;
    const float stepQ = float(kCubicCentreStep) + float(q.centre) * kStepPerUnit;
    const __m256 atCorner = _mm256_set_m128(_mm_set1_ps(abcQ * (8.0f - 18.0f * stepQ)), _mm_set1_ps(abcR * (8.0f - 18.0f * stepR)));
    const __m256 atEdge = _mm256_set_m128(_mm_set1_ps(abcQ * (9.0f * stepQ - 3.0f)), _mm_set1_ps(abcR * (9.0f * stepR - 3.0f)));
    const __m256 xx = _mm256_mul_ps(x, x);
    const __m256 products3 = _mm256_mul_ps(_mm256_set1_ps(3.0f), products);
    const __m256 near = _mm256_fmadd_ps(products3, x, atEdge);
    const __m256 far = _mm256_fmadd_ps(products3, next, atEdge);
    const __m256 farBefore = _mm256_permute_ps(far, _MM_SHUFFLE(3, 1, 0, 2));
    const __m256 corner = _mm256_add_ps(_mm256_fmadd_ps(xx, x, atCorner), _mm256_add_ps(near, farBefore));
    __m256 n0, n1, n2;
    loadRecordNormalsPair(r.normal, q.normal, n0, n1, n2);
    __m256 normals = _mm256_mul_ps(broadcastPair<0>(corner), n0);
    normals = _mm256_fmadd_ps(broadcastPair<1>(corner), n1, normals);
    normals = _mm256_fmadd_ps(broadcastPair<2>(corner), n2, normals);
    __m256 offsets = _mm256_mul_ps(broadcastPair<0>(near), int16x3Pair(r.edge[0][0], q.edge[0][0]));
    __m256 offsetsFar = _mm256_mul_ps(broadcastPair<0>(far), int16x3Pair(r.edge[0][1], q.edge[0][1]));
    offsets = _mm256_fmadd_ps(broadcastPair<1>(near), int16x3Pair(r.edge[1][0], q.edge[1][0]), offsets);
    offsetsFar = _mm256_fmadd_ps(broadcastPair<1>(far), int16x3Pair(r.edge[1][1], q.edge[1][1]), offsetsFar);
    offsets = _mm256_fmadd_ps(broadcastPair<2>(near), int16x3Pair(r.edge[2][0], q.edge[2][0]), offsets);
    offsetsFar = _mm256_fmadd_ps(broadcastPair<2>(far), int16x3Pair(r.edge[2][1], q.edge[2][1]), offsetsFar);
    const __m256 n = _mm256_fmadd_ps(_mm256_set1_ps(s.edgeScale), _mm256_add_ps(offsets, offsetsFar), normals);
    // cubicAvx2's scaled correction.
    const __m256 correctionScale = _mm256_set_m128(_mm_set1_ps(q.correctionScale()), _mm_set1_ps(r.correctionScale()));
    // falloffAvx2 per half.
    const __m256 falloff = _mm256_set_m128(_mm_set1_ps(cubicCorrectionFalloff(q.centre)), _mm_set1_ps(cubicCorrectionFalloff(r.centre)));
    const __m256 factor = _mm256_fnmadd_ps(falloff, previous, _mm256_set1_ps(1.0f));
    const __m256 lambda = _mm256_mul_ps(_mm256_mul_ps(previous, correctionScale), factor);
    const __m256 c = _mm256_mul_ps(_mm256_mul_ps(a2, lambda), others);
    const __m256 difference = _mm256_sub_ps(x, next);
    const __m256 l0 = _mm256_mul_ps(c, _mm256_mul_ps(x, difference));
    const __m256 l1 = _mm256_mul_ps(c, _mm256_mul_ps(_mm256_set1_ps(4.0f), products));
    const __m256 l2 = _mm256_mul_ps(c, _mm256_mul_ps(next, _mm256_sub_ps(next, x)));
    __m256 e0 = _mm256_mul_ps(broadcastPair<0>(l0), int16x3Pair(r.correction[0][0], q.correction[0][0]));
    __m256 e1 = _mm256_mul_ps(broadcastPair<0>(l1), int16x3Pair(r.correction[0][1], q.correction[0][1]));
    __m256 e2 = _mm256_mul_ps(broadcastPair<0>(l2), int16x3Pair(r.correction[0][2], q.correction[0][2]));
    e0 = _mm256_fmadd_ps(broadcastPair<1>(l0), int16x3Pair(r.correction[1][0], q.correction[1][0]), e0);
    e1 = _mm256_fmadd_ps(broadcastPair<1>(l1), int16x3Pair(r.correction[1][1], q.correction[1][1]), e1);
    e2 = _mm256_fmadd_ps(broadcastPair<1>(l2), int16x3Pair(r.correction[1][2], q.correction[1][2]), e2);
    e0 = _mm256_fmadd_ps(broadcastPair<2>(l0), int16x3Pair(r.correction[2][0], q.correction[2][0]), e0);
    e1 = _mm256_fmadd_ps(broadcastPair<2>(l1), int16x3Pair(r.correction[2][1], q.correction[2][1]), e1);
    e2 = _mm256_fmadd_ps(broadcastPair<2>(l2), int16x3Pair(r.correction[2][2], q.correction[2][2]), e2);
    const __m256 scaled = _mm256_add_ps(_mm256_add_ps(e0, e1), _mm256_add_ps(e2, _mm256_mul_ps(scale, n)));
    // unitAvx2 per half.
    const __m256 sq = _mm256_mul_ps(scaled, scaled);
    const __m256 length = broadcastPair<0>(_mm256_add_ps(_mm256_add_ps(sq, broadcastPair<1>(sq)), broadcastPair<2>(sq)));
    storePair(_mm256_div_ps(scaled, _mm256_sqrt_ps(length)), out);
    return true;
}

// The batch: two hits at a time (cubicPairAvx2), each record's two cache lines prefetched ahead
// for scattered hits (the kernel is long enough that the processor cannot run far enough ahead
// to overlap the misses by itself).
BSNORMAL_TARGET void cubicManyAvx2(const FieldStorage& s, std::span<const Hit> hits, glm::vec3* out) noexcept {
    const CubicFace* records = s.cubic.data();
    auto prefetch = [&](std::size_t j) {
        const char* ahead = reinterpret_cast<const char*>(records + hits[j].face);
        _mm_prefetch(ahead, _MM_HINT_T0);
        _mm_prefetch(ahead + 64, _MM_HINT_T0);
    };
    std::size_t i = 0;
    for (; i + 1 < hits.size(); i += 2) {
        if (i + kCubicPrefetchDistance + 1 < hits.size()) {
            prefetch(i + kCubicPrefetchDistance);
            prefetch(i + kCubicPrefetchDistance + 1);
        }
        const CubicFace& r = records[hits[i].face];
        const CubicFace& q = records[hits[i + 1].face];
        if (cubicPairAvx2(r, q, s, hits[i].barycentric, hits[i + 1].barycentric, out + i)) [[likely]]
            continue;
        out[i] = cubicAvx2(r, s, hits[i].face, hits[i].barycentric);
        out[i + 1] = cubicAvx2(q, s, hits[i + 1].face, hits[i + 1].barycentric);
    }
    if (i < hits.size()) out[i] = cubicAvx2(records[hits[i].face], s, hits[i].face, hits[i].barycentric);
}

// bsplineKernelAvx2 for two hits at once, one per 128-bit half: the same operations per lane,
// hence the same bits, in about half the instructions per hit. `anyClamped`: whether the field
// has faces on the clamping path at all (most have none, and skip the test).
template <bool anyClamped>
BSNORMAL_TARGET void bsplineManyAvx2(const FieldStorage& field, std::span<const Hit> hits, glm::vec3* out) noexcept {
    const BSplineFace* records = field.bspline.data();
    const __m256 midScale = _mm256_set1_ps(field.midScale), skewScale = _mm256_set1_ps(field.skewScale);
    std::size_t i = 0;
    for (; i + 1 < hits.size(); i += 2) {
        if (i + kPrefetchDistance + 1 < hits.size()) {
            _mm_prefetch(reinterpret_cast<const char*>(records + hits[i + kPrefetchDistance].face), _MM_HINT_T0);
            _mm_prefetch(reinterpret_cast<const char*>(records + hits[i + kPrefetchDistance + 1].face), _MM_HINT_T0);
        }
        const BSplineFace& r = records[hits[i].face];
        const BSplineFace& s = records[hits[i + 1].face];
        if (anyClamped && ((r.flags | s.flags) & kClampFlag)) [[unlikely]] {
            out[i] = bsplineKernelAvx2(records, &field, hits[i].face, hits[i].barycentric);
            out[i + 1] = bsplineKernelAvx2(records, &field, hits[i + 1].face, hits[i + 1].barycentric);
            continue;
        }
        const __m256 w = cornerWeightsPair(hits[i].barycentric, hits[i + 1].barycentric);
        const __m256 next = _mm256_permute_ps(w, _MM_SHUFFLE(3, 0, 2, 1));
        const __m256 products = _mm256_mul_ps(w, next);
        const __m256 mids = _mm256_mul_ps(products, midScale);
        const __m256 skews = _mm256_mul_ps(_mm256_mul_ps(products, _mm256_sub_ps(next, w)), skewScale);
        __m256 n0, n1, n2;
        loadRecordNormalsPair(r.normal, s.normal, n0, n1, n2);
        __m256 phong = _mm256_mul_ps(broadcastPair<0>(w), n0);
        __m256 quadratic = _mm256_mul_ps(broadcastPair<0>(mids), int16x3Pair(r.mid[0], s.mid[0]));
        __m256 cubic = _mm256_mul_ps(broadcastPair<0>(skews), int8x3Pair(r.skew[0], s.skew[0]));
        phong = _mm256_fmadd_ps(broadcastPair<1>(w), n1, phong);
        quadratic = _mm256_fmadd_ps(broadcastPair<1>(mids), int16x3Pair(r.mid[1], s.mid[1]), quadratic);
        cubic = _mm256_fmadd_ps(broadcastPair<1>(skews), int8x3Pair(r.skew[1], s.skew[1]), cubic);
        phong = _mm256_fmadd_ps(broadcastPair<2>(w), n2, phong);
        quadratic = _mm256_fmadd_ps(broadcastPair<2>(mids), int16x3Pair(r.mid[2], s.mid[2]), quadratic);
        cubic = _mm256_fmadd_ps(broadcastPair<2>(skews), int8x3Pair(r.skew[2], s.skew[2]), cubic);
        const __m256 n = _mm256_add_ps(phong, _mm256_add_ps(quadratic, cubic));
        storePair(_mm256_div_ps(n, _mm256_sqrt_ps(_mm256_dp_ps(n, n, 0x7f))), out + i);
    }
    if (i < hits.size()) out[i] = bsplineKernelAvx2(records, &field, hits[i].face, hits[i].barycentric);
}

BSNORMAL_TARGET void pnManyAvx2(const FieldStorage& s, std::span<const Hit> hits, glm::vec3* out) noexcept {
    const PNFace* records = s.pn.data();
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (i + kPrefetchDistance < hits.size())
            _mm_prefetch(reinterpret_cast<const char*>(records + hits[i + kPrefetchDistance].face), _MM_HINT_T0);
        out[i] = pnKernelAvx2(records, &s, hits[i].face, hits[i].barycentric);
    }
}

BSNORMAL_TARGET void phongManyAvx2(const FieldStorage& s, std::span<const Hit> hits, glm::vec3* out) noexcept {
    const PhongFace* records = s.phong.data();
    const glm::vec4* normals = s.vertexNormals.data();  // loaded once, not per hit
    for (std::size_t i = 0; i < hits.size(); ++i)
        out[i] = phongAvx2(records[hits[i].face], normals, s, hits[i].face, hits[i].barycentric);
}

bool hasAvx2() noexcept {
    static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return has;
}
#endif

}  // namespace

InstructionSet bestInstructionSet() noexcept {
#if BSNORMAL_AVX2
    if (hasAvx2()) return InstructionSet::Avx2;
#endif
#if BSNORMAL_SSE2
    return InstructionSet::Sse2;
#else
    return InstructionSet::Scalar;
#endif
}

Kernel selectKernel(const FieldStorage* storage, InstructionSet isa) noexcept {
    if (!storage) return &emptyKernel;
    const Method method = storage->method;
    if (method == Method::Flat) return &flatKernel;
#if BSNORMAL_AVX2
    if (method == Method::Cubic) return isa == InstructionSet::Avx2 ? &cubicKernelAvx2 : cubicKernel;
    if (isa == InstructionSet::Avx2)
        return method == Method::Phong ? &phongKernelAvx2 : method == Method::PN ? &pnKernelAvx2 : &bsplineKernelAvx2;
#else
    if (method == Method::Cubic) return cubicKernel;
#endif
    if (isa == InstructionSet::Scalar)
        return method == Method::Phong ? phongKernelScalar : method == Method::PN ? pnKernelScalar : bsplineKernelScalar;
    return method == Method::Phong ? phongKernel : method == Method::PN ? pnKernel : bsplineKernel;
}

void evaluateMany(const FieldStorage& s, std::span<const Hit> hits, std::span<glm::vec3> normals,
                  InstructionSet isa) noexcept {
    assert(hits.size() == normals.size());
#if BSNORMAL_AVX2
    if (isa == InstructionSet::Avx2) {
        if (s.method == Method::BSpline)
            return s.clampedFaces.empty() ? bsplineManyAvx2<false>(s, hits, normals.data())
                                          : bsplineManyAvx2<true>(s, hits, normals.data());
        if (s.method == Method::PN) return pnManyAvx2(s, hits, normals.data());
        if (s.method == Method::Phong) return phongManyAvx2(s, hits, normals.data());
        if (s.method == Method::Cubic) return cubicManyAvx2(s, hits, normals.data());
    }
#endif
    if (s.method == Method::Cubic) {
        // The two-line records are prefetched ahead for scattered hits (the kernel is long enough
        // that the processor cannot run far enough ahead to overlap the misses by itself).
        const Kernel kernel = selectKernel(&s, isa);
        const CubicFace* records = s.cubic.data();
        for (std::size_t i = 0; i < hits.size(); ++i) {
#if defined(__GNUC__) || defined(__clang__)
            if (i + kCubicPrefetchDistance < hits.size()) {
                const char* ahead = reinterpret_cast<const char*>(records + hits[i + kCubicPrefetchDistance].face);
                __builtin_prefetch(ahead);
                __builtin_prefetch(ahead + 64);
            }
#endif
            normals[i] = kernel(records, &s, hits[i].face, hits[i].barycentric);
        }
        return;
    }
    // The per-hit kernels, called through one pointer chosen here.
    const Kernel kernel = selectKernel(&s, isa);
    const void* records = s.records();
    for (std::size_t i = 0; i < hits.size(); ++i) normals[i] = kernel(records, &s, hits[i].face, hits[i].barycentric);
}

const char* toString(InstructionSet isa) noexcept {
    switch (isa) {
    case InstructionSet::Avx2: return "avx2+fma";
    case InstructionSet::Sse2: return "sse2";
    case InstructionSet::Scalar: return "scalar";
    }
    return "?";
}

}  // namespace bsnormal::detail
