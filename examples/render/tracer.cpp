#include "tracer.hpp"

#include "progress.hpp"
#include "shading.hpp"

#include <bsnormal/reflection.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace bsn_render {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

void reportEmbreeError(void*, RTCError code, const char* message) {
    std::fprintf(stderr, "bsn-render: Embree error %d: %s\n", int(code), message ? message : "");
}

void setRay(RTCRay& ray, const glm::vec3& origin, const glm::vec3& direction, float tfar) {
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = direction.x, ray.dir_y = direction.y, ray.dir_z = direction.z;
    ray.tnear = 0.f;  // origins are offset explicitly (epsilon_ along the geometric normal)
    ray.tfar = tfar;
    ray.time = 0.f;
    ray.mask = ~0u;
    ray.id = 0;
    ray.flags = 0;
}

// The closest hit along the ray in `scene` (hit.geomID is RTC_INVALID_GEOMETRY_ID for none).
RTCRayHit closestHit(RTCScene scene, const glm::vec3& origin, const glm::vec3& direction) {
    RTCRayHit rayHit;
    setRay(rayHit.ray, origin, direction, kInfinity);
    rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene, &context, &rayHit);
    return rayHit;
}

int threadCount(int requested) {
    if (requested > 0) return requested;
    return std::max(1, int(std::thread::hardware_concurrency()));
}

}  // namespace

Tracer::Tracer(const Scene& scene, const std::vector<TraceObject>& objects, const TraceOptions& options, int threads)
    : scene_(scene), objects_(objects), options_(options) {
    const std::string config = "threads=" + std::to_string(threadCount(threads));
    device_ = rtcNewDevice(config.c_str());
    if (!device_) throw std::runtime_error("cannot create an Embree device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(device_, reportEmbreeError, nullptr);
    rtcScene_ = rtcNewScene(device_);

    glm::vec3 low(kInfinity), high(-kInfinity);
    for (const TraceObject& object : objects_) {
        const bsnormal::Mesh& mesh = object.mesh;
        RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                     3 * sizeof(float), mesh.positions.size()));
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                      3 * sizeof(unsigned), mesh.triangles.size()));
        if (!vertices || !indices) throw std::runtime_error("Embree could not allocate a geometry buffer");
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            for (int c = 0; c < 3; ++c) vertices[3 * i + std::size_t(c)] = mesh.positions[i][c];
            low = glm::min(low, mesh.positions[i]);
            high = glm::max(high, mesh.positions[i]);
        }
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
            for (int c = 0; c < 3; ++c) indices[3 * i + std::size_t(c)] = mesh.triangles[i][c];
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(rtcScene_, geometry);  // IDs 0, 1, 2, ... in order: geomID indexes objects_
        rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(rtcScene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("Embree could not build the scene");
    if (!objects_.empty()) epsilon_ = 1e-5f * std::max(1e-3f, glm::length(high - low));
}

Tracer::~Tracer() {
    if (rtcScene_) rtcReleaseScene(rtcScene_);
    if (device_) rtcReleaseDevice(device_);
}

bool Tracer::occluded(const glm::vec3& origin, const glm::vec3& direction, float distance) const {
    RTCRay ray;
    setRay(ray, origin, direction, distance);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcOccluded1(rtcScene_, &context, &ray);
    return ray.tfar < 0.f;  // Embree sets tfar to -inf when it finds any hit
}

glm::vec3 Tracer::intensity(const Ray& ray, int depth, RayCounts* rays) const {
    RTCRayHit rayHit = closestHit(rtcScene_, ray.origin, ray.direction);
    if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return scene_.background;

    const TraceObject& object = objects_[rayHit.hit.geomID];
    const std::uint32_t face = rayHit.hit.primID;
    const glm::vec2 uv(rayHit.hit.u, rayHit.hit.v);  // Embree's barycentrics are bsnormal's, unchanged
    const glm::uvec3 corners = object.mesh.triangles[face];
    const glm::vec3 &p0 = object.mesh.positions[corners[0]], &p1 = object.mesh.positions[corners[1]],
                    &p2 = object.mesh.positions[corners[2]];
    // The point from the barycentrics lies on the triangle; origin + t * direction drifts off it.
    const glm::vec3 p = (1.f - uv.x - uv.y) * p0 + uv.x * p1 + uv.y * p2;

    // Two normals with two jobs. The geometric normal ng (the flat triangle's) decides which side
    // of the surface the ray is on and where secondary rays may start; the shading normal ns (the
    // field's) is the one the lighting model sees. Both are made to face the incoming ray: a mesh
    // may be open or seen from inside, and a renderer shades the side it sees. The field's normal
    // lies on the counter-clockwise side, so it flips together with ng.
    glm::vec3 ng = glm::cross(p1 - p0, p2 - p0);
    glm::vec3 ns = object.field.evaluateNormal(face, uv);
    ng = glm::length(ng) > 0.f ? glm::normalize(ng) : ns;  // Embree reports no hit on zero-area triangles; be safe
    const bool backFacing = glm::dot(ng, ray.direction) > 0.f;
    if (backFacing) ng = -ng, ns = -ns;
    const glm::vec3 toViewer = -ray.direction;
    const Material& material = object.material;

    // The view's mirror direction about ns can point into the flat triangle where ns leans away
    // from ng at a grazing view; ensureValidReflection bends ns just enough for what uses that
    // direction (the reflection ray, the highlight: (R.V) about L is (mirror of V).L). The
    // diffuse term keeps ns. Counted both ways, so that one run with the bend off says what it
    // would do.
    const glm::vec3 bentNormal = bsnormal::ensureValidReflection(ns, ng, toViewer);
    const bool bent = bentNormal != ns;
    if (rays && depth == 0) {  // the camera rays' hits: the same whatever the bend does to later ones
        ++rays->hits;
        if (glm::dot(mirror(toViewer, ns), ng) < 0.f) ++rays->mirrorBelow;
        if (bent) ++rays->bent;
    }
    const glm::vec3 mirrorNormal = options_.bendReflections ? bentNormal : ns;

    // The diagnostic shadings: no lights, no secondary rays. The zebra reflects the view about
    // the field's own normal, unbent: it shows the field, and looks the stripes up without a ray.
    if (options_.shading == ShadingMode::Normals) return normalColour(ns);
    if (options_.shading == ShadingMode::Zebra) return glm::vec3(zebraStripe(glm::normalize(mirror(toViewer, ns)), options_.zebraStripes));

    glm::vec3 result = ambientTerm(material, scene_.ambient);

    // Shadow rays start just above the flat triangle, or, with the terminator offset, above the
    // smooth surface the vertex normals imply (Hanika 2021), so that a point the smooth normal
    // shows lit is not shadowed by its own coarse facet. The lift is towards the normals' side, so
    // only a front-facing hit takes it.
    glm::vec3 shadowOrigin = p;
    if (options_.terminatorOffset && !backFacing) shadowOrigin = object.field.shadowRayOrigin(face, uv, p0, p1, p2);
    shadowOrigin += epsilon_ * ng;
    for (const PointLight& light : scene_.lights) {
        const glm::vec3 toLight = light.position - p;
        const float distance = glm::length(toLight);
        if (!(distance > 0.f)) continue;
        const glm::vec3 s = toLight / distance;
        if (glm::dot(s, ns) <= 0.f) continue;  // no term from a light behind the shading normal: no ray
        if (rays) ++rays->shadow;
        const glm::vec3 shadowRay = light.position - shadowOrigin;
        const float shadowDistance = glm::length(shadowRay);
        if (occluded(shadowOrigin, shadowRay / shadowDistance, shadowDistance * (1.f - 1e-5f))) continue;
        result += lightTerm(material, light.intensity, ns, mirrorNormal, s, toViewer, distance);
    }

    if (depth < options_.bounces && material.reflect > 0.f) {
        // A mirror direction into the flat triangle is dropped: it would start inside the
        // surface. With the bend on that happens only for a view along the surface (wo . ng = 0).
        const glm::vec3 mirrored = mirror(toViewer, mirrorNormal);
        if (glm::dot(mirrored, ng) > 0.f) {
            const Ray reflected{p + epsilon_ * ng, glm::normalize(mirrored)};
            if (rays) ++rays->reflection;
            result += reflectionTerm(material, intensity(reflected, depth + 1, rays));
        }
    }
    return result;
}

SurfaceHit Tracer::firstHit(const Ray& ray) const {
    RTCRayHit rayHit = closestHit(rtcScene_, ray.origin, ray.direction);
    SurfaceHit hit;
    if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    const TraceObject& object = objects_[rayHit.hit.geomID];
    const glm::vec2 uv(rayHit.hit.u, rayHit.hit.v);
    const glm::uvec3 corners = object.mesh.triangles[rayHit.hit.primID];
    const glm::vec3 &p0 = object.mesh.positions[corners[0]], &p1 = object.mesh.positions[corners[1]],
                    &p2 = object.mesh.positions[corners[2]];
    hit.object = int(rayHit.hit.geomID);
    hit.point = (1.f - uv.x - uv.y) * p0 + uv.x * p1 + uv.y * p2;
    hit.shadingNormal = object.field.evaluateNormal(rayHit.hit.primID, uv);
    if (glm::dot(glm::cross(p1 - p0, p2 - p0), ray.direction) > 0.f) hit.shadingNormal = -hit.shadingNormal;
    return hit;
}

Image Tracer::render(const ImageOptions& options, RayCounts* rays) const {
    const PinholeCamera camera(scene_.camera, options.width, options.height);
    Image image(options.width, options.height);
    constexpr int tile = 32;
    const int tilesX = (options.width + tile - 1) / tile, tilesY = (options.height + tile - 1) / tile;
    const int tiles = tilesX * tilesY;
    const int n = std::max(1, options.samples);
    const float weight = 1.f / float(n * n);

    Progress progress(options.progressTitle, tiles);
    std::atomic<int> nextTile{0};
    std::mutex countsMutex;
    auto work = [&] {
        RayCounts counts;  // per thread, added up once at the end
        for (int t = nextTile++; t < tiles; t = nextTile++) {
            const int x0 = t % tilesX * tile, y0 = t / tilesX * tile;
            for (int y = y0; y < std::min(y0 + tile, options.height); ++y)
                for (int x = x0; x < std::min(x0 + tile, options.width); ++x) {
                    glm::vec3 sum(0.f);
                    for (int sy = 0; sy < n; ++sy)
                        for (int sx = 0; sx < n; ++sx)
                            sum += intensity(camera.ray(float(x) + (float(sx) + 0.5f) / float(n),
                                                        float(y) + (float(sy) + 0.5f) / float(n)),
                                             0, &counts);
                    counts.camera += std::uint64_t(n * n);
                    image.at(x, y) = sum * weight;
                }
            progress.step();
        }
        if (rays) {
            const std::lock_guard lock(countsMutex);
            *rays += counts;
        }
    };
    {
        std::vector<std::jthread> workers;
        for (int i = 1; i < threadCount(options.threads); ++i) workers.emplace_back(work);
        work();
    }  // the jthreads join here
    progress.finish();
    return image;
}

}  // namespace bsn_render
