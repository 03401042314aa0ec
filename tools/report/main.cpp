// bsn-report: the speed-against-error suite. For every analytic surface at two resolutions, every
// vertex-normal regime and every method, writes one CSV row of error, continuity, smoothness,
// cost and memory (docs/evaluation.md explains the columns; scripts/report.py turns them into tables
// and the plot).
//
//   bsn-report [--hits N] [--rounds R] [--out FILE.csv] [--quick]

#include <bsnormal/bsnormal.hpp>

#include "eval/kernels.hpp"  // internal: which instruction set the kernels use
#include "families.hpp"
#include "loop_subdivision.hpp"
#include "metrics.hpp"
#include "names.hpp"
#include "regimes.hpp"
#include "surfaces.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace bsnormal;
using Clock = std::chrono::steady_clock;

namespace {

using suite::Family;

using suite::Regime;
using suite::kRegimes;

template <class F>
double medianNanoseconds(int rounds, F&& run) {
    std::vector<double> times;
    for (int r = 0; r < rounds; ++r) {
        const auto t0 = Clock::now();
        run();
        times.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
    }
    std::nth_element(times.begin(), times.begin() + std::ptrdiff_t(times.size() / 2), times.end());
    return times[times.size() / 2];
}

// Evaluation time per hit: all hits of the case, in sampling order (scattered over the faces).
// What the metrics need of one mesh whatever the method: its smooth edges, the hits on it (also
// as evaluateNormal takes them, for timing), the truth at the hits and the truth's own kink.
struct Sampled {
    std::vector<suite::EdgeSides> edges;
    std::vector<suite::SurfaceHit> hits;
    std::vector<Hit> plainHits;
    std::vector<glm::dvec3> truths;
    double truthKink = 0.0;
};

Sampled sample(const Mesh& mesh, std::span<const std::uint32_t> smoothFaces, float crease, std::size_t hitCount,
               std::uint64_t seed, const std::function<glm::dvec3(const glm::dvec3&)>& truth) {
    Sampled s;
    s.edges = suite::smoothEdges(mesh, smoothFaces, crease);
    s.hits = suite::sampleHits(mesh, smoothFaces, hitCount, seed);
    s.plainHits.reserve(s.hits.size());
    for (const suite::SurfaceHit& h : s.hits) s.plainHits.push_back({h.face, h.barycentric});
    s.truths = suite::truthAt(s.hits, truth);
    s.truthKink = suite::crossEdgeKink(mesh, s.edges, truth);
    return s;
}

double evaluationNanoseconds(const NormalField& field, std::span<const Hit> hits, int rounds) {
    volatile float sink = 0.0f;
    const double total = medianNanoseconds(rounds, [&] {
        glm::vec3 sum(0.0f);
        for (const Hit& h : hits) sum += field.evaluateNormal(h.face, h.barycentric);
        sink = sink + sum.x;
    });
    return total / double(hits.size());
}

struct Row {
    std::string family, surface;
    int level = 0;
    std::size_t faces = 0;
    const char* regime = "";
    std::string method;
    suite::ErrorStats error;
    double c0 = 0.0, spread = 0.0, kink = 0.0, truthKink = 0.0;
    double nsPerEval = 0.0, buildNsPerFace = 0.0, bytesPerFace = 0.0;
    std::size_t hits = 0;
    bool irregular = false;
};

void writeRow(std::FILE* out, const Row& r) {
    std::fprintf(out, "%s,%s,%d,%zu,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%d\n", r.family.c_str(),
                 r.surface.c_str(), r.level, r.faces, r.regime, r.method.c_str(), r.error.mean, r.error.p95, r.error.max,
                 r.c0, r.spread, r.kink, r.truthKink, r.nsPerEval, r.buildNsPerFace, r.bytesPerFace, r.hits,
                 r.irregular ? 1 : 0);
    std::fflush(out);
}

// Everything measured on one sampled mesh with one field.
void measure(Row& row, const Mesh& mesh, const Sampled& sampled, const NormalField& field, int rounds) {
    const suite::Evaluator evaluate = [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); };
    row.error = suite::angularError(sampled.hits, evaluate, sampled.truths);
    row.c0 = suite::continuityJump(mesh, sampled.edges, evaluate);
    row.spread = suite::vertexSpread(mesh, sampled.edges, evaluate);
    row.kink = suite::crossEdgeKink(mesh, sampled.edges, evaluate);
    row.truthKink = sampled.truthKink;
    row.hits = sampled.hits.size();
    row.nsPerEval = evaluationNanoseconds(field, sampled.plainHits, rounds);
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t hitCount = 200000;
    int rounds = 7;
    const char* outPath = "suite.csv";
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--hits" && i + 1 < argc) hitCount = std::strtoul(argv[++i], nullptr, 10);
        else if (arg == "--rounds" && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
        else if (arg == "--out" && i + 1 < argc) outPath = argv[++i];
        else if (arg == "--quick") hitCount = 2000, rounds = 1;
        else if (arg == "--instruction-set") {
            std::printf("%s\n", detail::toString(detail::bestInstructionSet()));
            return 0;
        }
        else {
            std::printf("usage: bsn-report [--hits N (default 200000)] [--rounds R (default 7)] [--out FILE.csv] [--quick]\n"
                        "       bsn-report --instruction-set   (the evaluation kernels this machine uses)\n"
                        "Writes one CSV row per surface x resolution x regime x method.\n");
            return arg == "--help" ? 0 : 2;
        }
    }
    std::FILE* out = std::fopen(outPath, "w");
    if (!out) {
        std::fprintf(stderr, "bsn-report: cannot write %s\n", outPath);
        return 1;
    }
    std::fprintf(out, "family,surface,level,faces,regime,method,mean_deg,p95_deg,max_deg,c0_deg,spread_deg,kink,truth_kink,"
                      "ns_per_eval,build_ns_per_face,bytes_per_face,hits,irregular\n");

    for (const Family& family : suite::analyticFamilies())
        for (int level = 0; level < 2; ++level) {
            const suite::Surface surface = family.at(level);
            std::fprintf(stderr, "bsn-report: %s (%zu faces)\n", surface.name.c_str(), surface.mesh.triangles.size());
            const Sampled sampled = sample(surface.mesh, surface.smoothFaces, surface.creaseAngleDegrees, hitCount,
                                           1 + level, surface.trueNormal);
            // Loop subdivision x K of this surface (none for creased ones, see below), sampled once
            // for all regimes: subdivision does not depend on the vertex weighting.
            std::vector<Sampled> fineSampled(3);
            Row base;
            base.family = family.name;
            base.surface = surface.name;
            base.level = level;
            base.faces = surface.mesh.triangles.size();
            base.irregular = family.irregular;
            const double faces = double(base.faces);

            for (const Regime& regime : kRegimes) {
                const MeshView view = regime.supplied ? surface.mesh.view() : surface.mesh.viewWithoutNormals();
                for (Method method : {Method::Flat, Method::Phong, Method::BSpline, Method::PN, Method::Cubic}) {
                    // Flat ignores vertex normals: measured once, with the default weighting.
                    if (method == Method::Flat && (regime.supplied || regime.weighting != Options{}.weighting)) continue;
                    const Options options{method, regime.weighting, surface.creaseAngleDegrees};
                    NormalField field;
                    const double build = medianNanoseconds(std::max(3, rounds), [&] { field = NormalField::build(view, options); });
                    Row row = base;
                    row.regime = method == Method::Flat ? "any" : regime.name;
                    row.method = suite::lowerName(method);
                    measure(row, surface.mesh, sampled, field, rounds);
                    row.buildNsPerFace = build / faces;
                    row.bytesPerFace = double(field.memoryBytes()) / faces;
                    writeRow(out, row);
                }
                // The seed paper's subdivision baseline: Loop x K, then Phong on the finer mesh.
                // Not for surfaces with creases (the cone): Loop rounds them off, and no part of
                // the finer mesh corresponds to the analytic smooth part any more.
                if (regime.supplied || !surface.smoothFaces.empty()) continue;
                for (int k = 1; k <= 2; ++k) {
                    suite::Subdivided fine;
                    NormalField field;
                    const double build = medianNanoseconds(std::max(3, rounds / 2), [&] {
                        fine = suite::loopSubdivide(surface.mesh, k);
                        field = NormalField::build(fine.mesh.view(), {Method::Phong, regime.weighting, surface.creaseAngleDegrees});
                    });
                    Sampled& fineSample = fineSampled[k];
                    if (fineSample.hits.empty())
                        fineSample = sample(fine.mesh, {}, surface.creaseAngleDegrees, hitCount, 100 + k, surface.trueNormal);
                    Row row = base;
                    row.regime = regime.name;
                    row.method = "loop" + std::to_string(k);
                    measure(row, fine.mesh, fineSample, field, rounds);
                    row.buildNsPerFace = build / faces;
                    // What the renderer holds beyond the coarse mesh: the finer mesh and its field.
                    row.bytesPerFace = double(field.memoryBytes() + fine.mesh.positions.size() * sizeof(glm::vec3) +
                                              fine.mesh.triangles.size() * sizeof(glm::uvec3)) / faces;
                    writeRow(out, row);
                }
            }
        }
    std::fclose(out);
    return 0;
}
