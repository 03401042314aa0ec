// bsn-prototypes: the prototype fields of tools/prototypes/ (docs/prototypes.md) on the coarse
// real assets of data/realasset/, against the same truth and metrics as bsn-realasset
// (tools/suite/real_assets.hpp, docs/evaluation.md section 4), through the suite's Evaluator.
// Two regimes: "angle" (vertex normals computed by the library, angle-weighted) and "baked" (the
// *_baked.obj file's normals). Beside the prototypes it measures the library's Phong, PN and
// BSpline on the same hits. One CSV row per mesh x regime x construction; scripts/report-prototypes.sh
// turns them into docs/generated/prototypes.md. With --analytic, the analytic suite instead
// (tools/suite/families.hpp, the four regimes of bsn-report): one row per surface x resolution x
// regime x construction, beside the library's Phong, PN, BSpline and Cubic.
//
//   bsn-prototypes [--data DIR] [--hits N] [--seed S] [--only NAME] [--variants a,b,...] [--out FILE.csv] [--held-out]
// (--held-out: the held-out meshes of data/holdout/ instead, to validate what was chosen on the others)
//   bsn-prototypes --analytic [--hits N] [--only FAMILY] [--variants a,b,...] [--out FILE.csv]

#include <bsnormal/bsnormal.hpp>

#include "families.hpp"
#include "metrics.hpp"
#include "prototypes.hpp"
#include "regimes.hpp"
#include "real_assets.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

using namespace bsnormal;

namespace {

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    const std::size_t i = std::min(values.size() - 1, std::size_t(q * double(values.size())));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(i), values.end());
    return values[i];
}

struct Figures {
    double mean = 0, p95 = 0, p99 = 0, max = 0, kink = 0, c0 = 0, corner = 0, vsLibPN = 0;
};

// The figures of bsn-realasset's CSV for any evaluator: error over the clean hits, kink over the
// smooth edges at the crease angle, C0 gap over the joined edges; plus the largest angle to the
// vertex normals at the corners and to the library's PN over the hits.
Figures measure(const Mesh& mesh, const suite::Evaluator& evaluate, const suite::RealSample& sample, float crease,
                const NormalField& libPN, std::span<const suite::EdgeSides> joined) {
    Figures r;
    std::vector<double> errors;
    double sum = 0.0;
    for (std::size_t i = 0; i < sample.hits.size(); ++i) {
        const suite::SurfaceHit& h = sample.hits[i];
        const glm::dvec3 n(evaluate(h.face, h.barycentric));
        r.vsLibPN = std::max(r.vsLibPN, degreesBetween(n, glm::dvec3(libPN.evaluateNormal(h.face, h.barycentric))));
        if (!sample.kinds[i].clean()) continue;
        const double e = degreesBetween(n, sample.truths[i]);
        errors.push_back(e);
        sum += e;
    }
    if (!errors.empty()) {
        r.mean = sum / double(errors.size());
        r.max = *std::max_element(errors.begin(), errors.end());
        r.p95 = quantile(errors, 0.95);
        r.p99 = quantile(errors, 0.99);
    }
    r.kink = suite::crossEdgeKink(mesh, suite::smoothEdges(mesh, {}, crease), evaluate);
    r.c0 = suite::continuityJump(mesh, joined, evaluate);
    const glm::vec2 corners[3] = {{0, 0}, {1, 0}, {0, 1}};
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
        const glm::uvec3 t = mesh.triangles[f];
        const glm::dvec3 p0(mesh.positions[t[0]]), p1(mesh.positions[t[1]]), p2(mesh.positions[t[2]]);
        const glm::dvec3 faceNormal = glm::cross(p1 - p0, p2 - p0);
        for (int k = 0; k < 3; ++k) {
            // Where the vertex normal is below the face, the hemisphere rule lifts it (every method).
            const glm::dvec3 n(libPN.vertexNormal(f, k));
            if (glm::dot(n, faceNormal) > 0.0)
                r.corner = std::max(r.corner, degreesBetween(glm::dvec3(evaluate(f, corners[k])), n));
        }
    }
    return r;
}

// The analytic suite: every family whose name contains `only` (all when empty), both resolutions,
// every regime; error as bsn-report measures it (suite::angularError, all hits of the smooth part),
// kink over the smooth edges.
void runAnalytic(std::FILE* out, const std::vector<prototypes::Variant>& variants, std::size_t hitCount,
                 const std::string& only) {
    std::fprintf(out, "family,surface,level,faces,regime,construction,mean_deg,p95_deg,max_deg,kink,truth_kink,fit_residual_median,inconsistency_median\n");
    for (const suite::Family& family : suite::analyticFamilies()) {
        if (!only.empty() && family.name.find(only) == std::string::npos) continue;
        for (int level = 0; level < 2; ++level) {
            const suite::Surface surface = family.at(level);
            const Mesh& mesh = surface.mesh;
            const auto hits = suite::sampleHits(mesh, surface.smoothFaces, hitCount, 1 + level);
            const auto truths = suite::truthAt(hits, surface.trueNormal);
            const auto edges = suite::smoothEdges(mesh, surface.smoothFaces, surface.creaseAngleDegrees);
            const double truthKink = suite::crossEdgeKink(mesh, edges, surface.trueNormal);
            for (const suite::Regime& regime : suite::kRegimes) {
                const MeshView view = regime.supplied ? mesh.view() : mesh.viewWithoutNormals();
                const Options base{Method::PN, regime.weighting, surface.creaseAngleDegrees};
                const NormalField libPN = NormalField::build(view, base);
                auto row = [&](const std::string& construction, const suite::Evaluator& evaluate, double residual,
                               double inconsistency = 0.0) {
                    const suite::ErrorStats e = suite::angularError(hits, evaluate, truths);
                    std::fprintf(out, "%s,%s,%d,%zu,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.4g\n", family.name.c_str(),
                                 surface.name.c_str(), level, mesh.triangles.size(), regime.name, construction.c_str(),
                                 e.mean, e.p95, e.max, suite::crossEdgeKink(mesh, edges, evaluate), truthKink, residual,
                                 inconsistency);
                    std::fflush(out);
                };
                for (const auto& [label, method] : {std::pair{"lib-phong", Method::Phong}, {"lib-pn", Method::PN},
                                                    {"lib-bspline", Method::BSpline}, {"lib-cubic", Method::Cubic}}) {
                    Options o = base;
                    o.method = method;
                    const NormalField field = NormalField::build(view, o);
                    row(label, [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); }, 0.0);
                }
                for (const prototypes::Variant& v : variants) {
                    const prototypes::PrototypeField field(mesh, libPN, v, surface.creaseAngleDegrees);
                    row(v.name, [&](std::uint32_t f, glm::vec2 b) { return glm::vec3(field.evaluate(f, glm::dvec2(b))); },
                        field.medianFitResidual(), field.medianInconsistency());
                }
            }
            std::fprintf(stderr, "bsn-prototypes: %s\n", surface.name.c_str());
        }
    }
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::filesystem::path data = "data";
    std::size_t hitCount = 100000;
    std::uint64_t seed = 1;
    std::string only, variantList;
    bool analytic = false, heldOut = false;
    const char* outPath = "prototypes.csv";
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--data" && i + 1 < argc) data = argv[++i];
        else if (arg == "--hits" && i + 1 < argc) hitCount = std::strtoul(argv[++i], nullptr, 10);
        else if (arg == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
        else if (arg == "--only" && i + 1 < argc) only = argv[++i];
        else if (arg == "--variants" && i + 1 < argc) variantList = argv[++i];
        else if (arg == "--out" && i + 1 < argc) outPath = argv[++i];
        else if (arg == "--analytic") analytic = true;
        else if (arg == "--held-out") heldOut = true;
        else {
            std::printf("usage: bsn-prototypes [--data DIR (default: data)] [--hits N (default 100000)] [--seed S (default 1)]\n"
                        "                      [--only NAME (a family, e.g. spot, or a mesh, e.g. spot_500)]\n"
                        "                      [--variants a,b,... (default: all; see --list; x:key=value;... a variant of the library's Cubic, see prototypes.hpp)] [--out FILE.csv (default prototypes.csv)]\n"
                        "                      [--held-out (data/holdout's meshes instead of data/realasset's)]\n"
                        "       bsn-prototypes --analytic [--hits N] [--only FAMILY (part of its name)] [--variants ...] [--out FILE.csv]\n"
                        "       bsn-prototypes --list\n");
            if (arg == "--list") {
                for (const prototypes::Variant& v : prototypes::standardVariants()) std::printf("%s\n", v.name.c_str());
                return 0;
            }
            return arg == "--help" ? 0 : 2;
        }
    }
    std::vector<prototypes::Variant> variants;
    for (const prototypes::Variant& v : prototypes::standardVariants())
        if (variantList.empty() || std::ranges::count(split(variantList), v.name)) variants.push_back(v);
    for (const std::string& name : split(variantList))
        if (name.starts_with("x:")) {
            std::optional<prototypes::Variant> v = prototypes::parseVariant(name);
            if (!v) {
                std::fprintf(stderr, "bsn-prototypes: cannot read variant %s\n", name.c_str());
                return 2;
            }
            variants.push_back(*v);
        }

    std::FILE* out = std::fopen(outPath, "w");
    if (!out) {
        std::fprintf(stderr, "bsn-prototypes: cannot write %s\n", outPath);
        return 1;
    }
    if (analytic) {
        runAnalytic(out, variants, hitCount, only);
        std::fclose(out);
        return 0;
    }
    std::fprintf(out, "family,mesh,faces,crease_deg,regime,construction,clean,mean_deg,p95_deg,p99_deg,max_deg,kink,"
                      "c0_joined_deg,corner_max_deg,vs_lib_pn_max_deg,fit_residual,c0_raw_deg,fit_residual_median,inconsistency_median\n");
    try {
        for (const suite::RealAssetFamily& family : heldOut ? suite::heldOutFamilies() : suite::realAssetFamilies()) {
            if (!family.selected(only)) continue;
            const suite::DenseReference dense(data / "meshes" / (family.sourceName() + ".obj"), family.creaseDegrees);
            for (int size : family.sizes) {
                if (!family.selected(only, size)) continue;
                const std::string name = family.meshName(size);
                const auto t0 = std::chrono::steady_clock::now();
                const suite::CoarseAsset asset = suite::loadCoarseAsset(data / family.folder, family.name, size);
                const suite::RealSample sample = suite::sampleRealAsset(asset.computed, dense, hitCount, seed);
                for (const bool baked : {false, true}) {
                    const Mesh& m = baked ? asset.baked : asset.computed;
                    const MeshView view = baked ? m.view() : m.viewWithoutNormals();
                    const Options base{Method::PN, VertexWeighting::Angle, family.creaseDegrees};
                    const NormalField libPN = NormalField::build(view, base);
                    const std::vector<suite::EdgeSides> joined = suite::joinedEdges(suite::sharedEdges(m), libPN);
                    auto row = [&](const std::string& construction, const suite::Evaluator& evaluate, double residual,
                                   const prototypes::PrototypeField* proto = nullptr) {
                        const Figures r = measure(m, evaluate, sample, family.creaseDegrees, libPN, joined);
                        // The prototype's own C0 gap before the hemisphere rule, in double: nine points per joined edge.
                        double raw = 0.0;
                        if (proto)
                            for (const suite::EdgeSides& e : joined)
                                for (int i = 1; i <= 9; ++i) {
                                    glm::dvec3 side[2];
                                    for (int s = 0; s < 2; ++s) {
                                        double w[3] = {0, 0, 0};
                                        w[e.from[s]] = 1.0 - 0.1 * i;
                                        w[e.to[s]] = 0.1 * i;
                                        side[s] = proto->evaluateRaw(e.face[s], {w[1], w[2]});
                                    }
                                    raw = std::max(raw, degreesBetween(side[0], side[1]));
                                }
                        std::fprintf(out, "%s,%s,%zu,%g,%s,%s,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3g,%.3g,%.4g,%.3g,%.4g,%.4g\n",
                                     family.name.c_str(), name.c_str(), m.triangles.size(), double(family.creaseDegrees),
                                     baked ? "baked" : "angle", construction.c_str(), sample.clean, r.mean, r.p95, r.p99,
                                     r.max, r.kink, r.c0, r.corner, r.vsLibPN, residual, raw,
                                     proto ? proto->medianFitResidual() : 0.0, proto ? proto->medianInconsistency() : 0.0);
                        std::fflush(out);
                    };
                    for (const auto& [label, method] :
                         {std::pair{"lib-phong", Method::Phong}, {"lib-pn", Method::PN}, {"lib-bspline", Method::BSpline}}) {
                        Options o = base;
                        o.method = method;
                        const NormalField field = NormalField::build(view, o);
                        row(label, [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); }, 0.0);
                    }
                    for (const prototypes::Variant& v : variants) {
                        const prototypes::PrototypeField field(m, libPN, v, family.creaseDegrees);
                        row(v.name,
                            [&](std::uint32_t f, glm::vec2 b) { return glm::vec3(field.evaluate(f, glm::dvec2(b))); },
                            field.meanFitResidual(), &field);
                    }
                }
                std::fprintf(stderr, "bsn-prototypes: %s: %zu hits (%zu clean), %.1f s\n", name.c_str(), sample.hits.size(),
                             sample.clean, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bsn-prototypes: %s\n", e.what());
        std::fclose(out);
        return 1;
    }
    std::fclose(out);
    return 0;
}
