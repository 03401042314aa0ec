// bsn-render: the seed paper's ray tracer, with shading normals from bsnormal.
//
//   bsn-render --compare flat,phong,bspline,subdiv:2 --size 480x360 --out comparison.png
//
// For each shading method: prepare the objects (subdivide, build the normal field), build
// Embree's BVH, trace the picture. Several pictures go side by side, labelled. `bsn-render --help`
// lists every flag; docs/render.md explains them.
#include "builtin_scenes.hpp"
#include "cli.hpp"
#include "geometry.hpp"
#include "image.hpp"
#include "peak_memory.hpp"
#include "tracer.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>

namespace {

using namespace bsn_render;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from, Clock::time_point to) { return std::chrono::duration<double>(to - from).count(); }

// Processor time of the whole process, all threads: less disturbed than wall time by other work
// on a shared machine, so a cross-check of the render-time ratios.
double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

Scene chooseScene(const CommandLine& cli) {
    switch (cli.source) {
    case CommandLine::Source::SceneFile: return loadSceneFile(cli.sceneFile);
    case CommandLine::Source::Model: return stageScene({MeshSource::Kind::Generator, cli.model, {}});
    case CommandLine::Source::MeshFile: return stageScene({MeshSource::Kind::File, cli.meshFile.string(), cli.meshFile});
    case CommandLine::Source::DefaultScene: break;
    }
    return defaultScene();
}

struct Variant {
    ShadingMethod method;
    bool terminatorOffset;
};

std::vector<Variant> variants(const CommandLine& cli) {
    std::vector<Variant> result;
    for (const ShadingMethod& m : cli.methods) {
        if (cli.terminator != CommandLine::Terminator::On) result.push_back({m, false});
        if (cli.terminator != CommandLine::Terminator::Off) result.push_back({m, true});
    }
    return result;
}

int run(const CommandLine& cli) {
    const Scene scene = chooseScene(cli);
    const bool labelTerminator = cli.terminator == CommandLine::Terminator::Both;
    std::vector<Image> pictures;
    std::vector<std::string> labels;
    double renderSeconds = 0.0;

    for (const Variant& variant : variants(cli)) {
        const std::string name = variant.method.name() + (variant.terminatorOffset ? "" : " (terminator off)");
        const Clock::time_point start = Clock::now();
        const double cpuStart = cpuSeconds();
        const std::vector<TraceObject> objects = prepareObjects(scene, variant.method);
        const Clock::time_point prepared = Clock::now();
        const Tracer tracer(scene, objects, {cli.bounces.value_or(scene.bounces), variant.terminatorOffset}, cli.threads);
        const Clock::time_point built = Clock::now();
        pictures.push_back(tracer.render({cli.width, cli.height, cli.samples, cli.threads, cli.progress ? name : ""}));
        const Clock::time_point traced = Clock::now();
        const double cpu = cpuSeconds() - cpuStart;
        renderSeconds += seconds(start, traced);

        std::size_t fieldBytes = 0;
        for (const TraceObject& o : objects) fieldBytes += o.field.memoryBytes();
        const std::size_t triangles = triangleCount(objects);
        std::printf("method=%s terminator=%s triangles=%zu field_kb=%.1f prepare_s=%.4f bvh_s=%.4f trace_s=%.4f cpu_s=%.4f\n",
                    variant.method.name().c_str(), variant.terminatorOffset ? "on" : "off", triangles,
                    double(fieldBytes) / 1024.0, seconds(start, prepared), seconds(prepared, built), seconds(built, traced), cpu);
        labels.push_back(variant.method.label() + (labelTerminator ? (variant.terminatorOffset ? ", TERMINATOR ON" : ", TERMINATOR OFF") : "") +
                         "\n" + std::to_string(triangles) + " TRIANGLES");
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
