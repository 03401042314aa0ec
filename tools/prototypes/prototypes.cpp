#include "prototypes.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

namespace bsnormal::prototypes {

std::vector<Variant> standardVariants() {
    std::vector<Variant> v;
    v.push_back({"pn", Base::PN, Correction::None, {}});
    v.push_back({"pn-g", Base::PN, Correction::Average, {}});
    v.push_back({"pn-gj", Base::PN, Correction::Jacobian, {}});
    v.push_back({"hpnj", Base::Hermite, Correction::None, {}});
    v.push_back({"hpnj-g", Base::Hermite, Correction::Average, {}});
    // The fold / thin-part experiments (docs/prototypes.md, 5), all on HermitePNJ-G.
    FitOptions robust;
    robust.robustCos = 0.5;  // edges with a face more than 60 degrees from n_i fade out
    v.push_back({"hpnj-g-robust60", Base::Hermite, Correction::Average, robust});
    FitOptions above;
    above.robustCos = 0.0;  // edges whose faces are both above the fan plane
    v.push_back({"hpnj-g-above", Base::Hermite, Correction::Average, above});
    for (double r : {0.5, 0.25, 0.1}) {
        FitOptions blend;
        blend.blendResidual = r;
        v.push_back({"hpnj-g-blend" + std::to_string(int(std::lround(r * 100))), Base::Hermite, Correction::Average, blend});
    }
    v.push_back({"hpnj-gj", Base::Hermite, Correction::Jacobian, {}});
    FitOptions half;
    half.constantAlpha = 0.5;
    v.push_back({"hpnj-g-half", Base::Hermite, Correction::Average, half});
    for (double a : {0.3, 0.7}) {
        FitOptions fixed;
        fixed.constantAlpha = a;
        v.push_back({"hpnj-g-a" + std::to_string(int(std::lround(a * 100))), Base::Hermite, Correction::Average, fixed});
    }
    FitOptions symHalf;
    symHalf.symmetric = true;
    symHalf.constantAlpha = 0.5;
    v.push_back({"hpnj-g-sym-half", Base::Hermite, Correction::Average, symHalf});
    for (double a : {0.35, 0.65}) {
        FitOptions symFixed = symHalf;
        symFixed.constantAlpha = a;
        v.push_back({"hpnj-g-sym-a" + std::to_string(int(std::lround(a * 100))), Base::Hermite, Correction::Average, symFixed});
    }
    v.push_back({"hpnj-half", Base::Hermite, Correction::None, half});
    v.push_back({"hpnj-gj-half", Base::Hermite, Correction::Jacobian, half});
    for (bool byNormals : {false, true}) {
        FitOptions guard = symHalf;
        guard.foldDegrees[0] = byNormals ? 30.0 : 20.0;
        guard.foldDegrees[1] = byNormals ? 60.0 : 45.0;
        guard.foldByNormals = byNormals;
        v.push_back({byNormals ? "hpnj-g-sym-half-foldn" : "hpnj-g-sym-half-foldd", Base::Hermite, Correction::Average, guard});
    }
    {
        FitOptions guard = symHalf;
        guard.foldDegrees[0] = 30.0;
        guard.foldDegrees[1] = 60.0;
        guard.foldByNormals = true;
        guard.foldGuardsCorrection = false;
        v.push_back({"hpnj-g-sym-half-foldn-blend", Base::Hermite, Correction::Average, guard});
        guard.foldGuardsCorrection = true;
        guard.foldGuardsBlend = false;
        v.push_back({"hpnj-g-sym-half-foldn-corr", Base::Hermite, Correction::Average, guard});
        guard.foldGuardsBlend = true;
        guard.foldDegrees[0] = 45.0;
        guard.foldDegrees[1] = 90.0;
        v.push_back({"hpnj-g-sym-half-foldn90", Base::Hermite, Correction::Average, guard});
    }
    for (double p : {2.0, 8.0, 32.0}) {
        FitOptions weighted = symHalf;
        weighted.reliabilityPower = p;
        v.push_back({"hpnj-g-sym-half-rel" + std::to_string(int(p)), Base::Hermite, Correction::Average, weighted});
    }
    for (double step : {0.25, 0.75, 1.0}) {
        FitOptions centre = symHalf;
        centre.centreStep = step;
        v.push_back({"hpnj-g-sym-half-c" + std::to_string(int(std::lround(step * 100))), Base::Hermite, Correction::Average, centre});
    }
    for (double lo : {0.25, 0.0}) {
        FitOptions adaptive = symHalf;
        adaptive.adaptiveStep = lo;
        v.push_back({"hpnj-g-sym-half-cadapt" + std::to_string(int(std::lround(lo * 100))), Base::Hermite, Correction::Average, adaptive});
    }
    {
        FitOptions adaptive = symHalf;
        adaptive.adaptiveStep = 0.25;
        adaptive.foldDegrees[0] = 45.0;
        adaptive.foldDegrees[1] = 90.0;
        adaptive.foldByNormals = true;
        v.push_back({"hpnj-g-sym-half-cadapt25-foldn90", Base::Hermite, Correction::Average, adaptive});
        FitOptions more = symHalf;
        more.adaptiveStep = 0.25;
        more.constantAlpha = 0.65;
        v.push_back({"hpnj-g-sym-a65-cadapt25", Base::Hermite, Correction::Average, more});
    }
    {
        FitOptions adaptive = symHalf;
        adaptive.adaptiveStep = 0.25;
        adaptive.spreadDegrees[0] = 10.0;
        adaptive.spreadDegrees[1] = 25.0;
        v.push_back({"hpnj-g-sym-half-cadapt25n", Base::Hermite, Correction::Average, adaptive});
    }
    FitOptions vblend;
    vblend.blendResidual = 0.5;
    vblend.blendPerVertex = true;
    v.push_back({"hpnj-g-vblend50", Base::Hermite, Correction::Average, vblend});
    FitOptions sym;
    sym.symmetric = true;
    v.push_back({"hpnj-g-sym", Base::Hermite, Correction::Average, sym});
    FitOptions symBlend = sym;
    symBlend.blendResidual = 0.5;
    v.push_back({"hpnj-g-sym-blend50", Base::Hermite, Correction::Average, symBlend});
    FitOptions both;
    both.robustCos = 0.5;
    both.blendResidual = 0.25;
    v.push_back({"hpnj-g-robust60-blend25", Base::Hermite, Correction::Average, both});
    return v;
}

int cubicIndex(int i, int j, int k) {
    // (3,0,0) (0,3,0) (0,0,3) (2,1,0) (1,2,0) (0,2,1) (0,1,2) (1,0,2) (2,0,1) (1,1,1)
    static constexpr int table[4][4] = {{2, 6, 5, 1}, {7, 9, 4, -1}, {8, 3, -1, -1}, {0, -1, -1, -1}};
    (void)k;
    return table[i][j];
}

namespace {

// PN's mid-edge normal (Vlachos et al. 2001): the average normal reflected in the plane
// perpendicular to the chord, normalized; the plain average, then n_i, when that vanishes.
glm::dvec3 midEdgeNormal(const glm::dvec3& pi, const glm::dvec3& ni, const glm::dvec3& pj, const glm::dvec3& nj) {
    const glm::dvec3 chord = pj - pi, sum = ni + nj;
    const double c2 = glm::dot(chord, chord);
    const glm::dvec3 reflected = c2 > 0.0 ? sum - (2.0 * glm::dot(chord, sum) / c2) * chord : sum;
    for (const glm::dvec3& candidate : {reflected, sum}) {
        const double l = glm::length(candidate);
        if (l > 1e-12) return candidate / l;
    }
    return ni;
}

struct Monomial {
    int e[3];
};
constexpr Monomial kCubic[10] = {{{3, 0, 0}}, {{0, 3, 0}}, {{0, 0, 3}}, {{2, 1, 0}}, {{1, 2, 0}},
                                 {{0, 2, 1}}, {{0, 1, 2}}, {{1, 0, 2}}, {{2, 0, 1}}, {{1, 1, 1}}};

double power(double x, int n) {
    double r = 1.0;
    for (int i = 0; i < n; ++i) r *= x;
    return r;
}

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

// Bernstein value of exponents e (degree e0+e1+e2) at weights w.
double bernstein(const int e[3], const double w[3]) {
    const int n = e[0] + e[1] + e[2];
    return factorial(n) / (factorial(e[0]) * factorial(e[1]) * factorial(e[2])) * power(w[0], e[0]) * power(w[1], e[1]) *
           power(w[2], e[2]);
}

glm::dvec3 cubicValue(const std::array<glm::dvec3, 10>& c, const double w[3]) {
    glm::dvec3 n(0.0);
    for (int i = 0; i < 10; ++i) n += bernstein(kCubic[i].e, w) * c[i];
    return n;
}

// Partial derivative of the cubic in weight a (the 3-variable polynomial): 3 sum_|b|=2 B_b c_{b+e_a}.
glm::dvec3 cubicPartial(const std::array<glm::dvec3, 10>& c, const double w[3], int a) {
    glm::dvec3 d(0.0);
    for (int i = 0; i < 10; ++i) {
        if (kCubic[i].e[a] == 0) continue;
        int b[3] = {kCubic[i].e[0], kCubic[i].e[1], kCubic[i].e[2]};
        --b[a];
        d += 3.0 * bernstein(b, w) * c[i];
    }
    return d;
}

// Derivative of the face's cubic in the in-plane direction u (a 3D vector in the face plane).
glm::dvec3 directional(const PrototypeField::Face& f, const double w[3], const glm::dvec3& u) {
    const double twiceArea = glm::length(glm::cross(f.p[1] - f.p[0], f.p[2] - f.p[0]));
    glm::dvec3 d(0.0);
    for (int a = 0; a < 3; ++a) {
        const glm::dvec3 gradient = glm::cross(f.normal, f.p[(a + 2) % 3] - f.p[(a + 1) % 3]) / twiceArea;
        d += glm::dot(gradient, u) * cubicPartial(f.c, w, a);
    }
    return d;
}

glm::dvec3 quadraticAlong(const glm::dvec3 v[3], double t) {
    return v[0] * ((1.0 - t) * (1.0 - 2.0 * t)) + v[1] * (4.0 * t * (1.0 - t)) + v[2] * (t * (2.0 * t - 1.0));
}

glm::dvec3 cross3(const PrototypeField::Face& f) { return glm::cross(f.p[1] - f.p[0], f.p[2] - f.p[0]); }

struct Row {
    glm::dvec3 e, d;  // edge vector from the vertex, PN's derivative 2 (m - n_i) along it
    double weight;
    int group;
};

}  // namespace

PrototypeField::PrototypeField(const Mesh& mesh, const NormalField& corners, const Variant& variant) {
    const std::size_t faceCount = mesh.triangles.size();
    faces_.resize(faceCount);
    for (std::uint32_t f = 0; f < faceCount; ++f) {
        Face& F = faces_[f];
        for (int k = 0; k < 3; ++k) {
            F.p[k] = glm::dvec3(mesh.positions[mesh.triangles[f][k]]);
            F.n[k] = glm::dvec3(corners.vertexNormal(f, k));
        }
        const glm::dvec3 cr = glm::cross(F.p[1] - F.p[0], F.p[2] - F.p[0]);
        const double l = glm::length(cr);
        F.normal = l > 0.0 ? cr / l : glm::normalize(F.n[0] + F.n[1] + F.n[2]);
    }

    // Undirected edges (vertex pair) -> the (face, edge) sides that use them.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::uint32_t, int>>> sides;
    for (std::uint32_t f = 0; f < faceCount; ++f)
        for (int k = 0; k < 3; ++k) {
            std::uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
            sides[{std::min(a, b), std::max(a, b)}].emplace_back(f, k);
        }
    // The other side of face f's edge k when the edge has exactly two faces, wound consistently:
    // (g, k') with g's corner k' at f's corner k + 1.
    auto across = [&](std::uint32_t f, int k) -> std::pair<std::int64_t, int> {
        const std::uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
        const auto& s = sides[{std::min(a, b), std::max(a, b)}];
        if (s.size() != 2) return {-1, 0};
        const auto [g, kg] = s[0].first == f && s[0].second == k ? s[1] : s[0];
        if (mesh.triangles[g][kg] != b || mesh.triangles[g][(kg + 1) % 3] != a) return {-1, 0};
        return {std::int64_t(g), kg};
    };
    // Joined: both faces give the same vertex normal at both ends (the library's C0 edges).
    auto joinedAcross = [&](std::uint32_t f, int k) -> std::pair<std::int64_t, int> {
        const auto [g, kg] = across(f, k);
        if (g < 0) return {-1, 0};
        const Face &F = faces_[f], &G = faces_[std::size_t(g)];
        if (F.n[k] != G.n[(kg + 1) % 3] || F.n[(k + 1) % 3] != G.n[kg]) return {-1, 0};
        return {g, kg};
    };

    // The fold guard's factor of face f's edge k: 1 (no fold) to 0 (a fold: PN's own edge).
    auto keep = [&](std::uint32_t f, int k) {
        const FitOptions& o = variant.fit;
        if (o.foldDegrees[1] <= 0.0) return 1.0;
        const auto [g, kg] = across(f, k);
        const Face& F = faces_[f];
        auto angle = [](const glm::dvec3& a, const glm::dvec3& b) {
            return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / 3.14159265358979323846;
        };
        double fold = 0.0;
        if (!o.foldByNormals) {
            fold = g < 0 ? 0.0 : angle(F.normal, faces_[std::size_t(g)].normal);
        } else {
            for (int end : {k, (k + 1) % 3}) fold = std::max(fold, angle(F.n[end], F.normal));
            if (g >= 0) {
                const Face& G = faces_[std::size_t(g)];
                for (int end : {kg, (kg + 1) % 3}) fold = std::max(fold, angle(G.n[end], G.normal));
            }
        }
        return std::clamp((o.foldDegrees[1] - fold) / (o.foldDegrees[1] - o.foldDegrees[0]), 0.0, 1.0);
    };

    // Corner groups: one vertex with one normal (a vertex split at a crease or seam has several).
    std::vector<int> group(3 * faceCount);
    std::vector<glm::dvec3> groupNormal;
    {
        std::map<std::tuple<std::uint32_t, double, double, double>, int> ids;
        for (std::uint32_t f = 0; f < faceCount; ++f)
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3& n = faces_[f].n[k];
                const auto key = std::make_tuple(mesh.triangles[f][k], n.x, n.y, n.z);
                auto it = ids.find(key);
                if (it == ids.end()) {
                    it = ids.emplace(key, int(groupNormal.size())).first;
                    groupNormal.push_back(n);
                }
                group[3 * f + k] = it->second;
            }
    }

    // The Jacobian fit: J_i e ~ 2 (m_ij - n_i) over the group's one-ring, weights 1 / |e|^2 (each
    // face contributes both its edges at the corner, half each), plus normalWeight (J n_i ~ 0).
    const bool needJ = variant.base == Base::Hermite || variant.correction == Correction::Jacobian;
    std::vector<glm::dmat3> jacobian(groupNormal.size(), glm::dmat3(0.0));
    std::vector<Row> rows;
    std::vector<std::size_t> rowOf(6 * faceCount);
    std::vector<double> groupResidual;  // (face, corner, 0: edge to k+1, 1: edge to k+2)
    if (needJ) {
        const FitOptions& o = variant.fit;
        auto s = [&](double c) {
            if (o.robustCos <= -1.0) return 1.0;
            const double x = std::clamp((c - o.robustCos) / (1.0 - o.robustCos), 0.0, 1.0);
            return x * x;
        };
        for (std::uint32_t f = 0; f < faceCount; ++f) {
            const Face& F = faces_[f];
            for (int k = 0; k < 3; ++k)
                for (int side = 0; side < 2; ++side) {
                    const int j = (k + 1 + side) % 3;
                    const int edge = side == 0 ? k : (k + 2) % 3;  // face edge joining corners k and j
                    const glm::dvec3 e = F.p[j] - F.p[k];
                    const glm::dvec3 d = 2.0 * (midEdgeNormal(F.p[k], F.n[k], F.p[j], F.n[j]) - F.n[k]);
                    double weight = 0.5 / glm::dot(e, e);
                    weight *= s(glm::dot(F.normal, F.n[k]));
                    const auto [g, kg] = across(f, edge);
                    if (g >= 0) weight *= s(glm::dot(faces_[std::size_t(g)].normal, F.n[k]));
                    rowOf[6 * f + 2 * k + side] = rows.size();
                    rows.push_back({e, d, weight, group[3 * f + k]});
                }
        }
        std::vector<glm::dmat3> A(groupNormal.size(), glm::dmat3(0.0)), B(groupNormal.size(), glm::dmat3(0.0));
        std::vector<double> total(groupNormal.size(), 0.0);
        // Symmetric fit: a tangent frame per group, unknowns (a, b, c) of S = [a b; b c].
        std::vector<glm::dvec3> t1(groupNormal.size()), t2(groupNormal.size());
        for (std::size_t g = 0; g < groupNormal.size(); ++g) {
            const glm::dvec3& n = groupNormal[g];
            const glm::dvec3 helper = std::abs(n.x) < 0.6 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            t1[g] = glm::normalize(glm::cross(n, helper));
            t2[g] = glm::cross(n, t1[g]);
        }
        for (const Row& r : rows) {
            total[r.group] += r.weight * glm::dot(r.e, r.e);
            if (!variant.fit.symmetric) {
                A[r.group] += r.weight * glm::outerProduct(r.e, r.e);
                B[r.group] += r.weight * glm::outerProduct(r.d, r.e);
            } else {
                const double x1 = glm::dot(r.e, t1[r.group]), x2 = glm::dot(r.e, t2[r.group]);
                const double y1 = glm::dot(r.d, t1[r.group]), y2 = glm::dot(r.d, t2[r.group]);
                const glm::dvec3 r1(x1, x2, 0.0), r2(0.0, x1, x2);
                A[r.group] += r.weight * (glm::outerProduct(r1, r1) + glm::outerProduct(r2, r2));
                B[r.group][0] += r.weight * (y1 * r1 + y2 * r2);  // the right-hand side, in column 0
            }
        }
        for (std::size_t g = 0; g < groupNormal.size(); ++g) {
            if (!(total[g] > 1e-9)) continue;  // every edge dropped: J = 0 (the blend then falls back to PN)
            const glm::dvec3& n = groupNormal[g];
            if (!variant.fit.symmetric) {
                const glm::dmat3 M = A[g] + variant.fit.normalWeight * glm::outerProduct(n, n) + 1e-9 * glm::dmat3(1.0);
                jacobian[g] = B[g] * glm::inverse(M);
            } else {
                const glm::dvec3 abc = glm::inverse(A[g] + 1e-9 * glm::dmat3(1.0)) * B[g][0];
                jacobian[g] = abc.x * glm::outerProduct(t1[g], t1[g]) +
                              abc.y * (glm::outerProduct(t1[g], t2[g]) + glm::outerProduct(t2[g], t1[g])) +
                              abc.z * glm::outerProduct(t2[g], t2[g]);
            }
        }
        double sum = 0.0;
        std::size_t count = 0;
        std::vector<double> groupSquares(groupNormal.size(), 0.0);
        std::vector<int> groupRows(groupNormal.size(), 0);
        for (const Row& r : rows) {
            const double l = glm::length(r.d);
            if (l > 1e-12) {
                const double rho = glm::length(jacobian[r.group] * r.e - r.d) / l;
                sum += rho;
                ++count;
                groupSquares[r.group] += rho * rho;
                ++groupRows[r.group];
            }
        }
        meanResidual_ = count ? sum / double(count) : 0.0;
        groupResidual.resize(groupNormal.size());
        for (std::size_t g = 0; g < groupNormal.size(); ++g)
            groupResidual[g] = groupRows[g] ? std::sqrt(groupSquares[g] / groupRows[g]) : 0.0;
    }

    // The base: PN degree-elevated, or the Hermite controls.
    for (std::uint32_t f = 0; f < faceCount; ++f) {
        Face& F = faces_[f];
        glm::dvec3 m[3];
        for (int k = 0; k < 3; ++k) m[k] = midEdgeNormal(F.p[k], F.n[k], F.p[(k + 1) % 3], F.n[(k + 1) % 3]);
        for (int k = 0; k < 3; ++k) {
            int e[3] = {0, 0, 0};
            e[k] = 3;
            F.c[cubicIndex(e[0], e[1], e[2])] = F.n[k];
        }
        for (int k = 0; k < 3; ++k)
            for (int side = 0; side < 2; ++side) {
                // Control on edge k next to corner a (k, or k + 1), toward corner b.
                const int a = side == 0 ? k : (k + 1) % 3, b = side == 0 ? (k + 1) % 3 : k;
                glm::dvec3 control;
                if (variant.base == Base::PN) {
                    control = (F.n[a] + 2.0 * m[k]) / 3.0;
                } else {
                    const int rowSide = b == (a + 1) % 3 ? 0 : 1;
                    const Row& r = rows[rowOf[6 * f + 2 * a + rowSide]];
                    const glm::dvec3& n = F.n[a];
                    const glm::dvec3 je = jacobian[r.group] * r.e;
                    const glm::dvec3 tangent = je - glm::dot(je, n) * n;
                    double alpha = 1.0;
                    if (variant.fit.constantAlpha >= 0.0) {
                        alpha = variant.fit.constantAlpha;
                    } else if (variant.fit.blendResidual > 0.0) {
                        const double l = glm::length(r.d);
                        const double rho = variant.fit.blendPerVertex ? groupResidual[r.group]
                                           : l > 1e-12                ? glm::length(je - r.d) / l
                                                                      : 0.0;
                        const double q = rho / variant.fit.blendResidual;
                        alpha = 1.0 / (1.0 + q * q);
                    }
                    if (variant.fit.foldGuardsBlend) alpha *= keep(f, k);
                    control = n + (alpha * tangent + (1.0 - alpha) * r.d) / 3.0;
                }
                int e[3] = {0, 0, 0};
                e[a] = 2;
                e[b] = 1;
                F.c[cubicIndex(e[0], e[1], e[2])] = control;
            }
        if (variant.base == Base::PN) {
            F.c[9] = (m[0] + m[1] + m[2]) / 3.0;
        } else {
            glm::dvec3 E(0.0);
            for (int i = 3; i < 9; ++i) E += F.c[i] / 6.0;
            const glm::dvec3 V = (F.n[0] + F.n[1] + F.n[2]) / 3.0;
            F.c[9] = E + 0.5 * (E - V);
            double step = variant.fit.centreStep;
            if (variant.fit.adaptiveStep >= 0.0) {
                double spread = 0.0;
                for (int i = 0; i < 3; ++i) {
                    const glm::dvec3 &a = F.n[i], &b = F.n[(i + 1) % 3];
                    spread = std::max(spread, std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / 3.14159265358979323846);
                }
                const double x = std::clamp((spread - variant.fit.spreadDegrees[0]) /
                                                (variant.fit.spreadDegrees[1] - variant.fit.spreadDegrees[0]), 0.0, 1.0);
                step = (1.0 - x) * variant.fit.centreStep + x * variant.fit.adaptiveStep;
            }
            if (step != 0.5) {
                // The rule makes the cubic's value at the centroid E = V + (1/18) sum of the six edge
                // derivatives, half the mean first-order step from the corners (V + (1/9) sum):
                // here the centroid value is V + 2 centreStep (E - V).
                const double third[3] = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
                const glm::dvec3 target = V + 2.0 * step * (E - V);
                F.c[9] = glm::dvec3(0.0);
                const glm::dvec3 rest = cubicValue(F.c, third);
                F.c[9] = (target - rest) / (6.0 / 27.0);
            }
        }
    }

    // The correction: per joined edge, the change of cross derivative each face needs.
    if (variant.correction != Correction::None) {
        for (std::uint32_t f = 0; f < faceCount; ++f) {
            Face& F = faces_[f];
            for (int k = 0; k < 3; ++k) {
                for (auto& v : F.v[k]) v = glm::dvec3(0.0);
                const auto [g, kg] = joinedAcross(f, k);
                if (g < 0) continue;
                const Face& G = faces_[std::size_t(g)];
                const int k1 = (k + 1) % 3, kg1 = (kg + 1) % 3;
                const glm::dvec3 chord = F.p[k1] - F.p[k];
                const glm::dvec3 uf = glm::normalize(glm::cross(F.normal, chord));
                const glm::dvec3 ug = glm::normalize(glm::cross(G.normal, G.p[kg1] - G.p[kg]));
                const double height = glm::length(glm::cross(chord, F.p[(k + 2) % 3] - F.p[k])) / glm::length(chord);
                if (!(height > 0.0) || !std::isfinite(height) || glm::dot(cross3(G), cross3(G)) <= 0.0) continue;
                const double ts[3] = {0.0, 0.5, 1.0};
                for (int s = 0; s < 3; ++s) {
                    const double t = ts[s];
                    double wf[3] = {0, 0, 0}, wg[3] = {0, 0, 0};
                    wf[k] = 1.0 - t;
                    wf[k1] = t;
                    wg[kg] = t;  // g runs the edge the other way
                    wg[kg1] = 1.0 - t;
                    const glm::dvec3 df = directional(F, wf, uf);
                    glm::dvec3 delta;
                    if (variant.correction == Correction::Average) {
                        const double p = variant.fit.reliabilityPower;
                        auto reliability = [&](const Face& X) {
                            if (p <= 0.0) return 1.0;
                            double c = 1.0;
                            for (int i = 0; i < 3; ++i) c = std::min(c, glm::dot(X.n[i], X.normal));
                            return std::pow(std::max(1e-6, c), p);
                        };
                        const double rf = reliability(F), rg = reliability(G);
                        const glm::dvec3 dg = directional(G, wg, ug);
                        delta = (rf * df - rg * dg) / (rf + rg) - df;
                    } else {
                        const glm::dvec3 cross = 0.5 * (uf - ug);
                        const glm::dvec3 target = (1.0 - t) * (jacobian[group[3 * f + k]] * cross) +
                                                  t * (jacobian[group[3 * f + k1]] * cross);
                        delta = target - df;
                    }
                    F.v[k][s] = (variant.fit.foldGuardsCorrection ? keep(f, k) : 1.0) * height * delta;
                }
                F.corrected = true;
            }
        }
    }
}

glm::dvec3 PrototypeField::evaluateRaw(std::uint32_t face, glm::dvec2 b) const {
    const Face& F = faces_[face];
    const double w[3] = {1.0 - b.x - b.y, b.x, b.y};
    glm::dvec3 n = cubicValue(F.c, w);
    if (F.corrected) {
        // E = sum_k omega_k lambda_k V_k(t_k): omega_k = a_k^2 / sum a_j^2 with a_k = w_k w_{k+1},
        // lambda_k = w_{k+2}, t_k = w_{k+1} / (w_k + w_{k+1}). Zero on every edge and at the corners.
        double a2[3], sum = 0.0;
        for (int k = 0; k < 3; ++k) {
            const double a = w[k] * w[(k + 1) % 3];
            a2[k] = a * a;
            sum += a2[k];
        }
        if (sum > 0.0)
            for (int k = 0; k < 3; ++k) {
                if (a2[k] == 0.0) continue;
                const double along = w[k] + w[(k + 1) % 3];
                const double t = along > 0.0 ? w[(k + 1) % 3] / along : 0.5;
                n += (a2[k] / sum) * w[(k + 2) % 3] * quadraticAlong(F.v[k], t);
            }
    }
    return n;
}

glm::dvec3 PrototypeField::evaluate(std::uint32_t face, glm::dvec2 b) const {
    glm::dvec3 n = evaluateRaw(face, b);
    const glm::dvec3& fn = faces_[face].normal;
    // The library's hemisphere rule (docs/method.md, section 7), in double.
    const double below = glm::dot(n, fn);
    if (below < 0.0) n += (1e-5 * glm::length(n) - below) * fn;
    const double l2 = glm::dot(n, n);
    if (!(l2 > 1e-48)) return fn;
    return n / std::sqrt(l2);
}

}  // namespace bsnormal::prototypes
