// NormalField::build per method, 1K to 4M faces: the counter ns_per_face shows it is linear.

#include "benchmark_meshes.hpp"

#include <benchmark/benchmark.h>

using namespace bsnormal;
using namespace bsnormal::bench;

namespace {

void BM_Build(benchmark::State& state) {
    const auto method = static_cast<Method>(state.range(0));
    const Mesh& mesh = torusWithFaces(std::size_t(state.range(1)));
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

}  // namespace

BENCHMARK(BM_Build)
    ->ArgNames({"method", "faces"})
    ->ArgsProduct({{0, 1, 2, 3}, {1000, 10000, 100000, 1000000, 4000000}})
    ->Unit(benchmark::kMillisecond);
