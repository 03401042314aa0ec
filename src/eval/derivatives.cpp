// The derivatives of each method's normal with respect to (u, v): the blends of eval/blend.hpp
// written once more over "jets" (a value with its d/du and d/dv), so that the product, quotient
// and chain rules are applied mechanically, term by term, instead of by a separate hand-derived
// formula per method that could drift from the blend (docs/method.md, section 11, gives them).
// Scalar code for every instruction set: the normal itself comes from the field's kernel.

#include "eval/derivatives.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include <cassert>
#include <cmath>

namespace bsnormal::detail {
namespace {

// A scalar and its derivatives d/du, d/dv.
struct Jet {
    float v, du, dv;
};

Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.du + b.du, a.dv + b.dv}; }
Jet operator-(Jet a, Jet b) { return {a.v - b.v, a.du - b.du, a.dv - b.dv}; }
Jet operator*(Jet a, Jet b) { return {a.v * b.v, a.du * b.v + a.v * b.du, a.dv * b.v + a.v * b.dv}; }
Jet operator*(float k, Jet a) { return {k * a.v, k * a.du, k * a.dv}; }
Jet operator/(Jet a, Jet b) {
    const float q = a.v / b.v;
    return {q, (a.du - q * b.du) / b.v, (a.dv - q * b.dv) / b.v};
}
Jet constant(float x) { return {x, 0.0f, 0.0f}; }

// A vector and its derivatives.
struct VecJet {
    glm::vec3 v{0.0f}, du{0.0f}, dv{0.0f};

    void add(Jet w, const glm::vec3& x) {  // += w x, x constant
        v += w.v * x;
        du += w.du * x;
        dv += w.dv * x;
    }
    void add(float k, const VecJet& x) {
        v += k * x.v;
        du += k * x.du;
        dv += k * x.dv;
    }
};

glm::vec3 int16Vector(const std::int16_t* p) { return {float(p[0]), float(p[1]), float(p[2])}; }
glm::vec3 int8Vector(const std::int8_t* p) { return {float(p[0]), float(p[1]), float(p[2])}; }

struct CornerJets {
    Jet x[3];
};

// (a, b, c) = (1 - u - v, u, v) with their derivatives; a's value as weightsOf computes it.
CornerJets cornerJets(glm::vec2 uv) { return {{{1.0f - uv.x - uv.y, -1.0f, -1.0f}, {uv.x, 1.0f, 0.0f}, {uv.y, 0.0f, 1.0f}}}; }

int nextCorner(int k) { return k == 2 ? 0 : k + 1; }

VecJet phongBlend(const PhongFace& r, const glm::vec4* normals, const CornerJets& w) {
    VecJet m;
    for (int k = 0; k < 3; ++k) m.add(w.x[k], glm::vec3(normals[r.index(k)]));
    return m;
}

// pnBlendScalar: sum_k w_k^2 n_k + 2 sum_k w_k w_{k+1} mid_k.
VecJet pnBlend(const PNFace& r, const CornerJets& w) {
    constexpr float unit = 1.0f / kInt16Max;
    VecJet m;
    for (int k = 0; k < 3; ++k) {
        m.add(w.x[k] * w.x[k], r.vertexNormal(k));
        m.add(2.0f * (w.x[k] * w.x[nextCorner(k)]), unit * int16Vector(r.mid[k]));
    }
    return m;
}

// bsplineBlendScalar: Phong plus, per edge k, ls le (mid_k + (le - ls) skew_k) in the record's units.
VecJet bsplineBlend(const BSplineFace& r, float midScale, float skewScale, const CornerJets& w) {
    VecJet m;
    for (int k = 0; k < 3; ++k) {
        const Jet ls = w.x[k], le = w.x[nextCorner(k)], product = ls * le;
        m.add(w.x[k], r.vertexNormal(k));
        m.add(midScale * product, int16Vector(r.mid[k]));
        m.add(skewScale * (product * (le - ls)), int8Vector(r.skew[k]));
    }
    return m;
}

// cubicBlendScalar, step by step.
VecJet cubicBlend(const CubicFace& r, float edgeScale, const CornerJets& w) {
    const Jet* x = w.x;
    const Jet abc = x[0] * x[1] * x[2];
    const float s = (1.0f - float(r.centre) / kUint8Max) * float(kCubicCentreStep) +
                    float(r.centre) / kUint8Max * float(kCubicAdaptiveStep);
    const Jet atCorner = (8.0f - 18.0f * s) * abc, atEdge = (9.0f * s - 3.0f) * abc;
    Jet corner[3];
    for (int k = 0; k < 3; ++k) corner[k] = x[k] * x[k] * x[k] + atCorner;
    VecJet n, offsets;
    for (int k = 0; k < 3; ++k) {
        const int l = nextCorner(k);
        const Jet near = 3.0f * (x[k] * x[k] * x[l]) + atEdge, far = 3.0f * (x[k] * x[l] * x[l]) + atEdge;
        corner[k] = corner[k] + near;
        corner[l] = corner[l] + far;
        offsets.add(near, int16Vector(r.edge[k][0]));
        offsets.add(far, int16Vector(r.edge[k][1]));
    }
    for (int k = 0; k < 3; ++k) n.add(corner[k], r.vertexNormal(k));
    n.add(edgeScale, offsets);
    if (!r.corrected()) return n;
    // E = sum_k omega_k lambda_k V_k(t_k), as in cubicBlendScalar (same branches: zero weight on
    // the edge where a_k = 0, whose derivative 2 a_k da_k is zero too; nothing at the corners).
    Jet a2[3], sum = constant(0.0f);
    for (int k = 0; k < 3; ++k) {
        const Jet a = x[k] * x[nextCorner(k)];
        a2[k] = a * a;
        sum = sum + a2[k];
    }
    if (!(sum.v > 0.0f)) return n;
    const float falloff = cubicCorrectionFalloff(r.centre);
    VecJet e;
    for (int k = 0; k < 3; ++k) {
        if (a2[k].v == 0.0f) continue;
        const Jet next = x[nextCorner(k)], along = x[k] + next;
        Jet t = along.v > 0.0f ? next / along : constant(0.5f);
        if (t.v < 0.0f || t.v > 1.0f) t = constant(std::clamp(t.v, 0.0f, 1.0f));  // as cubicBlendScalar
        const Jet one = constant(1.0f);
        const Jet lambda = x[k == 0 ? 2 : k - 1];
        const Jet weight = (a2[k] / sum) * (lambda * (one - falloff * lambda));
        const Jet l0 = (one - t) * (one - 2.0f * t), l1 = 4.0f * (t * (one - t)), l2 = t * (2.0f * t - one);
        const std::int16_t(&v)[3][3] = r.correction[k];
        e.add(weight * l0, int16Vector(v[0]));
        e.add(weight * l1, int16Vector(v[1]));
        e.add(weight * l2, int16Vector(v[2]));
    }
    n.add(r.correctionScale(), e);
    return n;
}

// The derivative of finish(): of finishClamped's lift on a flagged face where the blend points
// below the face (m + (1e-5 |m| - m.f) f: the derivative of the lifted function, taken on the side
// the evaluation took), then of the normalization, d(m / |m|) = (dm - n (n . dm)) / |m|, with the
// kernel's own n. Zero where finishClamped fell back to the face normal.
[[gnu::always_inline]] inline NormalDerivatives finishDerivatives(VecJet m, bool clamped, const FieldStorage& s,
                                                                std::uint32_t face, glm::vec3 n) {
    if (clamped) [[unlikely]] {
        const glm::vec3& f = s.clampNormal(face);
        const float below = glm::dot(m.v, f);
        if (below < 0.0f) {
            const float length = std::sqrt(glm::dot(m.v, m.v));  // > 0: the blend has a component along f
            const float liftU = 1e-5f * glm::dot(m.v, m.du) / length - glm::dot(m.du, f);
            const float liftV = 1e-5f * glm::dot(m.v, m.dv) / length - glm::dot(m.dv, f);
            m.v += (1e-5f * length - below) * f;
            m.du += liftU * f;
            m.dv += liftV * f;
        }
        if (!(glm::dot(m.v, m.v) > 1e-24f)) return {n, glm::vec3(0.0f), glm::vec3(0.0f)};
    }
    const float inverseLength = 1.0f / std::sqrt(glm::dot(m.v, m.v));
    return {n, (m.du - glm::dot(n, m.du) * n) * inverseLength, (m.dv - glm::dot(n, m.dv) * n) * inverseLength};
}

}  // namespace

NormalDerivatives normalDerivatives(const FieldStorage& s, std::uint32_t face, glm::vec2 uv, glm::vec3 normal) noexcept {
    assert(face < s.faceCount);
    const CornerJets w = cornerJets(uv);
    switch (s.method) {
    case Method::Phong: {
        const PhongFace& r = s.phong[face];
        return finishDerivatives(phongBlend(r, s.vertexNormals.data(), w), r.clamped(), s, face, normal);
    }
    case Method::PN: {
        const PNFace& r = s.pn[face];
        return finishDerivatives(pnBlend(r, w), r.clamped(), s, face, normal);
    }
    case Method::BSpline: {
        const BSplineFace& r = s.bspline[face];
        return finishDerivatives(bsplineBlend(r, s.midScale, s.skewScale, w), r.clamped(), s, face, normal);
    }
    case Method::Cubic: {
        const CubicFace& r = s.cubic[face];
        return finishDerivatives(cubicBlend(r, s.edgeScale, w), r.clamped(), s, face, normal);
    }
    case Method::Flat: break;
    }
    return {normal, glm::vec3(0.0f), glm::vec3(0.0f)};  // Flat: one normal per face
}

}  // namespace bsnormal::detail
