#include "camera.hpp"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace bsn_render {

PinholeCamera::PinholeCamera(const CameraSpec& spec, int width, int height) : origin_(spec.position) {
    const glm::vec3 forward = glm::normalize(spec.lookAt - spec.position);
    const glm::vec3 right = glm::normalize(glm::cross(forward, spec.up));
    const glm::vec3 up = glm::cross(right, forward);
    const float halfHeight = std::tan(glm::radians(spec.fovDegrees) / 2.f);
    const float halfWidth = halfHeight * float(width) / float(height);
    right_ = right * (2.f * halfWidth / float(width));
    down_ = -up * (2.f * halfHeight / float(height));
    topLeft_ = forward - halfWidth * right + halfHeight * up;
}

Ray PinholeCamera::ray(float x, float y) const {
    return {origin_, glm::normalize(topLeft_ + x * right_ + y * down_)};
}

}  // namespace bsn_render
