#pragma once
// Whitted-style ray tracing with Embree 3: the seed paper's lighting (shading.hpp) at the first
// hit of each ray, hard shadows, mirror reflection to a bounded depth. Shading normals come from
// each object's bsnormal field, queried with Embree's primID, u, v as they are.

#include "camera.hpp"
#include "geometry.hpp"
#include "image.hpp"
#include "scene.hpp"
#include "shading.hpp"

#include <embree3/rtcore.h>

#include <cstdint>
#include <string>
#include <vector>

namespace bsn_render {

struct TraceOptions {
    int bounces = 1;              ///< mirror reflections followed after the camera ray
    bool terminatorOffset = true; ///< shadow rays start at NormalField::shadowRayOrigin (Hanika 2021)
    /// The view's mirror direction (reflection ray, specular highlight) is taken about the shading
    /// normal bent by bsnormal::ensureValidReflection; off: about the shading normal as it is, and
    /// a reflection ray that would start into the surface is dropped (no reflected light).
    bool bendReflections = true;
    ShadingMode shading = ShadingMode::Paper;
    int zebraStripes = 12;        ///< ShadingMode::Zebra: bands over the 180 degrees of elevation
};

struct ImageOptions {
    int width = 800, height = 600;
    int samples = 1;            ///< samples x samples rays per pixel, on a regular grid
    int threads = 0;            ///< 0: one per hardware thread
    std::string progressTitle;  ///< empty: no progress bar on stderr
};

/// Rays traced, by kind: the work a picture took beside its time. The shading normals change it:
/// they decide which lights face a hit (a shadow ray each) and where reflections go. Beside them,
/// of the camera rays' hits on an object (`hits`): how many had a mirror
/// direction of the view about the shading normal below the geometric surface (r . ng < 0, the
/// rays a renderer must drop or that leak light), and how many shading normals
/// bsnormal::ensureValidReflection bent (r . ng below its threshold; counted with the bend off
/// too, as the normals it would bend).
struct RayCounts {
    std::uint64_t camera = 0, shadow = 0, reflection = 0;
    std::uint64_t hits = 0, mirrorBelow = 0, bent = 0;
    RayCounts& operator+=(const RayCounts& o) {
        camera += o.camera, shadow += o.shadow, reflection += o.reflection;
        hits += o.hits, mirrorBelow += o.mirrorBelow, bent += o.bent;
        return *this;
    }
};

/// What a camera ray sees first, for measurements beside the picture (bsn-terminator).
struct SurfaceHit {
    int object = -1;              ///< index into the objects; -1: nothing hit
    glm::vec3 point{0.f};         ///< on the flat triangle, from the barycentrics
    glm::vec3 shadingNormal{0.f}; ///< the field's, flipped with the triangle towards the ray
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
    /// The secondary rays it traces are added to `rays` when given.
    glm::vec3 intensity(const Ray& ray, int depth = 0, RayCounts* rays = nullptr) const;

    /// The first surface along `ray`, as intensity() shades it.
    SurfaceHit firstHit(const Ray& ray) const;

    /// Renders the scene's camera view, tile by tile on `options.threads` threads; the rays it
    /// traced are added to `rays` when given.
    Image render(const ImageOptions& options, RayCounts* rays = nullptr) const;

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
