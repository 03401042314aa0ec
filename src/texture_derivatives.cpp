// textureDerivatives: the chain rule through the inverse of the face's linear uv mapping.

#include <bsnormal/texture_derivatives.hpp>

#include <glm/vec3.hpp>

#include <cmath>

namespace bsnormal {

namespace {
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

TextureDerivatives textureDerivatives(const glm::vec3& ddu, const glm::vec3& ddv, glm::vec2 uv0, glm::vec2 uv1,
                                      glm::vec2 uv2) noexcept {
    // In double: differences of float coordinates are exact there unless their exponents are far
    // apart, and the products cannot overflow.
    const double s1 = double(uv1.x) - double(uv0.x), t1 = double(uv1.y) - double(uv0.y);
    const double s2 = double(uv2.x) - double(uv0.x), t2 = double(uv2.y) - double(uv0.y);
    const double det = s1 * t2 - s2 * t1;
    // |det| = |e1| |e2| sin(angle between the uv edges): the test is on the angle, whatever the scale.
    const double scale = std::sqrt((s1 * s1 + t1 * t1) * (s2 * s2 + t2 * t2));
    if (std::isfinite(det) && std::abs(det) > 1e-6 * scale) {
        const glm::dvec3 u(ddu), v(ddv);
        const TextureDerivatives result{glm::vec3((t2 * u - t1 * v) / det), glm::vec3((s1 * v - s2 * u) / det), false};
        if (finite(result.dds) && finite(result.ddt)) return result;
    }
    return {ddu, ddv, true};
}

}  // namespace bsnormal
