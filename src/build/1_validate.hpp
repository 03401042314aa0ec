#pragma once
// Step 1 of a build: reject what cannot be used, naming the culprit.

#include <bsnormal/mesh_view.hpp>
#include <bsnormal/options.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <span>

namespace bsnormal::detail {

/// Throws Error for the bad inputs listed at NormalField::build; returns normally otherwise.
/// `checkTriangles` false skips the triangles' indices (a refit checked them once).
void validate(const MeshView& mesh, const Options& options, bool checkTriangles = true);

/// Error when there are more triangles than 32-bit face indices can name (2^32 - 1).
void validateTriangleCount(std::size_t count);

/// The triangle part of validate: their count (validateTriangleCount), every index below
/// vertexCount, else Error naming the lowest triangle. What a refit (bsnormal::Topology) checks
/// once for all its builds.
void validateTriangles(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads);

}  // namespace bsnormal::detail
