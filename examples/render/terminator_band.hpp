#pragma once
// The shadow terminator, measured (bsn-terminator, docs/render.md): the band of pixels where a
// light grazes the reference surface, and a picture's error against the reference there.

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace bsn_render {

/// The band's light cosines: a reference light cosine c = L . N with 0 < c <= kBandCosine.
inline constexpr float kBandCosine = 0.2f;
inline bool inTerminatorBand(float cosine) { return cosine > 0.f && cosine <= kBandCosine; }

/// The distance along the unit `direction` from `origin` to the nearest point where the ray enters
/// the sphere (nothing when it misses, or starts inside or past it).
std::optional<float> raySphere(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& centre, float radius);

/// The same for the torus around the z axis through `centre`, with radii `major` > `minor` > 0:
/// sphere tracing with the torus's exact distance function (it never steps past the surface),
/// to within 1e-6 of the surface; nothing when the ray misses it within 4096 steps.
std::optional<float> rayTorus(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& centre, float major,
                              float minor);

/// The torus's outward unit normal at a point `p` on it (the same torus as rayTorus).
glm::vec3 torusNormal(const glm::vec3& p, const glm::vec3& centre, float major);

/// |picture - reference| over the pixels where `band` is non-zero: each pixel's intensity clipped
/// to [0, 1] as the PNG writes it, the channels averaged.
struct BandError {
    std::size_t pixels = 0;
    double mean = 0.0, largest = 0.0;
};
BandError bandError(std::span<const glm::vec3> picture, std::span<const glm::vec3> reference,
                    std::span<const std::uint8_t> band);

}  // namespace bsn_render
