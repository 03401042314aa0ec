#pragma once
// Helpers shared by the tests: angles, edge lists, barycentric sampling.

#include "metrics.hpp"

#include <bsnormal/bsnormal.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace bsnormal::test {

/// Every method, in enumeration order: the tests that hold for all of them loop over this.
inline constexpr Method kMethods[] = {Method::Flat, Method::Phong, Method::BSpline, Method::PN, Method::Cubic};

/// Angle between two directions in degrees, computed in double with atan2 (accurate near 0).
inline double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

/// A face's unit geometric normal (counter-clockwise side), in double; zero for a face with no
/// normal of its own (its cross product vanishes to within 1e-12 of its first edge squared).
inline glm::dvec3 faceNormal(const Mesh& mesh, std::uint32_t f) {
    const glm::uvec3 t = mesh.triangles[f];
    const glm::dvec3 p0(mesh.positions[t[0]]), p1(mesh.positions[t[1]]), p2(mesh.positions[t[2]]);
    const glm::dvec3 c = glm::cross(p1 - p0, p2 - p0);
    const double length = glm::length(c);
    return length > 1e-12 * glm::dot(p1 - p0, p1 - p0) ? c / length : glm::dvec3(0.0);
}

/// Barycentric (u, v) of corner k of a face: the weights of its second and third vertex.
inline glm::vec2 cornerBarycentric(int k) {
    return k == 0 ? glm::vec2(0.0f) : (k == 1 ? glm::vec2(1.0f, 0.0f) : glm::vec2(0.0f, 1.0f));
}

/// Barycentric (u, v) of the point with weight t of corner `to` and 1 - t of corner `from`.
inline glm::vec2 edgeBarycentric(int from, int to, float t) {
    float w[3] = {0.0f, 0.0f, 0.0f};
    w[from] = 1.0f - t;
    w[to] = t;
    return {w[1], w[2]};
}

/// A regular grid of barycentrics over the closed triangle, vertices and edges included.
inline std::vector<glm::vec2> closedTriangleGrid(int n) {
    std::vector<glm::vec2> points;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) points.emplace_back(float(i) / n, float(j) / n);
    return points;
}

using suite::isUnit;  // the suite's check, which the fuzzers use too

/// The mesh with its vertices and its faces in random order, seeded (files are not in memory
/// order): face i of the copy is the mesh's face faceOf[i] (when given), its corners in the same
/// order.
inline Mesh shuffled(const Mesh& mesh, std::uint64_t seed, std::vector<std::uint32_t>* faceOf = nullptr) {
    std::mt19937_64 random(seed);
    std::vector<std::uint32_t> newIndex(mesh.positions.size());
    std::iota(newIndex.begin(), newIndex.end(), 0u);
    std::shuffle(newIndex.begin(), newIndex.end(), random);
    std::vector<std::uint32_t> order(mesh.triangles.size());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), random);
    Mesh out;
    out.positions.resize(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) out.positions[newIndex[v]] = mesh.positions[v];
    if (!mesh.normals.empty()) {
        out.normals.resize(mesh.normals.size());
        for (std::size_t v = 0; v < mesh.normals.size(); ++v) out.normals[newIndex[v]] = mesh.normals[v];
    }
    for (const std::uint32_t f : order) {
        const glm::uvec3& t = mesh.triangles[f];
        out.triangles.emplace_back(newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]);
    }
    if (faceOf) *faceOf = std::move(order);
    return out;
}

}  // namespace bsnormal::test
