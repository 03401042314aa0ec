// NormalField::build per method, 1K to 4M faces: the counter ns_per_face shows it is linear.

#include "benchmark_meshes.hpp"

#include <benchmark/benchmark.h>

#include <string>

using namespace bsnormal;
using namespace bsnormal::bench;

namespace {

void BM_Build(benchmark::State& state, Method method) {
    const Mesh& mesh = torusWithFaces(std::size_t(state.range(0)));
    std::size_t bytes = 0;
    for (auto _ : state) {
        NormalField field = NormalField::build(mesh.view(), {method});
        bytes = field.memoryBytes();
        benchmark::DoNotOptimize(field);
    }
    const double faces = double(mesh.triangles.size());
    state.counters["faces"] = faces;
    state.counters["bytes_per_face"] = double(bytes) / faces;
    state.counters["ns_per_face"] =
        benchmark::Counter(double(state.iterations()) * faces, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Run names: "BM_Build/BSpline/faces:1000" (runName).
[[maybe_unused]] const bool registered = [] {
    for (Method m : kMethods)
        benchmark::RegisterBenchmark(runName("BM_Build", m).c_str(), BM_Build, m)
            ->ArgNames({"faces"})
            ->ArgsProduct({{1000, 10000, 100000, 1000000, 4000000}})
            ->Unit(benchmark::kMillisecond);
    return true;
}();

}  // namespace
