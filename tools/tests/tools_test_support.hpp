#pragma once
// Helpers shared by the tools' tests: a face's point and normal in double, and the angle the
// suite's metrics use (docs/evaluation.md, section 1).

#include <bsnormal/mesh.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace bsnormal::tools_test {

/// Angle between two directions in degrees, as atan2(|a x b|, a . b) in double.
inline double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

/// The point that face f's barycentric (u, v) names, in double: weights 1 - u - v, u, v on its corners.
inline glm::dvec3 pointOf(const Mesh& mesh, std::uint32_t f, glm::vec2 b) {
    const glm::uvec3 c = mesh.triangles[f];
    return (1.0 - double(b.x) - double(b.y)) * glm::dvec3(mesh.positions[c[0]]) +
           double(b.x) * glm::dvec3(mesh.positions[c[1]]) + double(b.y) * glm::dvec3(mesh.positions[c[2]]);
}

/// Face f's unit normal on its counter-clockwise side, in double (the face must have an area).
inline glm::dvec3 faceNormal(const Mesh& mesh, std::uint32_t f) {
    const glm::uvec3 c = mesh.triangles[f];
    const glm::dvec3 p0(mesh.positions[c[0]]), p1(mesh.positions[c[1]]), p2(mesh.positions[c[2]]);
    return glm::normalize(glm::cross(p1 - p0, p2 - p0));
}

}  // namespace bsnormal::tools_test
