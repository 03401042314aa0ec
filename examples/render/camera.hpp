#pragma once
// A pinhole camera: one ray per image point, through the centre of projection.

#include "scene.hpp"

#include <glm/vec3.hpp>

namespace bsn_render {

struct Ray {
    glm::vec3 origin;
    glm::vec3 direction;  ///< unit length
};

class PinholeCamera {
public:
    /// `width` x `height` pixels; the vertical field of view is `spec.fovDegrees`.
    PinholeCamera(const CameraSpec& spec, int width, int height);

    /// The ray through image point (x, y) in pixels: (0, 0) is the top-left corner of the image,
    /// (0.5, 0.5) the centre of the top-left pixel.
    Ray ray(float x, float y) const;

private:
    glm::vec3 origin_, topLeft_, right_, down_;  // image plane at distance 1, spans per pixel
};

}  // namespace bsn_render
