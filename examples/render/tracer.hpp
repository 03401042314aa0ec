#pragma once
// Whitted-style ray tracing with Embree 3: the seed paper's lighting (shading.hpp) at the first
// hit of each ray, hard shadows, mirror reflection to a bounded depth. Shading normals come from
// each object's bsnormal field, queried with Embree's primID, u, v as they are.

#include "camera.hpp"
#include "geometry.hpp"
#include "image.hpp"
#include "scene.hpp"

#include <embree3/rtcore.h>

#include <string>
#include <vector>

namespace bsn_render {

struct TraceOptions {
    int bounces = 1;              ///< mirror reflections followed after the camera ray
    bool terminatorOffset = true; ///< shadow rays start at NormalField::shadowRayOrigin (Hanika 2021)
};

struct ImageOptions {
    int width = 800, height = 600;
    int samples = 1;            ///< samples x samples rays per pixel, on a regular grid
    int threads = 0;            ///< 0: one per hardware thread
    std::string progressTitle;  ///< empty: no progress bar on stderr
};

class Tracer {
public:
    /// Builds Embree's BVH over `objects` (one triangle geometry each, geomID = index). `objects`
    /// must outlive the tracer. Throws std::runtime_error when Embree fails.
    Tracer(const Scene& scene, const std::vector<TraceObject>& objects, const TraceOptions& options, int threads);
    ~Tracer();
    Tracer(const Tracer&) = delete;
    Tracer& operator=(const Tracer&) = delete;

    /// The intensity arriving along `ray` (seen from its origin); `depth` reflections so far.
    glm::vec3 intensity(const Ray& ray, int depth = 0) const;

    /// Renders the scene's camera view, tile by tile on `options.threads` threads.
    Image render(const ImageOptions& options) const;

private:
    bool occluded(const glm::vec3& origin, const glm::vec3& direction, float distance) const;

    const Scene& scene_;
    const std::vector<TraceObject>& objects_;
    TraceOptions options_;
    float epsilon_ = 1e-4f;  // offset of secondary-ray origins, relative to the scene's size
    RTCDevice device_ = nullptr;
    RTCScene rtcScene_ = nullptr;
};

}  // namespace bsn_render
