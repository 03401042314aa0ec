// The build at scale (issue 13): NormalField::build per method from 1K to 4M faces (16M with
// --with-16m) on a generated torus, on the same torus with vertices and faces shuffled, and on the
// largest real meshes at hand (data/meshes/armadillo.obj, and the same Loop-subdivided 3 times when
// the tools are built); 1 thread and every hardware thread (threads:0); Embree's BVH build of the
// same mesh beside it (when Embree is found); refits; evaluation from several threads.
//
// Counters: ns_per_face (wall time of one build per face), peak_bytes_per_face (the largest heap
// the build held at once beyond the caller's arrays, the result included, counted by the
// replaced operator new below), field_bytes_per_face (memoryBytes()), and hits/s for evaluation.
//
// Memory: the torus of F faces takes 18 bytes a face (9 MB at 500K); a build peaks at the
// peak_bytes_per_face it reports (about 70 to 500 bytes a face): 4M faces need about 2 GB,
// 16M about 8 GB, hence the flag.

#include "benchmark_meshes.hpp"
#include "metrics.hpp"
#include "replace_new.hpp"
#include "surfaces.hpp"

#ifdef BSNORMAL_BENCH_LOOP
#include "loop_subdivision.hpp"
#endif
#ifdef BSNORMAL_BENCH_EMBREE
#include <embree3/rtcore.h>
#endif

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

// ---- The counting allocator: current and peak heap bytes of the whole program ------------------
namespace {

std::atomic<std::size_t> gCurrent{0}, gPeak{0};

void counted(void* p) {
    const std::size_t now = gCurrent.fetch_add(malloc_usable_size(p), std::memory_order_relaxed) + malloc_usable_size(p);
    std::size_t peak = gPeak.load(std::memory_order_relaxed);
    while (now > peak && !gPeak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
    }
}

}  // namespace

// The program's operator new and delete (replace_new.hpp) come here: malloc's usable size counted.
void* countedAllocate(std::size_t size, std::size_t alignment) noexcept {
    size = std::max<std::size_t>(size, 1);
    void* p = alignment <= alignof(std::max_align_t)
                  ? std::malloc(size)
                  : std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
    if (p) counted(p);
    return p;
}

void countedRelease(void* p) noexcept {
    if (!p) return;
    gCurrent.fetch_sub(malloc_usable_size(p), std::memory_order_relaxed);
    std::free(p);
}

namespace {

// Heap held now; and the peak since the last call of resetPeak.
std::size_t heapNow() { return gCurrent.load(); }
void resetPeak() { gPeak.store(gCurrent.load()); }
std::size_t peakSinceReset() { return gPeak.load(); }

}  // namespace

using namespace bsnormal;
using namespace bsnormal::bench;

namespace {

// ---- The meshes ---------------------------------------------------------------------------------

enum Layout { kGrid, kShuffled, kArmadillo, kArmadilloLoop3 };
const char* const kLayoutNames[] = {"grid", "shuffled", "armadillo", "armadillo_loop3"};

// The torus with its vertices and its faces in random order, seeded.
Mesh shuffledCopy(const Mesh& mesh) {
    std::mt19937_64 random(77);
    std::vector<std::uint32_t> to(mesh.positions.size());
    std::iota(to.begin(), to.end(), 0u);
    std::shuffle(to.begin(), to.end(), random);
    Mesh out;
    out.positions.resize(mesh.positions.size());
    for (std::size_t v = 0; v < to.size(); ++v) out.positions[to[v]] = mesh.positions[v];
    out.triangles.reserve(mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles) out.triangles.emplace_back(to[t[0]], to[t[1]], to[t[2]]);
    std::shuffle(out.triangles.begin(), out.triangles.end(), random);
    return out;
}

const Mesh& meshFor(Layout layout, std::size_t faces) {
    static std::map<std::pair<int, std::size_t>, std::unique_ptr<Mesh>> cache;
    auto& slot = cache[{int(layout), layout >= kArmadillo ? 0 : faces}];
    if (slot) return *slot;
    switch (layout) {
    case kGrid: slot = std::make_unique<Mesh>(torusWithFaces(faces)); break;
    case kShuffled: slot = std::make_unique<Mesh>(shuffledCopy(torusWithFaces(faces))); break;
    case kArmadillo:
        slot = std::make_unique<Mesh>(loadMesh(std::string(BSNORMAL_BENCH_MESHES) + "/armadillo.obj"));
        slot->normals.clear();
        break;
    case kArmadilloLoop3:
#ifdef BSNORMAL_BENCH_LOOP
        slot = std::make_unique<Mesh>(suite::loopSubdivide(meshFor(kArmadillo, 0), 3).mesh);
#endif
        break;
    }
    return *slot;
}

void countFaces(benchmark::State& state, const Mesh& mesh) {
    const double faces = double(mesh.triangles.size());
    state.counters["faces"] = faces;
    state.counters["ns_per_face"] =
        benchmark::Counter(double(state.iterations()) * faces, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// ---- NormalField::build and refits --------------------------------------------------------------

// Wall seconds of one NormalField::build(args...), the field freed inside the timing (as a
// renderer's rebuild frees the last one).
template <class... Args>
double secondsToBuild(const Args&... args) {
    const auto start = std::chrono::steady_clock::now();
    {
        NormalField field = NormalField::build(args...);
        benchmark::DoNotOptimize(field);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Args: layout, faces, threads (0: all).
void BM_ScaleBuild(benchmark::State& state, Method method) {
    const Mesh& mesh = meshFor(Layout(state.range(0)), std::size_t(state.range(1)));
    if (mesh.triangles.empty()) return state.SkipWithError("no such mesh in this build (the Loop tools are off)");
    Options options{method};
    options.threads = unsigned(state.range(2));
    std::size_t peak = 0, fieldBytes = 0;
    for (auto _ : state) {
        const std::size_t before = heapNow();
        resetPeak();
        NormalField field = NormalField::build(mesh.view(), options);
        peak = std::max(peak, peakSinceReset() - before);
        fieldBytes = field.memoryBytes();
        benchmark::DoNotOptimize(field);
    }
    const double faces = double(mesh.triangles.size());
    countFaces(state, mesh);
    state.counters["peak_bytes_per_face"] = double(peak) / faces;
    state.counters["field_bytes_per_face"] = double(fieldBytes) / faces;
}

// The same one-thread build timed right after an identical untimed one, in the same process.
// BM_ScaleBuild's rows of millions of faces are one build a repetition, after whatever ran before
// it, and on the project's VM a first touch of memory costs much: about 2.2 ms per MB in 4 KiB
// pages, and in huge pages 1.3 ms per MB the first time, 0.06-0.2 after (docs/method.md, section
// 13). Here the build before has just used the same amount. It still faults in pages (glibc
// returns large blocks on free), but fewer (Phong, 4M faces: 4641 minor faults on a first build
// in a process, 3208 on each after). Args: layout, faces.
void BM_WarmBuild(benchmark::State& state, Method method) {
    const Mesh& mesh = meshFor(Layout(state.range(0)), std::size_t(state.range(1)));
    Options options{method};
    options.threads = 1;
    benchmark::DoNotOptimize(NormalField::build(mesh.view(), options));
    for (auto _ : state) state.SetIterationTime(secondsToBuild(mesh.view(), options));
    countFaces(state, mesh);
}

// A refit for new positions (the torus bent, alternately one way and the other), the topology
// made once outside the timing. Args: layout, faces, threads. Only the refit is timed (manual
// time); each iteration also builds the same pose afresh, untimed, just before: build_ms is that
// build's mean and refit_per_build the ratio of the sums, like against like (the same poses, the
// same process and heap, interleaved, so a drift of the machine's load moves both). A refit
// against BM_ScaleBuild's rows compares unlike things: those build the unbent torus only, in
// another run, and at 1M faces each is a single iteration of a noisy machine.
void BM_Refit(benchmark::State& state, Method method) {
    const Mesh& mesh = meshFor(Layout(state.range(0)), std::size_t(state.range(1)));
    if (mesh.triangles.empty()) return state.SkipWithError("no such mesh in this build (the Loop tools are off)");
    Options options{method};
    options.threads = unsigned(state.range(2));
    const Topology topology(mesh.triangles, mesh.positions.size(), options.threads);
    std::vector<glm::vec3> poses[2] = {mesh.positions, mesh.positions};
    for (glm::vec3& p : poses[1]) p += glm::vec3(0.1f * p.y * p.y, 0.0f, 0.05f * p.x);
    // One of each first, untimed: the first build of a run pays for memory the heap does not hold
    // yet (Cubic at 1M faces, one iteration: a fresh build timed first took 1.3-1.5x the refit of
    // the same pose right after it), so both timed calls find the heap as a refit loop leaves it.
    {
        const MeshView pose{poses[1], mesh.triangles};
        benchmark::DoNotOptimize(NormalField::build(pose, options));
        benchmark::DoNotOptimize(NormalField::build(pose, topology, options));
    }
    std::size_t peak = 0, i = 0;
    double refitSeconds = 0.0, buildSeconds = 0.0;
    for (auto _ : state) {
        const MeshView pose{poses[i++ % 2], mesh.triangles};
        buildSeconds += secondsToBuild(pose, options);
        const std::size_t before = heapNow();
        resetPeak();
        const double seconds = secondsToBuild(pose, topology, options);
        peak = std::max(peak, peakSinceReset() - before);
        refitSeconds += seconds;
        state.SetIterationTime(seconds);
    }
    countFaces(state, mesh);
    state.counters["peak_bytes_per_face"] = double(peak) / double(mesh.triangles.size());
    state.counters["topology_bytes_per_face"] = double(topology.memoryBytes()) / double(mesh.triangles.size());
    state.counters["build_ms"] = 1e3 * buildSeconds / double(state.iterations());
    state.counters["refit_per_build"] = refitSeconds / buildSeconds;
}

// The speed-up of all threads over one, like against like: each iteration builds the same mesh
// with one thread and with all, in turn (which goes first alternates), in one process and heap,
// after one untimed build of each; manual time is the all-threads build's, one_thread_ms and
// all_threads_ms the means, speed_up the ratio of the sums. BM_ScaleBuild's rows of one and all
// threads are separate runs: at 1M faces each a single build, whichever ran first paying for the
// heap's fresh pages, and a change of the machine's load between them moves one and not the other.
// Args: layout, faces.
void BM_SpeedUp(benchmark::State& state, Method method) {
    const Mesh& mesh = meshFor(Layout(state.range(0)), std::size_t(state.range(1)));
    Options one{method}, all{method};
    one.threads = 1;
    all.threads = 0;
    benchmark::DoNotOptimize(NormalField::build(mesh.view(), one));
    benchmark::DoNotOptimize(NormalField::build(mesh.view(), all));
    const auto timed = [&](const Options& options) { return secondsToBuild(mesh.view(), options); };
    double oneSeconds = 0.0, allSeconds = 0.0;
    std::size_t i = 0;
    for (auto _ : state) {
        double seconds = 0.0;
        if (i++ % 2 == 0) {
            oneSeconds += timed(one);
            seconds = timed(all);
        } else {
            seconds = timed(all);
            oneSeconds += timed(one);
        }
        allSeconds += seconds;
        state.SetIterationTime(seconds);
    }
    countFaces(state, mesh);
    state.counters["one_thread_ms"] = 1e3 * oneSeconds / double(state.iterations());
    state.counters["all_threads_ms"] = 1e3 * allSeconds / double(state.iterations());
    state.counters["speed_up"] = oneSeconds / allSeconds;
}

// ---- Embree's BVH build of the same mesh --------------------------------------------------------

#ifdef BSNORMAL_BENCH_EMBREE
RTCDevice deviceFor(unsigned threads) {
    static std::map<unsigned, RTCDevice> devices;
    RTCDevice& device = devices[threads];
    if (!device) device = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
    return device;
}

// rtcCommitScene alone is timed (default build quality), over the caller's arrays as shared
// buffers. Args: layout, faces, threads (0: Embree's all).
void BM_EmbreeBVH(benchmark::State& state) {
    const Mesh& mesh = meshFor(Layout(state.range(0)), std::size_t(state.range(1)));
    if (mesh.triangles.empty()) return state.SkipWithError("no such mesh in this build (the Loop tools are off)");
    const RTCDevice device = deviceFor(unsigned(state.range(2)));
    if (!device) return state.SkipWithError("no Embree device");
    // Embree reads 16 bytes per vertex: a padded copy, made once.
    std::vector<float> vertices(4 * mesh.positions.size() + 4, 0.0f);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) std::memcpy(&vertices[4 * v], &mesh.positions[v], 12);
    for (auto _ : state) {
        RTCScene scene = rtcNewScene(device);
        RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices.data(), 0,
                                   16, mesh.positions.size());
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.triangles.data(), 0,
                                   12, mesh.triangles.size());
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(scene, geometry);
        rtcReleaseGeometry(geometry);
        const auto start = std::chrono::steady_clock::now();
        rtcCommitScene(scene);
        const auto stop = std::chrono::steady_clock::now();
        state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
        rtcReleaseScene(scene);
    }
    countFaces(state, mesh);
}
#endif

// ---- Evaluation from several threads -------------------------------------------------------------

// One field of 1M faces; each thread evaluates its own 2^20 hits (coherent: sorted by face).
// items_per_second: hits per second of all threads together.
void BM_EvaluateThreads(benchmark::State& state, Method method) {
    static std::map<Method, std::unique_ptr<NormalField>> fields;
    static std::map<int, std::vector<Hit>> hitLists;
    static std::mutex lock;
    const bool coherent = state.range(0) != 0;
    const NormalField* field;
    const std::vector<Hit>* hits;
    {
        const std::lock_guard<std::mutex> guard(lock);
        auto& f = fields[method];
        if (!f) f = std::make_unique<NormalField>(NormalField::build(torusWithFaces(1000000).view(), {method}));
        const int key = 2 * state.thread_index() + int(coherent);
        auto& h = hitLists[key];
        if (h.empty()) {
            h = suite::uniformFaceHits(f->faceCount(), 1 << 20, 100 + std::uint64_t(state.thread_index()));
            if (coherent) std::sort(h.begin(), h.end(), [](const Hit& a, const Hit& b) { return a.face < b.face; });
        }
        field = f.get();
        hits = &h;
    }
    for (auto _ : state) {
        glm::vec3 sum(0.0f);
        for (const Hit& hit : *hits) sum += field->evaluateNormal(hit.face, hit.barycentric);
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(hits->size()));
}

// What scripts/report-scale.sh measures: the default method (Options{}.method, whose targets
// issue 13 sets), Phong (its reference) and BSpline at every size on both layouts; the other
// methods to 1M faces on the grid; the real meshes.
void registerAll(bool with16m) {
    std::vector<std::int64_t> sizes = {1000, 4000, 16000, 64000, 256000, 1000000, 4000000};
    if (with16m) sizes.push_back(16000000);
    const std::vector<std::int64_t> smaller = {1000, 16000, 256000, 1000000};
    const std::vector<std::int64_t> threads = {1, 0};
    for (const Method m : kMethods) {
        const bool main = m == Options{}.method || m == Method::BSpline || m == Method::Phong;
        benchmark::RegisterBenchmark(runName("BM_ScaleBuild", m).c_str(), BM_ScaleBuild, m)
            ->ArgNames({"layout", "faces", "threads"})
            ->ArgsProduct({main ? std::vector<std::int64_t>{kGrid, kShuffled} : std::vector<std::int64_t>{kGrid},
                           main ? sizes : smaller, threads})
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark(runName("BM_ScaleBuild", m).c_str(), BM_ScaleBuild, m)
            ->ArgNames({"layout", "faces", "threads"})
            ->ArgsProduct({main ? std::vector<std::int64_t>{kArmadillo, kArmadilloLoop3} : std::vector<std::int64_t>{kArmadillo},
                           {0}, threads})
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark(runName("BM_Refit", m).c_str(), BM_Refit, m)
            ->ArgNames({"layout", "faces", "threads"})
            ->ArgsProduct({{kGrid}, main ? std::vector<std::int64_t>{1000, 16000, 1000000} : std::vector<std::int64_t>{1000, 16000}, threads})
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime();
    }
    // The default method, whose targets issue 13 sets, and Phong, its reference.
    std::vector<Method> defaultAndPhong = {Options{}.method};
    if (Options{}.method != Method::Phong) defaultAndPhong.push_back(Method::Phong);
    // The flatness targets' sizes.
    for (const Method m : defaultAndPhong)
        benchmark::RegisterBenchmark(runName("BM_WarmBuild", m).c_str(), BM_WarmBuild, m)
            ->ArgNames({"layout", "faces"})
            ->ArgsProduct({{kGrid, kShuffled}, {1000, 1000000, 4000000}})
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime();
    // Four pairs a repetition (1M Cubic: about 15 s with the untimed pair).
    for (const Method m : defaultAndPhong)
        benchmark::RegisterBenchmark(runName("BM_SpeedUp", m).c_str(), BM_SpeedUp, m)
            ->ArgNames({"layout", "faces"})
            ->Args({kGrid, 1000000})
            ->Iterations(4)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime();
#ifdef BSNORMAL_BENCH_EMBREE
    benchmark::RegisterBenchmark("BM_EmbreeBVH", BM_EmbreeBVH)
        ->ArgNames({"layout", "faces", "threads"})
        ->ArgsProduct({{kGrid, kShuffled}, sizes, threads})
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
    benchmark::RegisterBenchmark("BM_EmbreeBVH", BM_EmbreeBVH)
        ->ArgNames({"layout", "faces", "threads"})
        ->ArgsProduct({{kArmadillo, kArmadilloLoop3}, {0}, threads})
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
#endif
    for (const Method m : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic})
        benchmark::RegisterBenchmark(runName("BM_EvaluateThreads", m).c_str(), BM_EvaluateThreads, m)
            ->ArgNames({"coherent"})
            ->Arg(0)
            ->Arg(1)
            ->ThreadRange(1, int(std::max(2u, std::thread::hardware_concurrency())))
            ->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
    // Our one flag, removed before Google Benchmark reads the rest.
    bool with16m = false;
    int kept = 1;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--with-16m") == 0) with16m = true;
        else argv[kept++] = argv[i];
    }
    argc = kept;
#ifndef BSNORMAL_BENCH_EMBREE
    std::fprintf(stderr, "bsnormal_scale_benchmarks: built without Embree: no BM_EmbreeBVH runs\n");
#endif
    registerAll(with16m);
    benchmark::AddCustomContext("default_method", std::string(toString(Options{}.method)));  // for scale_report.py
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
