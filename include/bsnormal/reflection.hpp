#pragma once
// bsnormal::ensureValidReflection: a shading normal bent just enough that the mirror direction of
// the view stays above the geometric surface. For renderers that trace mirror (or glossy) rays
// about an interpolated normal: on a coarse mesh such a normal can lean so far from the flat
// triangle's that the reflection of a grazing view points into the triangle (a black spot, or
// light leaking through the surface). The derivation: docs/method.md, section 12. It follows
// Keller et al., "The Iray Light Transport Simulation and Rendering System" (2017), appendix A.3,
// and Blender Cycles' ensure_valid_specular_reflection.

#include <bsnormal/export.hpp>

#include <glm/vec3.hpp>

namespace bsnormal {

/// The smallest height above the surface, as a cosine with the geometric normal, that
/// ensureValidReflection leaves a mirror direction at: min(kReflectionMargin, 0.9 * (wo . ng)), so
/// that a grazing view may reflect as shallowly as it came in (Cycles' threshold).
inline constexpr float kReflectionMargin = 0.01f;

/// The threshold a mirror direction r must reach, r . ng >= t, for ensureValidReflection:
/// t = min(kReflectionMargin, 0.9 * (toViewer . geometricNormal)). Unit inputs; t <= 0 when the
/// viewer is on or below the surface.
BSNORMAL_API float reflectionThreshold(const glm::vec3& geometricNormal, const glm::vec3& toViewer) noexcept;

/// The shading normal, bent towards the geometric normal as little as needed so that the mirror
/// reflection of the view direction, r = 2 (n . wo) n - wo, satisfies r . ng >= t
/// (reflectionThreshold).
///
/// `shadingNormal` (n), `geometricNormal` (ng), `toViewer` (wo): world- or object-space vectors in
/// one space, wo pointing from the surface point towards the viewer (the negated ray direction),
/// ng on the viewer's side (a renderer flips it and n together for back-facing hits). They should
/// be unit; they are normalized inside, so any finite non-zero length works.
///
/// Returns:
/// - `shadingNormal` itself, bit for bit, when its reflection already satisfies r . ng >= t
///   (n = -ng reflects like ng and is one such case);
/// - else the unit vector cos(a) ng + sin(a) x in the plane of n and ng (x the unit part of n
///   orthogonal to ng), with the largest a below n's own angle for which r . ng = t: the rotation
///   of n towards ng that is just enough, equal to n where r . ng = t. It is continuous in all
///   three inputs where wo . ng > 0 and n . ng >= 0 (every normal of a NormalField is on its
///   face's side). A normal below the surface (n . ng < 0) is rotated towards ng too, and jumps
///   back to itself where it turns valid by reflecting like -n.
/// - Bad cases, defined so that the result is finite and unit for unit n: a viewer on or below
///   the surface (wo . ng <= 0), where no normal gives a valid reflection, and a zero or
///   non-finite ng or wo return `shadingNormal` unchanged (the caller decides: drop the ray or use
///   ng); a zero or non-finite `shadingNormal` returns the normalized ng, or (0, 0, 1) when ng too
///   is unusable. Continuity holds for wo . ng > 0 only: at wo . ng = 0 no normal is valid.
///
/// const, noexcept, allocation-free; about as costly as a few normalizations (double inside).
BSNORMAL_API glm::vec3 ensureValidReflection(const glm::vec3& shadingNormal, const glm::vec3& geometricNormal,
                                             const glm::vec3& toViewer) noexcept;

}  // namespace bsnormal
