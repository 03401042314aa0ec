#include "prototypes.hpp"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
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
    {
        // The library's Cubic: cadapt25 with the gated midpoint shift and kink target (docs/method.md,
        // 10), the correction's falloff and the correction on cut edges (-fall-cut; -fall: before
        // the cut edges, docs/prototypes.md, section 9; -midg: before the falloff), the kink target alone, and
        // three constructions the analytic suite's losses were measured with (docs/prototypes.md,
        // 7): the affine fit without the correction, the fit of the normals' differences, and the
        // vertex bump. Other combinations: x:... (parseVariant).
        FitOptions cubic = symHalf;
        cubic.adaptiveStep = 0.25;
        cubic.kinkTarget = 1.0;
        v.push_back({"hpnj-g-sym-half-cadapt25-kt", Base::Hermite, Correction::Average, cubic});
        cubic.kinkGate = 0.15;
        cubic.midpoint = 1.0;
        cubic.midGate = 0.2;
        cubic.gatePower = 4.0;
        v.push_back({"hpnj-g-sym-half-cadapt25-ktg-midg", Base::Hermite, Correction::Average, cubic});
        cubic.correctionFalloff = 0.75;
        v.push_back({"hpnj-g-sym-half-cadapt25-ktg-midg-fall", Base::Hermite, Correction::Average, cubic});
        cubic.correctCutEdges = true;
        v.push_back({"hpnj-g-sym-half-cadapt25-ktg-midg-fall-cut", Base::Hermite, Correction::Average, cubic});
        cubic.correctCutEdges = false;
        FitOptions affine = symHalf;
        affine.adaptiveStep = 0.25;
        affine.constantAlpha = 1.0;
        affine.affine = true;
        v.push_back({"hpnj-sym-aff-cadapt25", Base::Hermite, Correction::None, affine});
        FitOptions difference = symHalf;
        difference.adaptiveStep = 0.25;
        difference.constantAlpha = 1.0;
        difference.fitNormalDifference = true;
        difference.keepPNNormalPart = true;
        v.push_back({"hpnj-g-sym-nd-pnn-cadapt25", Base::Hermite, Correction::Average, difference});
        FitOptions bump = symHalf;
        bump.adaptiveStep = 0.25;
        bump.vertexBump = 0.5;
        v.push_back({"hpnj-g-sym-half-cadapt25-vb50", Base::Hermite, Correction::Average, bump});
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

std::optional<Variant> parseVariant(const std::string& name) {
    if (!name.starts_with("x:")) return std::nullopt;
    Variant v{name, Base::Hermite, Correction::Average, {}};
    v.fit.symmetric = true;
    v.fit.constantAlpha = 0.5;
    v.fit.adaptiveStep = 0.25;
    std::size_t at = 2;
    while (at < name.size()) {
        const std::size_t end = std::min(name.find(';', at), name.size());
        const std::string item = name.substr(at, end - at);
        at = end + 1;
        if (item.empty()) continue;
        const std::size_t eq = item.find('=');
        const std::string key = item.substr(0, eq);
        double x = 1.0;
        if (eq != std::string::npos) {
            char* stop = nullptr;
            x = std::strtod(item.c_str() + eq + 1, &stop);
            if (stop == item.c_str() + eq + 1 || *stop != '\0') return std::nullopt;
        }
        if (key == "alpha") v.fit.constantAlpha = x;
        else if (key == "kink") v.fit.kinkTarget = x;
        else if (key == "kgate") v.fit.kinkGate = x;
        else if (key == "mid") v.fit.midpoint = x;
        else if (key == "mgate") v.fit.midGate = x;
        else if (key == "open") v.fit.openAlpha = x;
        else if (key == "gpow") v.fit.gatePower = x;
        else if (key == "pnn") v.fit.keepPNNormalPart = x != 0.0;
        else if (key == "nd") v.fit.fitNormalDifference = x != 0.0;
        else if (key == "affine") v.fit.affine = x != 0.0;
        else if (key == "corr") v.fit.correctionStrength = x;
        else if (key == "corner") v.fit.cornerCorrection = x;
        else if (key == "c") v.fit.centreStep = x;
        else if (key == "cadapt") v.fit.adaptiveStep = x;
        else if (key == "bump") v.fit.vertexBump = x;
        else if (key == "radius") v.fit.bumpRadius = x;
        else if (key == "cgate") v.fit.coneGate = x;
        else if (key == "fitw") v.fit.fitWeightPower = x;
        else if (key == "wangle") v.fit.fitAngleWeights = x != 0.0;
        else if (key == "aniso") v.fit.anisotropy = x;
        else if (key == "lfall") v.fit.lambdaFalloff = x;
        else if (key == "lreach") v.fit.lambdaReach = x;
        else if (key == "fall") v.fit.correctionFalloff = x;
        else if (key == "agate") v.fit.anisoGate = x;
        else if (key == "smooth") v.fit.smoothJacobian = x;
        else if (key == "cut") v.fit.correctCutEdges = x != 0.0;
        else if (key == "cutn") v.fit.cutNormalized = x != 0.0;
        else if (key == "foldlo") v.fit.foldDegrees[0] = x;
        else if (key == "foldhi") v.fit.foldDegrees[1] = x;
        else if (key == "foldn") v.fit.foldByNormals = x != 0.0;
        else if (key == "foldc") v.fit.foldGuardsCorrection = x != 0.0;
        else if (key == "agr") v.fit.alphaGate = x;
        else if (key == "cpn") v.fit.centreTowardPN = x;
        else if (key == "xpn") v.fit.crossTowardPN = x;
        else if (key == "alo") v.fit.alphaLow = x;
        else if (key == "aamp") v.fit.anisoAmp = x;
        else if (key == "samp") v.fit.spreadAmp = x;
        else if (key == "none") v.correction = Correction::None;
        else return std::nullopt;
    }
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
// The angle between two directions, in degrees (atan2: accurate at small angles too).
double degreesApart(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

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

// The smallest PN step |d| whose relative residual counts in a group's root mean square: below,
// d is the float rounding of two equal normals (the library's kCubicSmallestStep).
constexpr double kSmallestStep = 1e-6;

struct Row {
    glm::dvec3 e, d;  // edge vector from the vertex, PN's derivative 2 (m - n_i) along it
    glm::dvec3 target;  // what the fit takes e to (d, or n_j - n_i)
    double weight;
    int group;
};

}  // namespace

PrototypeField::PrototypeField(const Mesh& mesh, const NormalField& corners, const Variant& variant, double creaseDegrees) {
    const std::size_t faceCount = mesh.triangles.size();
    lambdaFalloff_ = variant.fit.lambdaFalloff;
    lambdaReach_ = variant.fit.lambdaReach;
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
    if (variant.fit.vertexBump > 0.0) {
        // The vertex bump: the construction runs on corner normals moved by the affine fit's
        // constant term; each corner's difference returns as a bump of the distance to the vertex.
        Variant probe;
        probe.base = Base::Hermite;
        probe.fit.symmetric = true;
        probe.fit.affine = true;
        probe.fit.constantAlpha = 1.0;
        const PrototypeField pre(mesh, corners, probe, creaseDegrees);
        bump_.assign(3 * faceCount, glm::dvec3(0.0));
        bumpRadius2_.assign(3 * faceCount, 0.0);
        for (std::uint32_t f = 0; f < faceCount; ++f)
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 original = faces_[f].n[k];
                const glm::dvec3 moved = original + variant.fit.vertexBump * pre.cornerOffset_[3 * f + k];
                const double l = glm::length(moved);
                if (!(l > 1e-12)) continue;
                faces_[f].n[k] = moved / l;
                bump_[3 * f + k] = original - faces_[f].n[k];
            }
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
        double fold = 0.0;
        if (!o.foldByNormals) {
            fold = g < 0 ? 0.0 : degreesApart(F.normal, faces_[std::size_t(g)].normal);
        } else {
            for (int end : {k, (k + 1) % 3}) fold = std::max(fold, degreesApart(F.n[end], F.normal));
            if (g >= 0) {
                const Face& G = faces_[std::size_t(g)];
                for (int end : {kg, (kg + 1) % 3}) fold = std::max(fold, degreesApart(G.n[end], G.normal));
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
    if (!bump_.empty()) {
        // The bump's radius: its group's smallest height (vertex to the opposite edge's line) times
        // bumpRadius, so that a bump is zero, with zero derivative, on the faces' far edges.
        std::vector<double> smallest(groupNormal.size(), std::numeric_limits<double>::infinity());
        for (std::uint32_t f = 0; f < faceCount; ++f) {
            const Face& F = faces_[f];
            const double twice = glm::length(glm::cross(F.p[1] - F.p[0], F.p[2] - F.p[0]));
            for (int k = 0; k < 3; ++k) {
                const double base = glm::length(F.p[(k + 2) % 3] - F.p[(k + 1) % 3]);
                const double h = base > 0.0 ? twice / base : 0.0;
                double& s = smallest[std::size_t(group[3 * f + k])];
                s = std::min(s, h);
            }
        }
        for (std::size_t c = 0; c < 3 * faceCount; ++c) {
            const double r = variant.fit.bumpRadius * smallest[std::size_t(group[c])];
            bumpRadius2_[c] = std::isfinite(r) ? r * r : 0.0;
            if (!(bumpRadius2_[c] > 0.0)) bump_[c] = glm::dvec3(0.0);
        }
    }

    // The Jacobian fit: J_i e ~ 2 (m_ij - n_i) over the group's one-ring, weights 1 / |e|^2 (each
    // face contributes both its edges at the corner, half each), plus normalWeight (J n_i ~ 0).
    const bool needJ = variant.base == Base::Hermite || variant.correction == Correction::Jacobian;
    std::vector<glm::dmat3> jacobian(groupNormal.size(), glm::dmat3(0.0));
    std::vector<glm::dvec3> offset(groupNormal.size(), glm::dvec3(0.0));  // the affine fit's constant term
    std::vector<double> groupCone(groupNormal.size(), 0.0);                 // |offset| / typical |S e|
    std::vector<Row> rows;
    std::vector<std::size_t> rowOf(6 * faceCount);
    std::vector<double> groupResidual;  // (face, corner, 0: edge to k+1, 1: edge to k+2)
    std::vector<bool> openGroup(groupNormal.size(), false);  // a group with an edge not joined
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
                    const glm::dvec3 target = o.fitNormalDifference ? F.n[j] - F.n[k] : d;
                    double weight = o.fitWeightPower == 2.0 ? 0.5 / glm::dot(e, e) : 0.5 * std::pow(glm::dot(e, e), -0.5 * o.fitWeightPower);
                    if (o.fitAngleWeights) {
                        const glm::dvec3 a = F.p[(k + 1) % 3] - F.p[k], b = F.p[(k + 2) % 3] - F.p[k];
                        weight *= std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
                    }
                    weight *= s(glm::dot(F.normal, F.n[k]));
                    const auto [g, kg] = across(f, edge);
                    if (g >= 0) weight *= s(glm::dot(faces_[std::size_t(g)].normal, F.n[k]));
                    rowOf[6 * f + 2 * k + side] = rows.size();
                    rows.push_back({e, d, target, weight, group[3 * f + k]});
                    if (joinedAcross(f, edge).first < 0) openGroup[std::size_t(group[3 * f + k])] = true;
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
                B[r.group] += r.weight * glm::outerProduct(r.target, r.e);
            } else {
                const double x1 = glm::dot(r.e, t1[r.group]), x2 = glm::dot(r.e, t2[r.group]);
                const double y1 = glm::dot(r.target, t1[r.group]), y2 = glm::dot(r.target, t2[r.group]);
                const glm::dvec3 r1(x1, x2, 0.0), r2(0.0, x1, x2);
                A[r.group] += r.weight * (glm::outerProduct(r1, r1) + glm::outerProduct(r2, r2));
                B[r.group][0] += r.weight * (y1 * r1 + y2 * r2);  // the right-hand side, in column 0
            }
        }
        if (variant.fit.affine) {
            // The affine symmetric fit: unknowns (a, b, c, p, q), d ~ S e + p t1 + q t2.
            using M5 = std::array<std::array<double, 6>, 5>;  // the normal equations, right-hand side in column 5
            std::vector<M5> N(groupNormal.size(), M5{});
            std::vector<double> plain(groupNormal.size(), 0.0);
            for (const Row& r : rows) {
                const int g = r.group;
                const double x1 = glm::dot(r.e, t1[g]), x2 = glm::dot(r.e, t2[g]);
                const double y1 = glm::dot(r.target, t1[g]), y2 = glm::dot(r.target, t2[g]);
                const double r1[5] = {x1, x2, 0.0, 1.0, 0.0}, r2[5] = {0.0, x1, x2, 0.0, 1.0};
                for (int i = 0; i < 5; ++i) {
                    for (int j = 0; j < 5; ++j) N[g][i][j] += r.weight * (r1[i] * r1[j] + r2[i] * r2[j]);
                    N[g][i][5] += r.weight * (r1[i] * y1 + r2[i] * y2);
                }
                plain[g] += r.weight;
            }
            for (std::size_t g = 0; g < groupNormal.size(); ++g) {
                if (!(total[g] > 1e-9)) continue;
                M5 m = N[g];
                for (int i = 0; i < 3; ++i) m[i][i] += 1e-9;
                for (int i = 3; i < 5; ++i) m[i][i] += variant.fit.affineRidge * plain[g] + 1e-12;
                bool ok = true;
                for (int c = 0; c < 5 && ok; ++c) {
                    int best = c;
                    for (int r = c + 1; r < 5; ++r)
                        if (std::abs(m[r][c]) > std::abs(m[best][c])) best = r;
                    std::swap(m[c], m[best]);
                    if (!(std::abs(m[c][c]) > 0.0)) ok = false;
                    for (int r = 0; r < 5 && ok; ++r) {
                        if (r == c) continue;
                        const double f = m[r][c] / m[c][c];
                        for (int k = c; k < 6; ++k) m[r][k] -= f * m[c][k];
                    }
                }
                if (!ok) continue;
                double x[5];
                for (int i = 0; i < 5; ++i) x[i] = m[i][5] / m[i][i];
                jacobian[g] = x[0] * glm::outerProduct(t1[g], t1[g]) +
                              x[1] * (glm::outerProduct(t1[g], t2[g]) + glm::outerProduct(t2[g], t1[g])) +
                              x[2] * glm::outerProduct(t2[g], t2[g]);
                offset[g] = x[3] * t1[g] + x[4] * t2[g];
            }
        }
        for (std::size_t g = 0; g < groupNormal.size() && !variant.fit.affine; ++g) {
            if (!(total[g] > 1e-9)) continue;  // every edge dropped: J = 0 (the blend then falls back to PN)
            const glm::dvec3& n = groupNormal[g];
            if (!variant.fit.symmetric) {
                const glm::dmat3 M = A[g] + variant.fit.normalWeight * glm::outerProduct(n, n) + 1e-9 * glm::dmat3(1.0);
                jacobian[g] = B[g] * glm::inverse(M);
            } else {
                const glm::dvec3 abc = glm::inverse(A[g] + 1e-9 * glm::dmat3(1.0)) * B[g][0];
                glm::dvec3 q = abc;
                if (variant.fit.anisotropy != 1.0) {
                    const double h = 0.5 * (q.x + q.z), x = variant.fit.anisotropy;
                    q = glm::dvec3(h + x * (q.x - h), x * q.y, h + x * (q.z - h));
                }
                jacobian[g] = q.x * glm::outerProduct(t1[g], t1[g]) +
                              q.y * (glm::outerProduct(t1[g], t2[g]) + glm::outerProduct(t2[g], t1[g])) +
                              q.z * glm::outerProduct(t2[g], t2[g]);
            }
        }
        double sum = 0.0;
        std::size_t count = 0;
        std::vector<double> groupSquares(groupNormal.size(), 0.0);
        std::vector<int> groupRows(groupNormal.size(), 0);
        for (const Row& r : rows) {
            const double l = glm::length(r.target);
            if (l > 1e-12) {
                const double rho = glm::length(jacobian[r.group] * r.e + offset[r.group] - r.target) / l;
                sum += rho;
                ++count;
                // A step at the float rounding of the normals (parallel ends) says nothing of the fit.
                if (l > kSmallestStep) {
                    groupSquares[r.group] += rho * rho;
                    ++groupRows[r.group];
                }
            }
        }
        meanResidual_ = count ? sum / double(count) : 0.0;
        cornerOffset_.resize(3 * faceCount);
        for (std::size_t c = 0; c < 3 * faceCount; ++c) cornerOffset_[c] = offset[std::size_t(group[c])];
        if (variant.fit.affine) {
            // Each group's inconsistency: the constant term against the typical linear step.
            std::vector<double> squares(groupNormal.size(), 0.0);
            std::vector<int> counts(groupNormal.size(), 0);
            for (const Row& r : rows) {
                const glm::dvec3 je = jacobian[r.group] * r.e;
                squares[r.group] += glm::dot(je, je);
                ++counts[r.group];
            }
            std::vector<double> all;
            for (std::size_t g = 0; g < groupNormal.size(); ++g) {
                const double typical = counts[g] ? std::sqrt(squares[g] / counts[g]) : 0.0;
                groupCone[g] = typical > 1e-12 ? glm::length(offset[g]) / typical : 0.0;
                all.push_back(groupCone[g]);
            }
            if (!all.empty()) {
                std::nth_element(all.begin(), all.begin() + std::ptrdiff_t(all.size() / 2), all.end());
                medianCone_ = all[all.size() / 2];
            }
        }
        {
            std::vector<double> rhos;
            for (const Row& r : rows) {
                const double l = glm::length(r.target);
                if (l > 1e-12) rhos.push_back(glm::length(jacobian[r.group] * r.e + offset[r.group] - r.target) / l);
            }
            if (!rhos.empty()) {
                std::nth_element(rhos.begin(), rhos.begin() + std::ptrdiff_t(rhos.size() / 2), rhos.end());
                medianResidual_ = rhos[rhos.size() / 2];
            }
        }
        groupResidual.resize(groupNormal.size());
        for (std::size_t g = 0; g < groupNormal.size(); ++g)
            groupResidual[g] = groupRows[g] ? std::sqrt(groupSquares[g] / groupRows[g]) : 0.0;
        if (variant.fit.smoothJacobian > 0.0) {
            std::vector<glm::dmat3> sum(groupNormal.size(), glm::dmat3(0.0));
            std::vector<int> count(groupNormal.size(), 0);
            for (std::uint32_t f = 0; f < faceCount; ++f)
                for (int k = 0; k < 3; ++k) {
                    const int gi = group[3 * f + k];
                    const glm::dvec3& n = groupNormal[std::size_t(gi)];
                    const glm::dmat3 P = glm::dmat3(1.0) - glm::outerProduct(n, n);
                    for (int side = 1; side <= 2; ++side) {
                        const int gj = group[3 * f + (k + side) % 3];
                        sum[std::size_t(gi)] += P * jacobian[std::size_t(gj)] * P;
                        ++count[std::size_t(gi)];
                    }
                }
            const double x = variant.fit.smoothJacobian;
            for (std::size_t g = 0; g < groupNormal.size(); ++g)
                if (count[g]) jacobian[g] = (1.0 - x) * jacobian[g] + (x / count[g]) * sum[g];
        }
        if (variant.fit.spreadAmp != 1.0) {
            std::vector<double> spread(groupNormal.size(), 0.0);
            for (std::uint32_t f = 0; f < faceCount; ++f)
                for (int k = 0; k < 3; ++k) {
                    const std::size_t g = std::size_t(group[3 * f + k]);
                    for (int j = 0; j < 3; ++j) {
                        const glm::dvec3 &a = groupNormal[g], &b = faces_[f].n[j];
                        const double degrees = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / 3.14159265358979323846;
                        spread[g] = std::max(spread[g], degrees);
                    }
                }
            for (std::size_t g = 0; g < groupNormal.size(); ++g) {
                const double y = std::clamp((spread[g] - variant.fit.spreadDegrees[0]) /
                                                (variant.fit.spreadDegrees[1] - variant.fit.spreadDegrees[0]), 0.0, 1.0);
                const double x = 1.0 + (variant.fit.spreadAmp - 1.0) * y;
                const glm::dvec3& n = groupNormal[g];
                const glm::dmat3 P = glm::dmat3(1.0) - glm::outerProduct(n, n);
                const double h = 0.5 * (jacobian[g][0][0] + jacobian[g][1][1] + jacobian[g][2][2]);
                jacobian[g] = h * P + x * (jacobian[g] - h * P);
            }
        }
        if (variant.fit.anisoGate > 0.0)
            for (std::size_t g = 0; g < groupNormal.size(); ++g) {
                const double q = std::pow(groupResidual[g] / variant.fit.anisoGate, variant.fit.gatePower);
                const double x = 1.0 + (variant.fit.anisoAmp - 1.0) * (q / (1.0 + q));
                const glm::dvec3& n = groupNormal[g];
                const glm::dmat3 P = glm::dmat3(1.0) - glm::outerProduct(n, n);
                const glm::dmat3 S = jacobian[g];
                const double h = 0.5 * (S[0][0] + S[1][1] + S[2][2]);
                jacobian[g] = h * P + x * (S - h * P);
            }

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
        for (int k = 0; k < 3; ++k) {
            glm::dvec3 pnStep[2], ownStep[2];  // per end of edge k: PN's derivative, the control's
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
                    const glm::dvec3 je = jacobian[r.group] * r.e + offset[r.group];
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
                    if (variant.fit.alphaGate > 0.0) {
                        const double q = std::pow(groupResidual[std::size_t(r.group)] / variant.fit.alphaGate, variant.fit.gatePower);
                        alpha = variant.fit.alphaLow + (alpha - variant.fit.alphaLow) / (1.0 + q);
                    }
                    if (variant.fit.foldGuardsBlend) alpha *= keep(f, k);
                    if (variant.fit.openAlpha >= 0.0 && openGroup[std::size_t(r.group)]) alpha = variant.fit.openAlpha;
                    glm::dvec3 step = alpha * tangent + (1.0 - alpha) * r.d;
                    if (variant.fit.keepPNNormalPart) step += alpha * glm::dot(r.d, n) * n;
                    control = n + step / 3.0;
                    pnStep[side] = r.d;
                    ownStep[side] = step;
                }
                int e[3] = {0, 0, 0};
                e[a] = 2;
                e[b] = 1;
                F.c[cubicIndex(e[0], e[1], e[2])] = control;
            }
            if (variant.base == Base::Hermite && variant.fit.midpoint > 0.0) {
                // Both ends' steps shifted by the same vector so that the edge's midpoint moves
                // toward PN's: the sum of the two steps toward the sum of PN's.
                double amount = variant.fit.midpoint;
                if (variant.fit.midGate > 0.0) {
                    const double rho = std::max(groupResidual[std::size_t(group[3 * f + k])],
                                                groupResidual[std::size_t(group[3 * f + (k + 1) % 3])]) /
                                       variant.fit.midGate;
                    amount /= 1.0 + std::pow(rho, variant.fit.gatePower);
                }
                const glm::dvec3 shift = amount * 0.5 * ((pnStep[0] + pnStep[1]) - (ownStep[0] + ownStep[1])) / 3.0;
                for (int side = 0; side < 2; ++side) {
                    const int a = side == 0 ? k : (k + 1) % 3, b = side == 0 ? (k + 1) % 3 : k;
                    int e[3] = {0, 0, 0};
                    e[a] = 2;
                    e[b] = 1;
                    F.c[cubicIndex(e[0], e[1], e[2])] += shift;
                }
            }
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
                F.falloff = variant.fit.correctionFalloff * (1.0 - x);
            }
            if (step != 0.5 || variant.fit.centreTowardPN != 0.0) {
                // The rule makes the cubic's value at the centroid E = V + (1/18) sum of the six edge
                // derivatives, half the mean first-order step from the corners (V + (1/9) sum):
                // here the centroid value is V + 2 centreStep (E - V).
                const double third[3] = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
                const glm::dvec3 pnCentroid = (F.n[0] + F.n[1] + F.n[2]) / 9.0 + 2.0 * (m[0] + m[1] + m[2]) / 9.0;
                const glm::dvec3 target = (1.0 - variant.fit.centreTowardPN) * (V + 2.0 * step * (E - V)) +
                                          variant.fit.centreTowardPN * pnCentroid;
                F.c[9] = glm::dvec3(0.0);
                const glm::dvec3 rest = cubicValue(F.c, third);
                F.c[9] = (target - rest) / (6.0 / 27.0);
            }
        }
    }

    // PN's cubic per face (for crossTowardPN).
    auto pnFace = [&](const Face& F) {
        Face P = F;
        glm::dvec3 m[3];
        for (int k = 0; k < 3; ++k) m[k] = midEdgeNormal(F.p[k], F.n[k], F.p[(k + 1) % 3], F.n[(k + 1) % 3]);
        for (int k = 0; k < 3; ++k)
            for (int side = 0; side < 2; ++side) {
                const int a = side == 0 ? k : (k + 1) % 3, b = side == 0 ? (k + 1) % 3 : k;
                int e[3] = {0, 0, 0};
                e[a] = 2;
                e[b] = 1;
                P.c[cubicIndex(e[0], e[1], e[2])] = (F.n[a] + 2.0 * m[k]) / 3.0;
            }
        P.c[9] = (m[0] + m[1] + m[2]) / 3.0;
        return P;
    };
    // The correction: per joined edge (and, with correctCutEdges, per cut edge), the change of
    // cross derivative each face needs.
    if (variant.correction != Correction::None) {
        for (std::uint32_t f = 0; f < faceCount; ++f) {
            Face& F = faces_[f];
            for (int k = 0; k < 3; ++k) {
                for (auto& v : F.v[k]) v = glm::dvec3(0.0);
                auto [g, kg] = joinedAcross(f, k);
                bool cut = false;
                if (g < 0 && variant.fit.correctCutEdges) {
                    // A cut edge: smooth at the crease angle, but not joined.
                    const auto [h, kh] = across(f, k);
                    if (h >= 0 && degreesApart(F.normal, faces_[std::size_t(h)].normal) <= creaseDegrees) {
                        g = h;
                        kg = kh;
                        cut = true;
                    }
                }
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
                        glm::dvec3 common = (rf * df - rg * dg) / (rf + rg);
                        if (variant.fit.crossTowardPN != 0.0) {
                            const glm::dvec3 pf = directional(pnFace(F), wf, uf), pg = directional(pnFace(G), wg, ug);
                            common += variant.fit.crossTowardPN * (0.5 * (pf - pg) - common);
                        }
                        delta = common - df;
                        if (variant.fit.kinkTarget != 0.0) {
                            // The sum of the two cross derivatives the fitted maps predict (not 0:
                            // the faces fold), interpolated along the edge.
                            const glm::dvec3 both = uf + ug;
                            const glm::dvec3 K = (1.0 - t) * (jacobian[group[3 * f + k]] * both) +
                                                 t * (jacobian[group[3 * f + k1]] * both);
                            double gate = 1.0;
                            if (variant.fit.kinkGate > 0.0) {
                                const double rho = std::max(groupResidual[std::size_t(group[3 * f + k])],
                                                            groupResidual[std::size_t(group[3 * f + k1])]) /
                                                   variant.fit.kinkGate;
                                gate = 1.0 / (1.0 + std::pow(rho, variant.fit.gatePower));
                            }
                            delta += 0.5 * variant.fit.kinkTarget * gate * K;
                            if (cut && variant.fit.cutNormalized) {
                                const glm::dvec3 nf = cubicValue(F.c, wf), ng = cubicValue(G.c, wg);
                                const double lf = glm::length(nf), lg = glm::length(ng);
                                const glm::dvec3 hf = nf / lf, hg = ng / lg;
                                auto proj = [](const glm::dvec3& x, const glm::dvec3& h) { return x - glm::dot(x, h) * h; };
                                const glm::dvec3 dg = directional(G, wg, ug);
                                const glm::dvec3 tf = proj(df, hf) / lf, tg = proj(dg, hg) / lg;
                                const glm::dvec3 want = 0.5 * (tf - tg) + 0.5 * variant.fit.kinkTarget * gate * K;
                                delta = lf * proj(want, hf) - proj(df, hf);
                            }
                        }
                    } else {
                        const glm::dvec3 cross = 0.5 * (uf - ug);
                        const glm::dvec3 target = (1.0 - t) * (jacobian[group[3 * f + k]] * cross) +
                                                  t * (jacobian[group[3 * f + k1]] * cross);
                        delta = target - df;
                    }
                    double strength = variant.fit.correctionStrength;
                    if (variant.fit.coneGate > 0.0) {
                        const double z = std::max(groupCone[group[3 * f + k]], groupCone[group[3 * f + k1]]) / variant.fit.coneGate;
                        strength /= 1.0 + z * z;
                    }
                    if (s != 1) strength *= variant.fit.cornerCorrection;
                    F.v[k][s] = strength * (variant.fit.foldGuardsCorrection ? keep(f, k) : 1.0) * height * delta;
                }
                F.corrected = true;
            }
        }
    }
}

glm::dvec3 PrototypeField::evaluateRaw(std::uint32_t face, glm::dvec2 b) const {
    const Face& F = faces_[face];
    const double w[3] = {1.0 - b.x - b.y, b.x, b.y};
    glm::dvec3 n = cubicValue(F.c, w) + bumpAt(face, w);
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
                // The falloffs (FitOptions): 1 unless asked for.
                const double fall = (lambdaFalloff_ > 0.0 ? std::pow(along, lambdaFalloff_) : 1.0) *
                                    (1.0 + lambdaReach_ * w[(k + 2) % 3]) * (1.0 - F.falloff * w[(k + 2) % 3]);
                n += (a2[k] / sum) * w[(k + 2) % 3] * fall * quadraticAlong(F.v[k], t);
            }
    }
    return n;
}

glm::dvec3 PrototypeField::bumpAt(std::uint32_t face, const double w[3]) const {
    if (bump_.empty()) return glm::dvec3(0.0);
    const Face& F = faces_[face];
    const glm::dvec3 x = w[0] * F.p[0] + w[1] * F.p[1] + w[2] * F.p[2];
    glm::dvec3 n(0.0);
    for (int k = 0; k < 3; ++k) {
        const std::size_t c = 3 * std::size_t(face) + std::size_t(k);
        if (!(bumpRadius2_[c] > 0.0)) continue;
        const glm::dvec3 r = x - F.p[k];
        const double s = 1.0 - glm::dot(r, r) / bumpRadius2_[c];
        if (s > 0.0) n += (s * s) * bump_[c];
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
