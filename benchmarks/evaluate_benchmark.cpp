// evaluateNormal per method over prepared hits, random and coherent, beside a hand-written inline
// Phong over indexed vertex normals (what a renderer would otherwise write), and
// evaluateNormalDerivatives per method beside it.
//
// Counter ns_per_eval: wall time of one evaluation. Compare methods within one run only.

#include "benchmark_meshes.hpp"

#include <benchmark/benchmark.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <map>
#include <string>

using namespace bsnormal;
using namespace bsnormal::bench;

namespace {

constexpr std::size_t kHits = 1 << 20;

enum Order { kRandom, kCoherent };

const std::vector<Hit>& hitsFor(std::size_t faces, Order order) {
    static std::map<std::pair<std::size_t, int>, std::vector<Hit>> cache;
    auto& hits = cache[{faces, order}];
    if (hits.empty()) hits = order == kRandom ? randomHits(faces, kHits) : coherentHits(faces, kHits);
    return hits;
}

void report(benchmark::State& state, std::size_t perIteration) {
    state.SetItemsProcessed(std::int64_t(state.iterations() * perIteration));
    state.counters["ns_per_eval"] = benchmark::Counter(
        double(state.iterations()) * double(perIteration), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Evaluate(benchmark::State& state, Method method) {
    const auto order = static_cast<Order>(state.range(0));
    const NormalField& field = fieldFor(method, std::size_t(state.range(1)));
    const std::vector<Hit>& hits = hitsFor(field.faceCount(), order);
    for (auto _ : state) {
        glm::vec3 sum(0.0f);
        for (const Hit& h : hits) sum += field.evaluateNormal(h.face, h.barycentric);
        benchmark::DoNotOptimize(sum);
    }
    state.counters["faces"] = double(field.faceCount());
    state.counters["bytes_per_face"] = double(field.memoryBytes()) / double(field.faceCount());
    report(state, hits.size());
}

// evaluateNormals over the same hits: no call per hit.
void BM_EvaluateBatch(benchmark::State& state, Method method) {
    const auto order = static_cast<Order>(state.range(0));
    const NormalField& field = fieldFor(method, std::size_t(state.range(1)));
    const std::vector<Hit>& hits = hitsFor(field.faceCount(), order);
    std::vector<glm::vec3> normals(hits.size());
    for (auto _ : state) {
        field.evaluateNormals(hits, normals);
        benchmark::DoNotOptimize(normals.data());
        benchmark::ClobberMemory();
    }
    state.counters["faces"] = double(field.faceCount());
    report(state, hits.size());
}

// evaluateNormalDerivatives over the same hits: the normal and its two derivatives, beside
// BM_Evaluate's normal alone.
void BM_EvaluateDerivatives(benchmark::State& state, Method method) {
    const auto order = static_cast<Order>(state.range(0));
    const NormalField& field = fieldFor(method, std::size_t(state.range(1)));
    const std::vector<Hit>& hits = hitsFor(field.faceCount(), order);
    for (auto _ : state) {
        glm::vec3 sum(0.0f);
        for (const Hit& h : hits) {
            const NormalDerivatives d = field.evaluateNormalDerivatives(h.face, h.barycentric);
            sum += d.normal + d.dndu + d.dndv;
        }
        benchmark::DoNotOptimize(sum);
    }
    state.counters["faces"] = double(field.faceCount());
    report(state, hits.size());
}

// evaluateNormalDerivatives over a batch of hits.
void BM_EvaluateDerivativesBatch(benchmark::State& state, Method method) {
    const auto order = static_cast<Order>(state.range(0));
    const NormalField& field = fieldFor(method, std::size_t(state.range(1)));
    const std::vector<Hit>& hits = hitsFor(field.faceCount(), order);
    std::vector<NormalDerivatives> out(hits.size());
    for (auto _ : state) {
        field.evaluateNormalDerivatives(hits, out);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["faces"] = double(field.faceCount());
    report(state, hits.size());
}

// What a user writes without bsnormal: indexed vertex normals, blended and normalized inline.
void BM_InlinePhong(benchmark::State& state) {
    const auto order = static_cast<Order>(state.range(0));
    const Mesh& mesh = torusWithFaces(std::size_t(state.range(1)));
    std::vector<glm::vec3> normals(mesh.positions.size(), glm::vec3(0.0f));
    for (const auto& t : mesh.triangles) {
        const glm::vec3 n = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
        for (int k = 0; k < 3; ++k) normals[t[k]] += n;
    }
    for (auto& n : normals) n = glm::normalize(n);
    const std::vector<Hit>& hits = hitsFor(mesh.triangles.size(), order);
    const glm::uvec3* triangles = mesh.triangles.data();
    const glm::vec3* vn = normals.data();
    for (auto _ : state) {
        glm::vec3 sum(0.0f);
        for (const Hit& h : hits) {
            const glm::uvec3 t = triangles[h.face];
            const float u = h.barycentric.x, v = h.barycentric.y;
            const glm::vec3 n = (1.0f - u - v) * vn[t[0]] + u * vn[t[1]] + v * vn[t[2]];
            sum += n * (1.0f / std::sqrt(glm::dot(n, n)));
        }
        benchmark::DoNotOptimize(sum);
    }
    state.counters["faces"] = double(mesh.triangles.size());
    report(state, hits.size());
}

// Run names: "BM_Evaluate/BSpline/coherent:1/faces:50000" (runName),
// "BM_InlinePhong/coherent:1/faces:50000".
void evaluateSizes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"coherent", "faces"});
    for (int order : {kRandom, kCoherent})
        for (std::int64_t faces : {1000, 10000, 50000, 100000, 1000000}) b->Args({order, faces});
    b->Unit(benchmark::kMillisecond);
}

// The derivatives at the two sizes results.md compares them at: coherent over 50K faces, random
// over 1M.
void derivativeSizes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"coherent", "faces"});
    for (int order : {kRandom, kCoherent})
        for (std::int64_t faces : {50000, 1000000}) b->Args({order, faces});
    b->Unit(benchmark::kMillisecond);
}

[[maybe_unused]] const bool registered = [] {
    for (Method m : kMethods)
        benchmark::RegisterBenchmark(runName("BM_Evaluate", m).c_str(), BM_Evaluate, m)
            ->Apply(evaluateSizes);
    for (Method m : kMethods)
        benchmark::RegisterBenchmark(runName("BM_EvaluateBatch", m).c_str(), BM_EvaluateBatch, m)
            ->Apply(evaluateSizes);
    for (Method m : kMethods)
        benchmark::RegisterBenchmark(runName("BM_EvaluateDerivatives", m).c_str(), BM_EvaluateDerivatives, m)
            ->Apply(derivativeSizes);
    for (Method m : kMethods)
        benchmark::RegisterBenchmark(runName("BM_EvaluateDerivativesBatch", m).c_str(), BM_EvaluateDerivativesBatch, m)
            ->Apply(derivativeSizes);
    benchmark::RegisterBenchmark("BM_InlinePhong", BM_InlinePhong)->Apply(evaluateSizes);
    return true;
}();

}  // namespace
