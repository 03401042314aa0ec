#pragma once
// The seed paper's lighting model (its equations 1-4, "Perhitungan warna dalam ray tracing"):
//
//   I = Ia Ka + sum over lights [ Ip Kd (L.N) / d + Ip Ks (R.V)^n / d ] + Kr I_reflected
//   R = -S + 2 (S.N) N
//
// L = S: unit vector from the hit point to the light, N: unit shading normal, V: unit vector from
// the hit point towards the viewer (the negated ray direction), d: distance to the light (the
// paper attenuates by d, not d^2), n: the shininess exponent. A light in shadow contributes
// nothing (hard shadows); I_reflected is the intensity traced along the mirror direction.

#include "scene.hpp"

#include <glm/vec3.hpp>

namespace bsn_render {

/// Ia Ka: the ambient term, Ka = material.ambient * material.color.
glm::vec3 ambientTerm(const Material& material, const glm::vec3& ambientIntensity);

/// Equation 4: the mirror image of `s` about the unit normal `n`, R = -S + 2 (S.N) N.
glm::vec3 mirror(const glm::vec3& s, const glm::vec3& n);

/// Equations 2 and 3 for one unshadowed point light: Ip Kd (L.N)/d + Ip Ks (R.V)^n / d.
/// `toLight` (S = L) and `toViewer` (V) are unit vectors, `n` the unit shading normal, `distance`
/// (d) > 0. Zero when the light is behind the shading normal (L.N <= 0): neither a diffuse nor a
/// specular term comes from below the surface. (R.V) below zero counts as zero.
glm::vec3 lightTerm(const Material& material, const glm::vec3& intensity, const glm::vec3& n,
                    const glm::vec3& toLight, const glm::vec3& toViewer, float distance);

/// The same with the specular term taken about `specularNormal` (the normal the view's mirror
/// direction is taken about: bsnormal::ensureValidReflection's bent normal), the diffuse term and
/// the test L.N > 0 about `n`.
glm::vec3 lightTerm(const Material& material, const glm::vec3& intensity, const glm::vec3& n,
                    const glm::vec3& specularNormal, const glm::vec3& toLight, const glm::vec3& toViewer, float distance);

/// Kr I_reflected: the mirror term, Kr = material.reflect (grey).
glm::vec3 reflectionTerm(const Material& material, const glm::vec3& reflectedIntensity);

/// What a hit shows: the paper's lighting (the default), reflection lines, or the normal.
enum class ShadingMode { Paper, Zebra, Normals };

/// Reflection lines ("zebra"): the brightness of a striped environment seen along the unit
/// direction `r`: `stripes` light and dark bands of equal width in the elevation angle
/// asin(r.z) over [-90, 90] degrees (z is the world's up), 0.9 on a light band, 0.1 on a dark one.
/// Seen in the mirror direction of the shading normal, the bands' edges follow the normal field:
/// they bend where the field kinks and break where it jumps. `stripes` >= 1.
float zebraStripe(const glm::vec3& r, int stripes);

/// False colour of a unit normal: 0.5 (n + 1) per channel (x red, y green, z blue).
glm::vec3 normalColour(const glm::vec3& n);

}  // namespace bsn_render
