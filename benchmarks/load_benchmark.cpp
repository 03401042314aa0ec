// loadMesh on the inputs that once cost quadratic time elsewhere (OpenMesh's reader: a polygon of
// 100000 vertices took 2.5 s), at two sizes each: time per element must stay flat as the input
// doubles. What the tests check of these inputs is their result; their cost is measured here.

#include <bsnormal/bsnormal.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using namespace bsnormal;

namespace {

std::filesystem::path fileWith(const std::string& name, const std::string& text) {
    const std::filesystem::path path = std::filesystem::temp_directory_path() / ("bsnormal-bench-" + name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

void report(benchmark::State& state, std::size_t elements) {
    state.counters["ns_per_element"] = benchmark::Counter(
        double(state.iterations()) * double(elements), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One face with n vertices (fan-split into n - 2 triangles).
void BM_LoadHugePolygon(benchmark::State& state) {
    const int n = int(state.range(0));
    std::string text;
    for (int i = 0; i < n; ++i)
        text += "v " + std::to_string(std::cos(i * 6.283185 / n)) + " " + std::to_string(std::sin(i * 6.283185 / n)) + " 0\n";
    text += "f";
    for (int i = 1; i <= n; ++i) text += " " + std::to_string(i);
    const auto path = fileWith("polygon.obj", text + "\n");
    for (auto _ : state) benchmark::DoNotOptimize(loadMesh(path));
    report(state, std::size_t(n));
}

// One face line of `bytes` bytes ("f 1 2 3 4 1 2 3 4 ...").
void BM_LoadLongLine(benchmark::State& state) {
    const std::size_t bytes = std::size_t(state.range(0));
    std::string face = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf";
    while (face.size() < bytes) face += " 1 2 3 4";
    const auto path = fileWith("long_line.obj", face + "\n");
    for (auto _ : state) benchmark::DoNotOptimize(loadMesh(path));
    report(state, bytes);
}

// n vertices within 1e-3 of each other, welded with distance 1: one search each.
void BM_WeldCluster(benchmark::State& state) {
    const int n = int(state.range(0));
    std::string text;
    for (int i = 0; i < n; ++i) text += "v " + std::to_string((i % 1000) * 1e-6) + " " + std::to_string(i * 1e-9) + " 0\n";
    const auto path = fileWith("cluster.obj", text + "f 1 2 3\n");
    for (auto _ : state) benchmark::DoNotOptimize(loadMesh(path, {1.0f}));
    report(state, std::size_t(n));
}

}  // namespace

BENCHMARK(BM_LoadHugePolygon)->Arg(100000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadLongLine)->Arg(8 << 20)->Arg(16 << 20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WeldCluster)->Arg(200000)->Arg(400000)->Unit(benchmark::kMillisecond);
