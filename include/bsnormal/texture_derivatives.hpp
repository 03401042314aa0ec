#pragma once
// Derivatives with respect to texture coordinates from derivatives with respect to the
// barycentrics, as a renderer needs them for texture filtering and bump mapping:
//
//   const auto d = field.evaluateNormalDerivatives(hit.primID, {hit.u, hit.v});
//   const auto t = bsnormal::textureDerivatives(d, uv[0], uv[1], uv[2]);  // dn/ds, dn/dt

#include <bsnormal/export.hpp>
#include <bsnormal/normal_field.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace bsnormal {

/// d/ds and d/dt of a quantity over a face whose texture coordinates (s, t) are interpolated
/// linearly from the corners' (textureDerivatives).
struct TextureDerivatives {
    glm::vec3 dds;  ///< d/ds at fixed t
    glm::vec3 ddt;  ///< d/dt at fixed s
    /// The face's uv mapping has no usable inverse (its uv triangle has zero or almost zero area,
    /// or a coordinate is not finite): dds and ddt are then the barycentric derivatives unchanged.
    bool degenerate;
};

/// Converts `ddu`, `ddv`, the derivatives with respect to the barycentrics (u, v) of
/// NormalField::evaluateNormal (weights of the second and third corner), into derivatives with
/// respect to the texture coordinates (s, t) = (1 - u - v) uv0 + u uv1 + v uv2, where uv0, uv1,
/// uv2 are the face's corners' texture coordinates in corner order. Any vector field works (the
/// normal's dndu, dndv; the position's p1 - p0, p2 - p0 for dp/ds, dp/dt).
///
/// With J the 2 x 2 matrix [uv1 - uv0, uv2 - uv0] (columns: d(s, t)/du, d(s, t)/dv), the result is
/// [dds, ddt] = [ddu, ddv] J^-1, computed in double. The mapping counts as degenerate when
/// |det J| <= 1e-6 |uv1 - uv0| |uv2 - uv0| (the sine of the uv triangle's angle at uv0 is at most
/// 1e-6: zero-area or collinear uv, or so thin that the inverse amplifies rounding a million
/// times; a test of shape, not of scale), or when det J or a result is not finite. Then the fallback is
/// the barycentric derivatives themselves, i.e. those of the default mapping uv = (u, v) (corners
/// (0, 0), (1, 0), (0, 1)), with `degenerate` set: finite and non-zero where the input is, so that
/// ray differentials stay usable, in the spirit of pbrt-v4 (Triangle::InteractionFromIntersection
/// keeps derivatives in an arbitrary frame rather than giving up); pair it with dp/du = p1 - p0,
/// dp/dv = p2 - p0. Precondition: ddu and ddv finite. Pure, noexcept, allocation-free.
BSNORMAL_API TextureDerivatives textureDerivatives(const glm::vec3& ddu, const glm::vec3& ddv, glm::vec2 uv0,
                                                   glm::vec2 uv1, glm::vec2 uv2) noexcept;

/// The same for a NormalDerivatives: dn/ds, dn/dt.
inline TextureDerivatives textureDerivatives(const NormalDerivatives& d, glm::vec2 uv0, glm::vec2 uv1,
                                             glm::vec2 uv2) noexcept {
    return textureDerivatives(d.dndu, d.dndv, uv0, uv1, uv2);
}

}  // namespace bsnormal
