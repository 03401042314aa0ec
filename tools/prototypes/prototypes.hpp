#pragma once
// Prototype normal fields for the "Win on real assets" question (docs/prototypes.md): PN
// (Vlachos et al. 2001) re-implemented in double, a cross-derivative averaging correction on it
// ("Gregory"), a target from per-vertex normal Jacobians ("Gregory-Jac"), and a cubic Hermite
// field from those Jacobians ("HermitePNJ", with or without the correction). Measuring code, not
// library code: double precision, no storage layout, no speed.
//
// Every field here is C0 across the edges the library joins (both faces share both vertex
// normals) and interpolates the library's vertex normals at the corners.

#include <bsnormal/mesh.hpp>
#include <bsnormal/normal_field.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>
#include <cstdint>
#include <string>
#include <vector>

namespace bsnormal::prototypes {

/// The base field inside each face: a cubic Bezier triangle of normals.
enum class Base {
    PN,       ///< PN's quadratic, degree-elevated to cubic (same field)
    Hermite,  ///< HermitePNJ: edge controls from the fitted vertex Jacobians
};

/// What the correction term E makes of the cross-edge derivative (docs/prototypes.md, 2).
enum class Correction {
    None,
    Average,   ///< both faces get the average of their two cross derivatives ("Gregory")
    Jacobian,  ///< both faces get the vertex Jacobians' cross derivative, interpolated along the edge
};

/// How the per-vertex Jacobians are fitted to PN's edge-end derivatives (docs/prototypes.md, 3).
struct FitOptions {
    double normalWeight = 1.0;  ///< regularization row J n ~ 0, relative to one unit-weight edge
    /// Robust weights: an edge i-j counts with s(n_f . n_i) s(n_g . n_i) over its faces f, g, where
    /// s(c) = clamp((c - robustCos) / (1 - robustCos), 0, 1)^2; robustCos <= -1: no robust weights.
    double robustCos = -2.0;
    /// Blend toward PN per edge end: the edge control's derivative is a J e + (1 - a) d_PN with
    /// a = 1 / (1 + (rho / blendResidual)^2), rho = |J e - d_PN| / |d_PN| (0: no blend).
    double blendResidual = 0.0;
    /// With blendResidual: rho is the vertex's (the group's) root mean square relative residual
    /// over its edges, not the edge's own.
    bool blendPerVertex = false;
    /// In [0, 1]: a fixed blend a for every edge end (overrides blendResidual); < 0: unused.
    double constantAlpha = -1.0;
    /// Fit a symmetric map of the tangent plane (a shape operator: 3 unknowns) instead of a
    /// general 3 x 3 matrix with the normal row regularized.
    bool symmetric = false;
    /// Fold guard, per edge: an edge whose fold angle exceeds foldDegrees[1] keeps PN's own edge
    /// derivative (a = 0) and gets no correction; below foldDegrees[0] nothing changes; between,
    /// a and the correction fade linearly in the angle. The fold angle is the dihedral angle
    /// (foldByNormals false) or the largest angle between an end's vertex normal and either face's
    /// normal (true). foldDegrees[1] <= 0: no guard. Keys foldlo, foldhi, foldn and foldc
    /// (foldGuardsCorrection; docs/prototypes.md, section 9).
    double foldDegrees[2] = {0.0, 0.0};
    bool foldByNormals = false;
    bool foldGuardsBlend = true;       ///< the guard sets a (toward PN's edge derivative)
    bool foldGuardsCorrection = true;  ///< the guard fades the correction
    /// Weighted averaging (Correction::Average): the common cross derivative is
    /// (r_f D_f - r_g D_g) / (r_f + r_g), with each face's reliability r = max(1e-6, min_k n_k . n_face)^p
    /// (p = reliabilityPower; 0: the plain average).
    double reliabilityPower = 0.0;
    /// HermitePNJ's centre control: the cubic's value at the centroid is V + 2 centreStep (E - V)
    /// (E, V: means of the edge and corner controls). 0.5 is Vlachos et al.'s rule E + (E - V)/2,
    /// whose centroid value is E; 1 is the mean of the corners' first-order steps to the centroid.
    double centreStep = 0.5;
    /// Adaptive centre: when > 0, the step fades from centreStep to adaptiveStep as the largest
    /// angle between the face's corner normals grows from spreadDegrees[0] to spreadDegrees[1].
    double adaptiveStep = -1.0;
    double spreadDegrees[2] = {15.0, 45.0};
    /// What the fit's map S takes each edge e to: PN's derivative 2 (m - n_i) (false), or the
    /// difference of the end normals n_j - n_i (true), tangent parts only in the symmetric fit.
    bool fitNormalDifference = false;
    /// The normal part (along n_i) of the edge control's derivative: (1 - a) times PN's (false), or
    /// all of PN's whatever a (true).
    bool keepPNNormalPart = false;
    /// In [0, 1]: both controls of an edge move by the same vector so that the sum of the edge's
    /// two end steps goes this far toward the sum of PN's (1: the edge's midpoint is PN's).
    double midpoint = 0.0;
    /// With midpoint: an edge's shift times 1 / (1 + (rho / midGate)^2), rho the larger of its
    /// ends' root mean square relative fit residual; 0: no gate.
    double midGate = 0.0;
    /// >= 0: the blend a at the ends whose group has an edge that is not joined (a boundary, a
    /// crease), whatever constantAlpha; < 0: unused.
    double openAlpha = -1.0;
    /// The gates' power p: 1 / (1 + (rho / gate)^p).
    double gatePower = 2.0;
    /// The symmetric fit with a constant term: d ~ S e + o, o a tangent vector (5 unknowns; o
    /// ridge-regularized by affineRidge times the rows' total weight). The edge step uses S e + o.
    bool affine = false;
    double affineRidge = 1e-6;
    /// Correction::Average: the two cross derivatives' target sum is kinkTarget times what the
    /// fitted maps S (linear part) give for u_f + u_g, interpolated along the edge (0: opposite).
    double kinkTarget = 0.0;
    /// The correction times this (1: full).
    double correctionStrength = 1.0;
    /// With kinkTarget: the target of an edge times 1 / (1 + (rho / kinkGate)^2), rho the larger of
    /// its ends' root mean square relative fit residual; 0: no gate.
    double kinkGate = 0.0;
    /// The correction's values at the edge's ends (t = 0, 1) times this (1: full).
    double cornerCorrection = 1.0;
    /// > 0: the vertex bump. Each corner normal n is first moved to n^c = normalize(n + vertexBump o),
    /// o the affine fit's constant term at its group (an estimate of the vertex normal's error), the
    /// whole construction runs on n^c, and the field adds (n - n^c) (1 - r^2 / R^2)^2 for r < R, r the
    /// distance (in 3D) to the vertex, R bumpRadius times the group's smallest face height at it.
    double vertexBump = 0.0;
    double bumpRadius = 1.0;
    /// With affine: the correction of an edge times 1 / (1 + (z / coneGate)^2), z the larger of its
    /// ends' inconsistency |o| / (root mean square |S e| over the group's edges); 0: no gate.
    double coneGate = 0.0;
    /// The library's correction falloff (docs/method.md, 10; with the adaptive centre): the
    /// correction's lambda_k = w_{k+2} times 1 - f w_{k+2}, f = correctionFalloff (1 - x), x the
    /// centre's spread fade (key fall; the library's 0.75).
    double correctionFalloff = 0.0;
    // Variants measured against it (docs/prototypes.md, section 8; none shipped):
    /// The fit's row weight 0.5 |e|^-fitWeightPower (2: the library's 1 / (2 |e|^2); key fitw).
    double fitWeightPower = 2.0;
    /// Each face's two rows at a corner times the face's angle there (key wangle).
    bool fitAngleWeights = false;
    /// S's anisotropic part times this: S' = H P + x (S - H P), H = tr S / 2, P the tangent
    /// projector (1: none; key aniso).
    double anisotropy = 1.0;
    /// With anisoGate > 0, after the residuals, S's anisotropic part times
    /// 1 + (anisoAmp - 1) (1 - gate(rho_g, anisoGate)) instead (keys agate, aamp).
    double anisoGate = 0.0;
    double anisoAmp = 1.0;
    /// S's anisotropic part times 1 + (spreadAmp - 1) y instead, y the group's spread fade: its
    /// largest angle to a normal of its faces' corners, from spreadDegrees[0] to [1] (key samp).
    double spreadAmp = 1.0;
    /// The correction's lambda_k times (w_k + w_{k+1})^lambdaFalloff, on every face (key lfall).
    double lambdaFalloff = 0.0;
    /// The correction's lambda_k times 1 + lambdaReach w_{k+2} (key lreach).
    double lambdaReach = 0.0;
    /// S_i' = (1 - x) S_i + x times the mean over the one-ring's corners j of P_i S_j P_i (key smooth).
    double smoothJacobian = 0.0;
    /// The correction also on the smooth edges the field does not join (the fold rule's cuts:
    /// consistently wound, the faces at most the crease angle apart; key cut; the library's since
    /// docs/prototypes.md, section 9). With it, cutNormalized: average the normalized field's
    /// cross derivatives there instead, each side projected into its own value's tangent plane
    /// (key cutn; only with kinkTarget != 0, where it replaces the whole change of that branch,
    /// reliability weights and crossTowardPN included).
    bool correctCutEdges = false;
    bool cutNormalized = false;
    /// With alphaGate > 0: alpha = alphaLow + (constantAlpha - alphaLow) gate(rho_g, alphaGate)
    /// (keys agr, alo).
    double alphaGate = 0.0;
    double alphaLow = 0.5;
    /// The centroid's target moved this far toward PN's value at the centroid (key cpn).
    double centreTowardPN = 0.0;
    /// Correction::Average's common cross derivative moved this far toward the two faces' PN
    /// cross derivatives averaged the same way (key xpn).
    double crossTowardPN = 0.0;
};

struct Variant {
    std::string name;
    Base base = Base::PN;
    Correction correction = Correction::None;
    FitOptions fit;
};

/// The constructions bsn-prototypes measures, in the order it writes them.
std::vector<Variant> standardVariants();

/// A variant of the library's Cubic (hpnj-g-sym-half-cadapt25) from its name "x:key=value;...",
/// keys (FitOptions): alpha (constantAlpha), kink (kinkTarget), kgate, mid (midpoint), mgate,
/// open (openAlpha), gpow (gatePower), pnn, nd (fitNormalDifference), affine, corr (correctionStrength), corner
/// (cornerCorrection), cgate (coneGate), bump (vertexBump), radius (bumpRadius), c (centreStep),
/// cadapt (adaptiveStep), none (no correction); a key alone means 1. E.g.
/// "x:kink=1;mid=1;gpow=4;kgate=0.15;mgate=0.2" is the library's Cubic. Nothing on an unknown key or a malformed value.
std::optional<Variant> parseVariant(const std::string& name);

/// One prototype built on a mesh. The corner normals are `corners`' vertexNormal (a field built on
/// the same mesh, which decides the vertex normals: computed, baked, split at creases), and
/// `creaseDegrees` the crease angle it was built with (which edges are smooth).
class PrototypeField {
public:
    PrototypeField(const Mesh& mesh, const NormalField& corners, const Variant& variant, double creaseDegrees);

    /// The unit normal at barycentric (u, v) of `face` (weights 1 - u - v, u, v), with the
    /// library's hemisphere rule (a blend below the face is lifted into its plane).
    glm::dvec3 evaluate(std::uint32_t face, glm::dvec2 barycentric) const;
    /// The unnormalized field (base plus correction), before the hemisphere rule.
    glm::dvec3 evaluateRaw(std::uint32_t face, glm::dvec2 barycentric) const;
    glm::dvec3 vertexNormal(std::uint32_t face, int corner) const { return faces_[face].n[corner]; }

    /// Mean over fitted vertices of the relative residual of the Jacobian fit (0 without a fit).
    double meanFitResidual() const { return meanResidual_; }
    /// Median over the fit's rows (edge ends) of the relative residual |S e (+ o) - target| / |target|.
    double medianFitResidual() const { return medianResidual_; }
    /// With the affine fit: median over groups of |o| / (root mean square |S e|); else 0.
    double medianInconsistency() const { return medianCone_; }

    struct Face {
        glm::dvec3 p[3], n[3], normal;
        std::array<glm::dvec3, 10> c;  // cubic Bezier controls, index cubicIndex(i, j, k)
        glm::dvec3 v[3][3];            // correction: edge k (corner k -> k+1), values at t = 0, 1/2, 1
        bool corrected = false;
        double falloff = 0.0;  // correctionFalloff's f: the correction's lambda_k times 1 - f w_{k+2}
    };
    const Face& face(std::uint32_t f) const { return faces_[f]; }

private:
    glm::dvec3 bumpAt(std::uint32_t face, const double w[3]) const;

    std::vector<Face> faces_;
    std::vector<glm::dvec3> cornerOffset_;  // per corner: its group's affine constant term (affine fits)
    std::vector<glm::dvec3> bump_;          // per corner: the vertex bump's value at the vertex
    std::vector<double> bumpRadius2_;       // per corner: R^2
    double meanResidual_ = 0.0;
    double lambdaFalloff_ = 0.0, lambdaReach_ = 0.0;
    double medianResidual_ = 0.0;
    double medianCone_ = 0.0;
};

/// Index of the cubic Bezier control with exponents (i, j, k) of weights (w0, w1, w2), i+j+k = 3.
int cubicIndex(int i, int j, int k);

}  // namespace bsnormal::prototypes
