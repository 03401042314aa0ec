// bsn-seams: what Options::seams (SamePositions against None) changes on meshes with seams (docs/method.md, section 2,
// "Seams"). Per mesh and method, with the option off and on: the largest C0 gap over the seam
// edges (edges of the joined topology whose faces the arrays split), the mean error against the
// analytic normal where there is one (at 45 points a face), the mean kink over every
// smooth edge of the joined topology (suite::crossEdgeKink), the build time without the option
// and what the option's step (the seam topology) adds to it, as the share of the two medians
// over the rounds, run alternately.
//   bsn-seams [--data DIR (default: data)] [--rounds R (default 7)]
// Meshes: data/meshes/teapot.obj as stored (its patch seams), and icosphere levels 4 and 6, the
// UV sphere 64x32 and data/meshes bunny.obj and spot.obj cut along the plane x = mean x (every
// vertex used on both sides copied, bit for bit: a texture seam); icosphere level 6 uncut too, for
// what the option costs where there is nothing to join.

#include "build/2_topology.hpp"
#include "metrics.hpp"
#include "surfaces.hpp"

#include <bsnormal/bsnormal.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numbers>
#include <set>
#include <span>
#include <utility>
#include <string>
#include <vector>

using namespace bsnormal;

namespace {

Mesh splitAtMeanX(const Mesh& welded) {
    double mean = 0.0;
    for (const glm::vec3& p : welded.positions) mean += double(p.x);
    mean /= double(welded.positions.size());
    auto right = [&](const glm::uvec3& t) {
        return double(welded.positions[t[0]].x) + double(welded.positions[t[1]].x) + double(welded.positions[t[2]].x) > 3.0 * mean;
    };
    Mesh split = welded;
    split.normals.clear();
    std::vector<int> side(welded.positions.size(), 0);
    for (const glm::uvec3& t : welded.triangles)
        for (int k = 0; k < 3; ++k) side[t[k]] |= right(t) ? 2 : 1;
    std::vector<std::uint32_t> copy(welded.positions.size(), 0);
    for (std::uint32_t v = 0; v < welded.positions.size(); ++v)
        if (side[v] == 3) {
            copy[v] = std::uint32_t(split.positions.size());
            split.positions.push_back(welded.positions[v]);
        }
    for (glm::uvec3& t : split.triangles)
        if (right(t))
            for (int k = 0; k < 3; ++k)
                if (side[t[k]] == 3) t[k] = copy[t[k]];
    return split;
}

double buildSeconds(const Mesh& mesh, const Options& options) {
    const auto start = std::chrono::steady_clock::now();
    const NormalField field = NormalField::build(mesh.viewWithoutNormals(), options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return field.faceCount() == mesh.triangles.size() ? seconds : 0.0;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

using Truth = std::function<glm::dvec3(const glm::dvec3&)>;

// Mean angle (degrees) between the field and the analytic normal at the points (i, j) / 8 of
// the faces where the truth holds (all when `faces` is empty; the cone: its side faces).
double meanError(const NormalField& field, const Mesh& mesh, const Truth& truth, std::span<const std::uint32_t> faces) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (int i = 0; i <= 8; ++i)
            for (int j = 0; i + j <= 8; ++j) {
                if (!faces.empty() && std::find(faces.begin(), faces.end(), f) == faces.end()) continue;
                const glm::vec2 b(float(i) / 8.0f, float(j) / 8.0f);
                const glm::uvec3 t = mesh.triangles[f];
                const glm::dvec3 p = (1.0 - double(b.x) - double(b.y)) * glm::dvec3(mesh.positions[t[0]]) +
                                     double(b.x) * glm::dvec3(mesh.positions[t[1]]) + double(b.y) * glm::dvec3(mesh.positions[t[2]]);
                const glm::dvec3 n(field.evaluateNormal(f, b)), truthNormal = truth(p);
                sum += std::atan2(glm::length(glm::cross(n, truthNormal)), glm::dot(n, truthNormal)) * 180.0 / std::numbers::pi;
                ++count;
            }
    return sum / double(count);
}

void measure(const std::string& name, const Mesh& split, int rounds, const Truth& truth = {}, float crease = 180.0f,
             std::span<const std::uint32_t> truthFaces = {}) {
    Mesh joined = split;
    joined.normals.clear();
    if (const auto t = detail::joinSeams(split.positions, split.triangles, {}); !t.empty())
        joined.triangles.assign(t.begin(), t.end());
    const std::vector<suite::EdgeSides> smooth = suite::smoothEdges(joined, {}, crease);
    // Seam edges: smooth in the joined topology, not an edge of two faces in the split arrays.
    std::set<std::pair<std::uint32_t, std::uint32_t>> splitPairs;
    for (const suite::EdgeSides& s : suite::sharedEdges(split)) splitPairs.insert(std::minmax(s.face[0], s.face[1]));
    std::vector<suite::EdgeSides> seam;
    for (const suite::EdgeSides& e : smooth)
        if (!splitPairs.count(std::minmax(e.face[0], e.face[1]))) seam.push_back(e);
    for (const Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
        double c0[2], kink[2], error[2] = {0.0, 0.0};
        // The option's own step (detail::joinSeams) against the whole build without it, alternating:
        // a share of two medians is steadier on a loaded machine than the ratio of two builds.
        std::vector<double> join, build;
        for (int round = 0; round < rounds; ++round) {
            Options options;
            options.method = method;
            options.creaseAngleDegrees = crease;
            options.seams = SeamJoining::None;
            build.push_back(buildSeconds(split, options));
            const auto start = std::chrono::steady_clock::now();
            const auto t = detail::joinSeams(split.positions, split.triangles, {});
            join.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        }
        for (int on = 0; on < 2; ++on) {
            Options options;
            options.method = method;
            options.creaseAngleDegrees = crease;
            options.seams = on == 1 ? SeamJoining::SamePositions : SeamJoining::None;
            const NormalField field = NormalField::build(split.viewWithoutNormals(), options);
            const suite::Evaluator evaluate = [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); };
            c0[on] = suite::continuityJump(joined, seam, evaluate);
            kink[on] = suite::crossEdgeKink(joined, smooth, evaluate);
            if (truth) error[on] = meanError(field, split, truth, truthFaces);
        }
        std::printf("%s,%zu,%zu,%s,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.3g,%.3f\n", name.c_str(), split.triangles.size(), seam.size(),
                    std::string(toString(method)).c_str(), c0[0], c0[1], kink[0], kink[1], error[0], error[1], 1e3 * median(build), median(join) / median(build));
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::filesystem::path data = "data";
    int rounds = 7;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--data" && i + 1 < argc) data = argv[++i];
        else if (arg == "--rounds" && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
        else {
            std::printf("usage: bsn-seams [--data DIR (default: data)] [--rounds R (default 7)]\n");
            return arg == "--help" ? 0 : 2;
        }
    }
    std::printf("mesh,faces,seam_edges,method,c0_seam_off_deg,c0_seam_on_deg,kink_off,kink_on,error_off_deg,error_on_deg,build_off_ms,join_share_of_build\n");
    measure("teapot.obj (patch seams)", loadMesh(data / "meshes" / "teapot.obj", {.keepNormals = false}), rounds);
    const Truth sphere = [](const glm::dvec3& p) { return glm::normalize(p); };
    measure("icosphere 4 cut", splitAtMeanX(suite::icosphere(4).mesh), rounds, sphere);
    // Larger, for the build time: with a seam, and without any (the option's cost alone).
    measure("icosphere 6 cut", splitAtMeanX(suite::icosphere(6).mesh), rounds, sphere);
    measure("icosphere 6 (no seam)", suite::icosphere(6).mesh, rounds, sphere);
    const suite::Surface cone = suite::cone(32);
    measure("cone 32 (apex split)", cone.mesh, rounds, cone.trueNormal, cone.creaseAngleDegrees, cone.smoothFaces);
    measure("UV sphere 64x32 cut", splitAtMeanX(suite::uvSphere(64, 32).mesh), rounds, sphere);
    for (const char* file : {"bunny.obj", "spot.obj"})
        measure(std::string(file) + " cut", splitAtMeanX(loadMesh(data / "meshes" / file, {.keepNormals = false})), rounds);
    return 0;
}
