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

}  // namespace bsnormal::test
