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

/// Kr I_reflected: the mirror term, Kr = material.reflect (grey).
glm::vec3 reflectionTerm(const Material& material, const glm::vec3& reflectedIntensity);

}  // namespace bsn_render
