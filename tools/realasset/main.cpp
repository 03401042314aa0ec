// bsn-realasset: the methods on the coarse real assets of data/realasset/ and the held-out ones of
// data/holdout/, measured against their dense originals in data/meshes/ (truth: data/realasset/README.md and docs/evaluation.md,
// section 4). For every coarse mesh, every vertex-normal regime (computed with uniform, area or
// angle weighting; baked: the *_baked.obj file's own normals) and every method, writes one CSV
// row (its `set` column: realasset or holdout); scripts/report.py turns them into the real-asset
// sections of docs/generated/results.md.
//
//   bsn-realasset [--data DIR] [--hits N] [--seed S] [--rounds R] [--only NAME] [--out FILE.csv]

#include <bsnormal/bsnormal.hpp>

#include "names.hpp"
#include "real_assets.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

using namespace bsnormal;

namespace {

struct Regime {
    const char* name;
    bool baked;
    VertexWeighting weighting;
};
constexpr Regime kRegimes[] = {{"uniform", false, VertexWeighting::Uniform},
                               {"area", false, VertexWeighting::Area},
                               {"angle", false, VertexWeighting::Angle},
                               {"baked", true, VertexWeighting::Angle}};

}  // namespace

int main(int argc, char** argv) {
    std::filesystem::path data = "data";
    std::size_t hitCount = 200000;
    std::uint64_t seed = 1;
    int rounds = 3;
    std::string only;
    const char* outPath = "realasset.csv";
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--data" && i + 1 < argc) data = argv[++i];
        else if (arg == "--hits" && i + 1 < argc) hitCount = std::strtoul(argv[++i], nullptr, 10);
        else if (arg == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
        else if (arg == "--rounds" && i + 1 < argc) rounds = std::max(0, std::atoi(argv[++i]));
        else if (arg == "--only" && i + 1 < argc) only = argv[++i];
        else if (arg == "--out" && i + 1 < argc) outPath = argv[++i];
        else {
            std::printf("usage: bsn-realasset [--data DIR (default: data)] [--hits N (default 200000)] [--seed S (default 1)]\n"
                        "                     [--rounds R (timing rounds, default 3; 0: no timing)] [--only NAME (one family,\n"
                        "                     e.g. spot, or one mesh, e.g. spot_500)] [--out FILE.csv (default realasset.csv)]\n"
                        "Reads DIR/meshes/SOURCE.obj and DIR/realasset/NAME_F[_baked].obj (held out: DIR/holdout/); writes one\n"
                        "CSV row per coarse mesh x regime x method.\n");
            return arg == "--help" ? 0 : 2;
        }
    }
    std::FILE* out = std::fopen(outPath, "w");
    if (!out) {
        std::fprintf(stderr, "bsn-realasset: cannot write %s\n", outPath);
        return 1;
    }
    std::fprintf(out, "family,mesh,faces,crease_deg,regime,method,hits,clean,far_side,near_crease,mean_deg,p95_deg,p99_deg,"
                      "max_deg,kink,truth_kink,c0_joined_deg,unjoined_share,worst_faces,ns_per_hit,frame_residual,bytes_per_face,set,"
                      "kink_joined,kink_fine\n");
    try {
        std::vector<suite::RealAssetFamily> families = suite::realAssetFamilies();
        for (suite::RealAssetFamily& family : suite::heldOutFamilies()) families.push_back(std::move(family));
        for (const suite::RealAssetFamily& family : families) {
            if (!family.selected(only)) continue;
            const auto t0 = std::chrono::steady_clock::now();
            const suite::DenseReference dense(data / "meshes" / (family.sourceName() + ".obj"), family.creaseDegrees);
            for (int size : family.sizes) {
                if (!family.selected(only, size)) continue;
                const std::string mesh = family.meshName(size);
                const suite::CoarseAsset asset = suite::loadCoarseAsset(data / family.folder, family.name, size);
                const double residual = suite::frameResidual(asset.computed, dense);
                const suite::RealSample sample = suite::sampleRealAsset(asset.computed, dense, hitCount, seed);
                const double truthKink[2] = {suite::realTruthKink(asset.computed, dense, family.creaseDegrees),
                                             suite::realTruthKink(asset.baked, dense, family.creaseDegrees)};
                for (const Regime& regime : kRegimes)
                    for (Method method : {Method::Flat, Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
                        // Flat ignores vertex normals: measured once, on the positions-only file.
                        if (method == Method::Flat && (regime.baked || regime.weighting != VertexWeighting::Angle)) continue;
                        const Mesh& m = regime.baked ? asset.baked : asset.computed;
                        const NormalField field = NormalField::build(
                            regime.baked ? m.view() : m.viewWithoutNormals(), {method, regime.weighting, family.creaseDegrees});
                        const suite::RealFigures r = suite::measureRealField(m, field, sample, family.creaseDegrees, rounds);
                        std::string worst;
                        for (const auto& [face, error] : r.worstFaces) {
                            char cell[48];
                            std::snprintf(cell, sizeof cell, "%s%u:%.3g", worst.empty() ? "" : ";", face, error);
                            worst += cell;
                        }
                        std::fprintf(out, "%s,%s,%zu,%g,%s,%s,%zu,%zu,%zu,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%.4g,%.3g,%.4g,%s,%.6g,%.6g\n",
                                     family.name.c_str(), mesh.c_str(), m.triangles.size(), double(family.creaseDegrees),
                                     method == Method::Flat ? "any" : regime.name, suite::lowerName(method).c_str(),
                                     sample.hits.size(), sample.clean, sample.farSide, sample.nearCrease, r.mean, r.p95,
                                     r.p99, r.max, r.kink, truthKink[regime.baked ? 1 : 0], r.c0Joined, r.unjoinedShare,
                                     worst.c_str(), r.nsPerHit, residual,
                                     double(field.memoryBytes()) / double(m.triangles.size()), family.folder.c_str(), r.kinkJoined, r.kinkFine);
                        std::fflush(out);
                    }
                std::fprintf(stderr, "bsn-realasset: %s: %zu hits (%zu far side, %zu near a crease), frame residual %.2g, %.1f s\n",
                             mesh.c_str(), sample.hits.size(), sample.farSide, sample.nearCrease, residual,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bsn-realasset: %s\n", e.what());
        std::fclose(out);
        return 1;
    }
    std::fclose(out);
    return 0;
}
