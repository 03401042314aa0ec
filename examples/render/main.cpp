// bsn-render: the seed paper's ray tracer, with shading normals from bsnormal.
//
//   bsn-render --compare flat,phong,bspline,subdiv:2 --size 480x360 --out comparison.png
//
// Read the scene's meshes once; then for each shading method: prepare the objects (subdivide,
// place, build the normal field), build Embree's BVH, trace the picture. Several pictures go side
// by side, labelled. `bsn-render --help` lists every flag; docs/render.md explains them.
#include "builtin_scenes.hpp"
#include "cli.hpp"
#include "geometry.hpp"
#include "image.hpp"
#include "peak_memory.hpp"
#include "scene_mesh.hpp"
#include "tracer.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

namespace {

using namespace bsn_render;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from, Clock::time_point to) { return std::chrono::duration<double>(to - from).count(); }

// Processor time of the whole process, all threads: less disturbed than wall time by other work
// on a shared machine, so a cross-check of the render-time ratios.
double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

Scene chooseScene(const CommandLine& cli) {
    SceneObject object;  // for --model and --mesh
    object.up = cli.up;
    object.creaseDegrees = cli.creaseDegrees;
    object.transform = glm::rotate(glm::mat4(1.f), glm::radians(cli.turnDegrees), glm::vec3(0.f, 0.f, 1.f));
    switch (cli.source) {
    case CommandLine::Source::SceneFile: return loadSceneFile(cli.sceneFile);
    case CommandLine::Source::Model:
        object.mesh = {MeshSource::Kind::Generator, cli.model, {}};
        return stageScene(object);
    case CommandLine::Source::MeshFile:
        object.mesh = {MeshSource::Kind::File, cli.meshFile.string(), cli.meshFile, cli.fileNormals};
        return stageScene(object);
    case CommandLine::Source::DefaultScene: break;
    }
    return defaultScene();
}

Scene chooseView(const CommandLine& cli) {
    Scene scene = chooseScene(cli);
    if (cli.closeUp) scene.camera = closeUpCamera();
    return scene;
}

// The settings to render each method with: off, on, or both side by side (--terminator,
// --bend-reflections).
std::vector<bool> settings(CommandLine::Terminator choice) {
    std::vector<bool> result;
    if (choice != CommandLine::Terminator::On) result.push_back(false);
    if (choice != CommandLine::Terminator::Off) result.push_back(true);
    return result;
}

/// One picture and what it cost.
struct Rendered {
    Image picture;
    RayCounts rays;
    double bvhSeconds = 0, traceSeconds = 0, cpuSeconds = 0;
};

Rendered render(const Scene& scene, const std::vector<TraceObject>& objects, const ShadingMethod& method,
                bool terminatorOffset, bool bend, const CommandLine& cli) {
    Rendered r;
    const Clock::time_point start = Clock::now();
    const double cpuStart = cpuSeconds();
    const TraceOptions options{cli.bounces.value_or(scene.bounces), terminatorOffset, bend, cli.shading};
    const Tracer tracer(scene, objects, options, cli.threads);
    const Clock::time_point built = Clock::now();
    const std::string title = method.name() + (terminatorOffset ? "" : " (terminator off)") + (bend ? "" : " (no bend)");
    r.picture = tracer.render({cli.width, cli.height, cli.samples, cli.threads, cli.progress ? title : ""}, &r.rays);
    r.traceSeconds = seconds(built, Clock::now());
    r.bvhSeconds = seconds(start, built);
    r.cpuSeconds = cpuSeconds() - cpuStart;
    return r;
}

std::string label(const ShadingMethod& method, bool terminatorOffset, bool bend, std::size_t triangles, const CommandLine& cli) {
    std::string text = method.label();
    if (cli.terminator == CommandLine::Terminator::Both) text += terminatorOffset ? ", TERMINATOR ON" : ", TERMINATOR OFF";
    if (cli.bendReflections == CommandLine::Terminator::Both) text += bend ? ", BENT" : ", NOT BENT";
    return text + "\n" + std::to_string(triangles) + " TRIANGLES";
}

int run(const CommandLine& cli) {
    const Scene scene = chooseView(cli);
    // Read once, before the clock starts: render_s compares methods, which all start from these.
    const std::vector<SceneMesh> meshes = loadSceneMeshes(scene);
    std::vector<Image> pictures;
    std::vector<std::string> labels;
    double renderSeconds = 0.0;
    for (const ShadingMethod& method : cli.methods) {
        // Prepared once per method (subdivision, normal fields): the terminator setting only
        // changes where shadow rays start, so a second picture of the method reuses the objects
        // and reports prepare_s=0 and field_s=0.
        const Clock::time_point start = Clock::now();
        const double cpuStart = cpuSeconds();
        const std::vector<TraceObject> objects = prepareObjects(scene, meshes, method, static_cast<unsigned>(cli.threads));
        double prepareSeconds = seconds(start, Clock::now()), prepareCpuSeconds = cpuSeconds() - cpuStart;
        const std::size_t triangles = triangleCount(objects);
        std::size_t fieldBytes = 0;
        double fieldSeconds = 0;
        for (const TraceObject& o : objects) {
            fieldBytes += o.field.memoryBytes();
            fieldSeconds += o.fieldSeconds;
        }

        for (const bool terminatorOffset : settings(cli.terminator))
            for (const bool bend : settings(cli.bendReflections)) {
                Rendered r = render(scene, objects, method, terminatorOffset, bend, cli);
                std::printf("method=%s terminator=%s bend=%s triangles=%zu field_kb=%.1f prepare_s=%.4f field_s=%.4f bvh_s=%.4f trace_s=%.4f "
                            "cpu_s=%.4f camera_rays=%llu shadow_rays=%llu reflection_rays=%llu hits=%llu mirror_below=%llu bent=%llu\n",
                            method.name().c_str(), terminatorOffset ? "on" : "off", bend ? "on" : "off", triangles,
                            double(fieldBytes) / 1024.0, prepareSeconds, fieldSeconds, r.bvhSeconds, r.traceSeconds,
                            prepareCpuSeconds + r.cpuSeconds, (unsigned long long)r.rays.camera, (unsigned long long)r.rays.shadow,
                            (unsigned long long)r.rays.reflection, (unsigned long long)r.rays.hits,
                            (unsigned long long)r.rays.mirrorBelow, (unsigned long long)r.rays.bent);
                renderSeconds += prepareSeconds + r.bvhSeconds + r.traceSeconds;
                prepareSeconds = prepareCpuSeconds = fieldSeconds = 0.0;
                labels.push_back(label(method, terminatorOffset, bend, triangles, cli));
                pictures.push_back(std::move(r.picture));
            }
    }

    const int columns = cli.columns > 0 ? cli.columns : std::min<int>(4, int(pictures.size()));
    writePng(pictures.size() == 1 ? pictures.front() : sideBySide(pictures, labels, columns), cli.out);
    std::printf("wrote %s\n", cli.out.string().c_str());
    std::printf("render_s=%.4f peak_mb=%.2f\n", renderSeconds, peakMemoryMiB());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const CommandLine cli = parseCommandLine(argc, argv);
        if (cli.help) {
            std::fputs(helpText().c_str(), stdout);
            return 0;
        }
        if (cli.printDefaultScene) {
            std::fwrite(defaultSceneText().data(), 1, defaultSceneText().size(), stdout);
            return 0;
        }
        return run(cli);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "bsn-render: %s\nRun 'bsn-render --help' for the flags.\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bsn-render: %s\n", e.what());
        return 1;
    }
}
