#include "real_assets.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace bsnormal::suite {
namespace {

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

glm::dvec3 corner(const Mesh& mesh, std::uint32_t f, int k) { return glm::dvec3(mesh.positions[mesh.triangles[f][k]]); }

glm::dvec3 faceNormal(const Mesh& mesh, std::uint32_t f) {
    return glm::normalize(glm::cross(corner(mesh, f, 1) - corner(mesh, f, 0), corner(mesh, f, 2) - corner(mesh, f, 0)));
}

// The value at position floor(q n) of the sorted values (docs/evaluation.md 2.3), n > 0.
double quantile(std::vector<double>& values, double q) {
    const std::size_t i = std::min(values.size() - 1, std::size_t(q * double(values.size())));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(i), values.end());
    return values[i];
}

}  // namespace

Frame unitDiagonalFrame(const Mesh& mesh) {
    BoxTree::Box box;
    for (const glm::vec3& p : mesh.positions) box.add(glm::dvec3(p));
    Frame frame;
    frame.centre = 0.5 * (box.lo + box.hi);
    frame.scale = 1.0 / glm::length(box.hi - box.lo);
    return frame;
}

namespace {

std::vector<glm::dvec3> framed(const Mesh& mesh, const Frame& frame) {
    std::vector<glm::dvec3> out;
    out.reserve(mesh.positions.size());
    for (const glm::vec3& p : mesh.positions) out.push_back(frame.apply(glm::dvec3(p)));
    return out;
}

Mesh loadDense(const std::filesystem::path& path) {
    LoadOptions options;
    options.weldDistance = 0.0f;
    options.keepNormals = false;
    return loadMesh(path, options);
}

}  // namespace

DenseReference::DenseReference(const std::filesystem::path& path, float creaseDegrees)
    : DenseReference(loadDense(path), creaseDegrees) {}

DenseReference::DenseReference(Mesh original, float creaseDegrees)
    : frame_(unitDiagonalFrame(original)), tree_(framed(original, frame_), original.triangles) {
    mesh_.triangles = std::move(original.triangles);
    for (const glm::dvec3& p : tree_.positions()) mesh_.positions.emplace_back(p);
    const NormalField field =
        NormalField::build(mesh_.viewWithoutNormals(), {Method::Phong, VertexWeighting::Angle, creaseDegrees});
    cornerNormals_.resize(3 * mesh_.triangles.size());
    for (std::uint32_t f = 0; f < mesh_.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) cornerNormals_[3 * f + k] = glm::dvec3(field.vertexNormal(f, k));

    // Creases: shared edges whose faces' normals (double, in the frame) differ by more than the
    // crease angle.
    const std::vector<glm::dvec3>& positions = tree_.positions();
    auto normalOf = [&](std::uint32_t f) {
        const glm::uvec3& t = mesh_.triangles[f];
        return glm::normalize(glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]));
    };
    std::vector<BoxTree::Box> boxes;
    if (creaseDegrees < 180.0f)
        for (const EdgeSides& e : sharedEdges(mesh_))
            if (degreesBetween(normalOf(e.face[0]), normalOf(e.face[1])) > double(creaseDegrees)) {
                const glm::uvec3& t = mesh_.triangles[e.face[0]];
                creases_.emplace_back(positions[t[e.from[0]]], positions[t[e.to[0]]]);
                boxes.emplace_back();
                boxes.back().add(creases_.back().first);
                boxes.back().add(creases_.back().second);
            }
    creaseTree_ = BoxTree(boxes);
    boxes.assign(positions.size(), {});
    for (std::size_t v = 0; v < positions.size(); ++v) boxes[v].add(positions[v]);
    vertexTree_ = BoxTree(boxes);
}

DenseTruth DenseReference::truth(const glm::dvec3& p) const {
    const TriangleTree::Nearest n = tree_.nearest(p);
    const glm::dvec3 normal = n.at.weights[0] * cornerNormal(n.triangle, 0) + n.at.weights[1] * cornerNormal(n.triangle, 1) +
                              n.at.weights[2] * cornerNormal(n.triangle, 2);
    return {glm::normalize(normal), n.at.point, n.triangle, std::sqrt(n.at.distanceSquared)};
}

double DenseReference::creaseDistance(const glm::dvec3& p) const {
    double best = 0.0;
    creaseTree_.nearest(p, [&](std::uint32_t i) { return segmentDistanceSquared(p, creases_[i].first, creases_[i].second); },
                        best);
    return std::sqrt(best);
}

double DenseReference::vertexDistance(const glm::dvec3& p, std::uint32_t* vertex) const {
    double best = 0.0;
    const std::vector<glm::dvec3>& positions = tree_.positions();
    const std::uint32_t v = vertexTree_.nearest(
        p, [&](std::uint32_t i) { return glm::dot(p - positions[i], p - positions[i]); }, best);
    if (vertex) *vertex = v;
    return std::sqrt(best);
}

double frameResidual(const Mesh& coarse, const DenseReference& dense) {
    double worst = 0.0;
    for (const glm::vec3& p : coarse.positions) worst = std::max(worst, dense.vertexDistance(glm::dvec3(p)));
    return worst;
}

RealSample sampleRealAsset(const Mesh& coarse, const DenseReference& dense, std::size_t count, std::uint64_t seed) {
    RealSample s;
    s.hits = sampleHits(coarse, {}, count, seed);
    s.truths.reserve(s.hits.size());
    s.kinds.reserve(s.hits.size());
    for (const SurfaceHit& h : s.hits) {
        const DenseTruth t = dense.truth(h.point);
        HitKinds k;
        k.farSide = glm::dot(t.normal, faceNormal(coarse, h.face)) < 0.0;  // more than 90 degrees
        k.nearCrease = dense.creaseCount() > 0 && dense.creaseDistance(h.point) <= kNearCreaseDistance;
        s.farSide += k.farSide;
        s.nearCrease += k.nearCrease;
        s.clean += k.clean();
        s.truths.push_back(t.normal);
        s.kinds.push_back(k);
    }
    return s;
}

RealFigures measureRealField(const Mesh& mesh, const NormalField& field, const RealSample& sample, float creaseDegrees,
                             int rounds, int worst) {
    RealFigures r;
    const Evaluator evaluate = [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); };

    // Error over the clean hits, overall and per face.
    std::vector<double> errors;
    errors.reserve(sample.clean);
    std::vector<double> faceSum(mesh.triangles.size(), 0.0);
    std::vector<std::size_t> faceCount(mesh.triangles.size(), 0);
    double sum = 0.0;
    for (std::size_t i = 0; i < sample.hits.size(); ++i) {
        if (!sample.kinds[i].clean()) continue;
        const SurfaceHit& h = sample.hits[i];
        const double e = degreesBetween(glm::dvec3(field.evaluateNormal(h.face, h.barycentric)), sample.truths[i]);
        errors.push_back(e);
        sum += e;
        faceSum[h.face] += e;
        ++faceCount[h.face];
    }
    if (!errors.empty()) {
        r.mean = sum / double(errors.size());
        r.max = *std::max_element(errors.begin(), errors.end());
        r.p99 = quantile(errors, 0.99);
        r.p95 = quantile(errors, 0.95);
    }
    std::vector<std::pair<std::uint32_t, double>> faces;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        if (faceCount[f] >= 5) faces.emplace_back(f, faceSum[f] / double(faceCount[f]));
    std::sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    faces.resize(std::min(faces.size(), std::size_t(std::max(0, worst))));
    r.worstFaces = std::move(faces);

    const std::vector<EdgeSides> smooth = smoothEdges(mesh, {}, creaseDegrees);
    r.kink = crossEdgeKink(mesh, smooth, evaluate);
    // Apart: the smooth edges the field joins, without those the fold rule cut (docs/method.md,
    // section 2, "Folds"), where the field is not continuous and much of the cubic's kink is.
    r.kinkJoined = crossEdgeKink(mesh, joinedEdges(smooth, field), evaluate);
    // The same edges with a quarter of the step: the difference's own error, of order step^2, falls
    // where a jump of the derivative stays, which shows how much of a figure is which.
    r.kinkFine = crossEdgeKink(mesh, smooth, evaluate, kKinkStep / 4.0);

    // Continuity over the edges the field joins: both faces give the same vertex normal at both ends.
    const std::vector<EdgeSides> shared = sharedEdges(mesh);
    const std::vector<EdgeSides> joined = joinedEdges(shared, field);
    const auto manifold = std::size_t(std::count_if(shared.begin(), shared.end(), [](const EdgeSides& e) { return e.consistent(); }));
    r.c0Joined = continuityJump(mesh, joined, evaluate);
    r.unjoinedShare = manifold == 0 ? 0.0 : double(manifold - joined.size()) / double(manifold);

    if (rounds > 0 && !sample.hits.empty()) {
        std::vector<double> times;
        volatile float sink = 0.0f;
        for (int round = 0; round < rounds; ++round) {
            const auto t0 = std::chrono::steady_clock::now();
            glm::vec3 acc(0.0f);
            for (const SurfaceHit& h : sample.hits) acc += field.evaluateNormal(h.face, h.barycentric);
            sink = sink + acc.x;
            times.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
        }
        r.nsPerHit = quantile(times, 0.5) / double(sample.hits.size());
    }
    return r;
}

double realTruthKink(const Mesh& mesh, const DenseReference& dense, float creaseDegrees) {
    return crossEdgeKink(mesh, smoothEdges(mesh, {}, creaseDegrees),
                         [&](const glm::dvec3& p) { return dense.truth(p).normal; });
}

std::vector<RealAssetFamily> realAssetFamilies() {
    return {{"armadillo", {500, 1000, 2000}, 180.0f},
            {"bunny", {500, 1000, 2000}, 180.0f},
            {"fandisk", {500, 1000, 2000}, 40.0f},
            {"spot", {500, 1000, 2000}, 180.0f},
            {"teapot", {499, 1000, 2000}, 180.0f}};
}

std::vector<RealAssetFamily> heldOutFamilies() {
    return {{"skull", {500, 1000, 2000}, 180.0f, "skull_low_resolution", "holdout"},
            {"armadillo", {250, 4000}, 180.0f, {}, "holdout"},
            {"bunny_lowres", {3000}, 180.0f, "bunny", "holdout"}};
}

CoarseAsset loadCoarseAsset(const std::filesystem::path& realAssetDir, const std::string& name, int size) {
    const std::string stem = name + "_" + std::to_string(size);
    CoarseAsset a;
    LoadOptions positionsOnly;
    positionsOnly.keepNormals = false;
    a.computed = loadMesh(realAssetDir / (stem + ".obj"), positionsOnly);
    a.baked = loadMesh(realAssetDir / (stem + "_baked.obj"));
    if (a.baked.normals.size() != a.baked.positions.size() || a.baked.triangles.size() != a.computed.triangles.size())
        throw std::runtime_error(stem + "_baked.obj: not the faces of " + stem + ".obj with one normal per vertex");
    for (std::uint32_t f = 0; f < a.computed.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k)
            if (a.computed.positions[a.computed.triangles[f][k]] != a.baked.positions[a.baked.triangles[f][k]])
                throw std::runtime_error(stem + "_baked.obj: corner " + std::to_string(k) + " of face " + std::to_string(f) +
                                         " is not where " + stem + ".obj has it");
    return a;
}

}  // namespace bsnormal::suite
