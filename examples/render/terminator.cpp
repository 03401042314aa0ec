// bsn-terminator: the shadow terminator, measured. For the Ball, the Torus and the Monkey on bsn-render's
// stage, lit by the stage's two lights with no reflection (bounces 0: the terminator is a matter
// of direct light), every method is rendered with the terminator offset off and on
// (NormalField::shadowRayOrigin) and compared with a reference in the band of pixels where a
// light grazes the reference surface (light cosine in (0, 0.2]):
//   ball:   the exact sphere through the UV sphere's vertices, ray traced analytically, with its
//           exact normal; convex, so a light shadows it exactly where L . N <= 0;
//   torus:  the exact torus through the torus's vertices, likewise, its shadow rays traced
//           against it;
//   monkey: Suzanne after four rounds of Loop subdivision, Phong normals, offset off.
// Prints one line a model, method and offset: band pixels, mean and largest error (intensity,
// 1 = white, clipped as the PNG writes it, channels averaged); writes the reference with its band
// marked to DIR/terminator_band.png.
//   bsn-terminator [--size WxH] [--out-dir DIR]
#include "builtin_scenes.hpp"
#include "camera.hpp"
#include "geometry.hpp"
#include "image.hpp"
#include "scene_mesh.hpp"
#include "shading.hpp"
#include "terminator_band.hpp"
#include "tracer.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace bsn_render;

constexpr int kModelObject = 1;  // the stage's floor is object 0, the model object 1

struct Reference {
    Image picture;
    std::vector<std::uint8_t> band;  // 1: the reference is the model here and a light grazes it
};

// The exact surface through a fitted generator's vertices: the UV sphere's lie on a sphere, the
// torus's (48 x 12, around z, both grids through the axes' directions) on a torus, so the box of
// the vertices gives centre and radii. Ray traced analytically with the exact normal; the sphere
// is convex (a light shadows it exactly where L . N <= 0), the torus is not: its shadow rays are
// traced against it. Nothing else can shadow it: the floor is below and the lights above.
Reference analytic(std::string_view model, const Scene& scene, const std::vector<TraceObject>& objects, int width, int height) {
    glm::vec3 low(1e30f), high(-1e30f);
    for (const glm::vec3& p : objects[kModelObject].mesh.positions) low = glm::min(low, p), high = glm::max(high, p);
    const glm::vec3 centre = 0.5f * (low + high);
    const float outer = 0.5f * (high.x - low.x), tube = 0.5f * (high.z - low.z);
    const bool torus = model == "torus";
    auto hit = [&](const glm::vec3& o, const glm::vec3& d) {
        return torus ? rayTorus(o, d, centre, outer - tube, tube) : raySphere(o, d, centre, outer);
    };
    const Material& material = objects[kModelObject].material;
    const PinholeCamera camera(scene.camera, width, height);
    Reference r{Image(width, height, scene.background), std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height), 0)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
            const std::optional<float> t = hit(ray.origin, ray.direction);
            if (!t) continue;
            const glm::vec3 p = ray.origin + *t * ray.direction;
            const glm::vec3 n = torus ? torusNormal(p, centre, outer - tube) : glm::normalize(p - centre);
            glm::vec3 intensity = ambientTerm(material, scene.ambient);
            bool band = false;
            for (const PointLight& light : scene.lights) {
                const glm::vec3 toLight = light.position - p;
                const float distance = glm::length(toLight);
                const glm::vec3 s = toLight / distance;
                const float cosine = glm::dot(s, n);
                band = band || inTerminatorBand(cosine);
                if (torus && cosine > 0.f) {
                    const std::optional<float> blocker = hit(p + 1e-4f * n, s);
                    if (blocker && *blocker < distance) continue;
                }
                intensity += lightTerm(material, light.intensity, n, s, -ray.direction, distance);
            }
            r.picture.at(x, y) = intensity;
            r.band[std::size_t(y) * std::size_t(width) + std::size_t(x)] = band;
        }
    return r;
}

struct Picture {
    Image image;
    std::vector<std::uint8_t> onModel;
    std::vector<std::uint8_t> band;  // the picture's own light cosines in the band (for a mesh reference)
};

Picture trace(const Scene& scene, const std::vector<TraceObject>& objects, bool offset, int width, int height) {
    const Tracer tracer(scene, objects, {0, offset}, 0);
    const PinholeCamera camera(scene.camera, width, height);
    const std::size_t n = std::size_t(width) * std::size_t(height);
    Picture p{Image(width, height), std::vector<std::uint8_t>(n, 0), std::vector<std::uint8_t>(n, 0)};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            p.image.pixels[i] = tracer.intensity(ray);
            const SurfaceHit hit = tracer.firstHit(ray);
            p.onModel[i] = hit.object == kModelObject;
            if (p.onModel[i])
                for (const PointLight& light : scene.lights)
                    p.band[i] = p.band[i] || inTerminatorBand(glm::dot(glm::normalize(light.position - hit.point), hit.shadingNormal));
        }
    return p;
}

int run(int width, int height, const std::filesystem::path& outDir) {
    const char* methods[] = {"flat", "phong", "pn", "bspline", "cubic", "subdiv:2"};
    std::vector<Image> panels;
    std::vector<std::string> labels;
    for (const std::string_view model : {"ball", "torus", "monkey"}) {
        SceneObject object;
        if (model != "monkey") {
            object.mesh = {MeshSource::Kind::Generator, std::string(model), {}};
        } else {
            const std::filesystem::path suzanne = dataDirectory() / "models" / "suzanne.obj";
            object.mesh = {MeshSource::Kind::File, suzanne.string(), suzanne};
            object.up = UpAxis::Y;
        }
        Scene scene = stageScene(object);
        scene.bounces = 0;
        const std::vector<SceneMesh> meshes = loadSceneMeshes(scene);
        Reference reference;
        if (model != "monkey") {
            reference = analytic(model, scene, prepareObjects(scene, meshes, parseMethod("flat")), width, height);
        } else {
            Picture fine = trace(scene, prepareObjects(scene, meshes, parseMethod("subdiv:4")), false, width, height);
            reference.picture = std::move(fine.image);
            reference.band = std::move(fine.band);
        }
        Image marked = reference.picture;
        for (std::size_t i = 0; i < marked.pixels.size(); ++i)
            if (reference.band[i]) marked.pixels[i] = glm::vec3(0.1f, 0.9f, 0.2f);
        panels.push_back(std::move(marked));
        labels.push_back(std::string(model == "ball" ? "BALL: EXACT SPHERE" : model == "torus" ? "TORUS: EXACT" : "MONKEY: LOOP X4") +
                         "\nBAND MARKED");

        for (const char* method : methods) {
            const std::vector<TraceObject> objects = prepareObjects(scene, meshes, parseMethod(method));
            for (const bool offset : {false, true}) {
                const Picture picture = trace(scene, objects, offset, width, height);
                std::vector<std::uint8_t> band(reference.band.size());
                for (std::size_t i = 0; i < band.size(); ++i) band[i] = reference.band[i] && picture.onModel[i];
                const BandError e = bandError(picture.image.pixels, reference.picture.pixels, band);
                std::printf("model=%.*s method=%s offset=%s band_pixels=%zu mean_error=%.5f largest_error=%.5f\n",
                            int(model.size()), model.data(), method, offset ? "on" : "off", e.pixels, e.mean, e.largest);
                if (std::string_view(method) == "bspline") {
                    panels.push_back(picture.image);
                    labels.push_back(std::string("B-SPLINE, OFFSET ") + (offset ? "ON" : "OFF"));
                }
            }
        }
    }
    std::filesystem::create_directories(outDir);
    const std::filesystem::path file = outDir / "terminator_band.png";
    writePng(sideBySide(panels, labels, 3), file);
    std::printf("wrote %s\n", file.string().c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    int width = 400, height = 300;
    std::filesystem::path outDir = ".";
    for (int i = 1; i < argc; ++i) {
        const std::string_view flag = argv[i];
        if (flag == "--size" && i + 1 < argc) {
            if (std::sscanf(argv[++i], "%dx%d", &width, &height) != 2 || width < 1 || height < 1 || width > 8192 || height > 8192) {
                std::fprintf(stderr, "bsn-terminator: --size: expected WIDTHxHEIGHT, got '%s'\n", argv[i]);
                return 2;
            }
        } else if (flag == "--out-dir" && i + 1 < argc) {
            outDir = argv[++i];
        } else {
            std::fprintf(stderr, "usage: bsn-terminator [--size WxH] [--out-dir DIR]\n");
            return 2;
        }
    }
    try {
        return run(width, height, outDir);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bsn-terminator: %s\n", e.what());
        return 1;
    }
}
