#include "metrics.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace bsnormal::suite {
namespace {

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

glm::dvec3 corner(const Mesh& mesh, std::uint32_t f, int k) { return glm::dvec3(mesh.positions[mesh.triangles[f][k]]); }

glm::dvec3 pointAt(const Mesh& mesh, std::uint32_t f, const double w[3]) {
    return w[0] * corner(mesh, f, 0) + w[1] * corner(mesh, f, 1) + w[2] * corner(mesh, f, 2);
}

glm::dvec3 faceNormal(const Mesh& mesh, std::uint32_t f) {
    return glm::normalize(glm::cross(corner(mesh, f, 1) - corner(mesh, f, 0), corner(mesh, f, 2) - corner(mesh, f, 0)));
}

// Barycentric weights of the point at parameter t along side s of edge e, moved by `inward`
// (a length) perpendicular to the edge into the face.
void edgeWeights(const Mesh& mesh, const EdgeSides& e, int s, double t, double inward, double w[3]) {
    const std::uint32_t f = e.face[s];
    const int from = e.from[s], to = e.to[s], third = 3 - from - to;
    const glm::dvec3 a = corner(mesh, f, from), b = corner(mesh, f, to), c = corner(mesh, f, third);
    // Height of the third corner above the edge: moving `inward` takes weight inward / height.
    const glm::dvec3 ab = b - a;
    const double height = glm::length(glm::cross(ab, c - a)) / glm::length(ab);
    const double wc = inward / height;
    // Keep the foot of the perpendicular at parameter t: the third corner's own foot is at
    // parameter tc along the edge.
    const double tc = glm::dot(c - a, ab) / glm::dot(ab, ab);
    w[third] = wc;
    w[to] = t - wc * tc;
    w[from] = 1.0 - w[to] - w[third];
}

using Field = std::function<glm::dvec3(std::uint32_t, const double w[3])>;

double kink(const Mesh& mesh, std::span<const EdgeSides> edges, const Field& field, double fraction) {
    double sum = 0.0;
    for (const EdgeSides& e : edges) {
        const double length = glm::length(corner(mesh, e.face[0], e.to[0]) - corner(mesh, e.face[0], e.from[0]));
        const double step = fraction * length;
        double edgeSum = 0.0;
        for (double t : {0.25, 0.5, 0.75}) {
            glm::dvec3 derivative(0.0);
            for (int s = 0; s < 2; ++s) {
                glm::dvec3 n[3];
                for (int i = 0; i < 3; ++i) {
                    double w[3];
                    edgeWeights(mesh, e, s, t, i * step, w);
                    n[i] = glm::normalize(field(e.face[s], w));
                }
                derivative += (-3.0 * n[0] + 4.0 * n[1] - n[2]) / (2.0 * step);
            }
            edgeSum += glm::length(derivative);
        }
        sum += edgeSum / 3.0;
    }
    return edges.empty() ? 0.0 : sum / double(edges.size());
}

Field fieldOf(const Evaluator& evaluate) {
    return [&evaluate](std::uint32_t f, const double w[3]) {
        return glm::dvec3(evaluate(f, glm::vec2(float(w[1]), float(w[2]))));
    };
}

}  // namespace

std::vector<bsnormal::Hit> uniformFaceHits(std::size_t faceCount, std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::uint32_t> face(0, static_cast<std::uint32_t>(faceCount - 1));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<bsnormal::Hit> hits(count);
    for (bsnormal::Hit& h : hits) {
        float u = unit(rng), v = unit(rng);
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;  // folded into the triangle: still uniform
        h = {face(rng), {u, v}};
    }
    return hits;
}

std::vector<SurfaceHit> sampleHits(const Mesh& mesh, std::span<const std::uint32_t> faces, std::size_t count,
                            std::uint64_t seed) {
    std::vector<std::uint32_t> all;
    if (faces.empty()) {
        all.resize(mesh.triangles.size());
        for (std::uint32_t f = 0; f < all.size(); ++f) all[f] = f;
        faces = all;
    }
    std::vector<double> cumulative;
    double total = 0.0;
    for (std::uint32_t f : faces) {
        total += 0.5 * glm::length(glm::cross(corner(mesh, f, 1) - corner(mesh, f, 0), corner(mesh, f, 2) - corner(mesh, f, 0)));
        cumulative.push_back(total);
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<SurfaceHit> hits;
    hits.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t index = std::min<std::size_t>(
            faces.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) - cumulative.begin());
        // Uniform in the triangle: fold the unit square.
        float u = float(unit(rng)), v = float(unit(rng));
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        const std::uint32_t f = faces[index];
        const double w[3] = {1.0 - double(u) - double(v), double(u), double(v)};
        hits.push_back({f, {u, v}, pointAt(mesh, f, w)});
    }
    return hits;
}

std::vector<glm::dvec3> truthAt(std::span<const SurfaceHit> hits, const std::function<glm::dvec3(const glm::dvec3&)>& truth) {
    std::vector<glm::dvec3> truths;
    truths.reserve(hits.size());
    for (const SurfaceHit& h : hits) truths.push_back(truth(h.point));
    return truths;
}

ErrorStats angularError(std::span<const SurfaceHit> hits, const Evaluator& evaluate, std::span<const glm::dvec3> truths) {
    std::vector<double> errors;
    errors.reserve(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i)
        errors.push_back(degreesBetween(glm::dvec3(evaluate(hits[i].face, hits[i].barycentric)), truths[i]));
    ErrorStats stats;
    if (errors.empty()) return stats;
    double sum = 0.0;
    for (double e : errors) sum += e;
    stats.mean = sum / double(errors.size());
    const std::size_t p95 = std::min(errors.size() - 1, std::size_t(0.95 * double(errors.size())));
    std::nth_element(errors.begin(), errors.begin() + std::ptrdiff_t(p95), errors.end());
    stats.p95 = errors[p95];
    stats.max = *std::max_element(errors.begin(), errors.end());
    return stats;
}

std::vector<EdgeSides> sharedEdges(const Mesh& mesh) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::uint32_t, int>>> byEdge;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
            byEdge[std::minmax(a, b)].emplace_back(f, k);
        }
    std::vector<EdgeSides> edges;
    for (const auto& [key, sides] : byEdge) {
        if (sides.size() != 2) continue;
        EdgeSides e{};
        for (int s = 0; s < 2; ++s) {
            const auto [f, k] = sides[s];
            const bool forward = mesh.triangles[f][k] == key.first;
            e.face[s] = f;
            e.from[s] = forward ? k : (k + 1) % 3;
            e.to[s] = forward ? (k + 1) % 3 : k;
        }
        edges.push_back(e);
    }
    return edges;
}

bool joins(const NormalField& field, const EdgeSides& e) {
    return e.consistent() && field.vertexNormal(e.face[0], e.from[0]) == field.vertexNormal(e.face[1], e.from[1]) &&
           field.vertexNormal(e.face[0], e.to[0]) == field.vertexNormal(e.face[1], e.to[1]);
}

std::vector<EdgeSides> joinedEdges(std::span<const EdgeSides> edges, const NormalField& field) {
    std::vector<EdgeSides> joined;
    for (const EdgeSides& e : edges)
        if (joins(field, e)) joined.push_back(e);
    return joined;
}

std::vector<EdgeSides> smoothEdges(const Mesh& mesh, std::span<const std::uint32_t> faces, float creaseDegrees) {
    std::vector<bool> included(mesh.triangles.size(), faces.empty());
    for (std::uint32_t f : faces) included[f] = true;
    std::vector<EdgeSides> edges;
    for (const EdgeSides& e : sharedEdges(mesh))
        if (e.consistent() && included[e.face[0]] && included[e.face[1]] &&
            degreesBetween(faceNormal(mesh, e.face[0]), faceNormal(mesh, e.face[1])) <= creaseDegrees)
            edges.push_back(e);
    return edges;
}

double continuityJump(const Mesh& mesh, std::span<const EdgeSides> edges, const Evaluator& evaluate, int samples) {
    double worst = 0.0;
    for (const EdgeSides& e : edges)
        for (int i = 0; i < samples; ++i) {
            const double t = double(i) / double(samples - 1);
            glm::dvec3 n[2];
            for (int s = 0; s < 2; ++s) {
                double w[3];
                edgeWeights(mesh, e, s, t, 0.0, w);
                n[s] = glm::dvec3(evaluate(e.face[s], glm::vec2(float(w[1]), float(w[2]))));
            }
            worst = std::max(worst, degreesBetween(n[0], n[1]));
        }
    return worst;
}

double vertexSpread(const Mesh& mesh, std::span<const EdgeSides> edges, const Evaluator& evaluate) {
    // A vertex counts when every edge around it is smooth: its edge count equals its smooth-edge count.
    std::map<std::uint32_t, int> incidentEdges, smooth;
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> seen;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (!seen[std::minmax(t[k], t[(k + 1) % 3])]) {
                seen[std::minmax(t[k], t[(k + 1) % 3])] = true;
                ++incidentEdges[t[k]];
                ++incidentEdges[t[(k + 1) % 3]];
            }
    for (const EdgeSides& e : edges) {
        ++smooth[mesh.triangles[e.face[0]][e.from[0]]];
        ++smooth[mesh.triangles[e.face[0]][e.to[0]]];
    }
    std::map<std::uint32_t, std::vector<glm::dvec3>> atVertex;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.triangles[f][k];
            if (smooth[v] != incidentEdges[v]) continue;
            const glm::vec2 at = k == 0 ? glm::vec2(0.0f) : (k == 1 ? glm::vec2(1.0f, 0.0f) : glm::vec2(0.0f, 1.0f));
            atVertex[v].emplace_back(evaluate(f, at));
        }
    double worst = 0.0;
    for (const auto& [v, normals] : atVertex)
        for (std::size_t i = 1; i < normals.size(); ++i) worst = std::max(worst, degreesBetween(normals[0], normals[i]));
    return worst;
}

double crossEdgeKink(const Mesh& mesh, std::span<const EdgeSides> edges, const Evaluator& evaluate, double step) {
    return kink(mesh, edges, fieldOf(evaluate), step);
}

double crossEdgeKink(const Mesh& mesh, std::span<const EdgeSides> edges,
                     const std::function<glm::dvec3(const glm::dvec3&)>& truth, double step) {
    return kink(mesh, edges, [&](std::uint32_t f, const double w[3]) { return truth(pointAt(mesh, f, w)); }, step);
}

}  // namespace bsnormal::suite
