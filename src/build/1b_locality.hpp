#pragma once
// Step 1b, Method::Cubic and Phong: a cache-friendly internal order for meshes whose faces and
// vertices come in no spatial order (docs/method.md, section 13, "Locality order"). Every later
// step gathers per-vertex and per-face data through the triangles; on an incoherent mesh of
// millions of faces each of those reads misses the cache. The build then runs on a renumbered
// copy (faces in Morton order of their first vertices, vertices in order of first use) and its
// records are put back at the caller's faces.

#include "common/buffer.hpp"
#include "eval/records.hpp"

#include <bsnormal/mesh_view.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace bsnormal::detail {

/// Below this many faces a mesh is never reordered: shuffled tori of 1K-16K faces built as fast
/// reordered as not (their arrays stay in the caches), at 64K reordered 1.3x faster.
inline constexpr std::size_t kLocalityFewestFaces = std::size_t(1) << 14;
/// Consecutive faces whose first vertices lie further apart than this (in vertex indices: 48 KB
/// of positions) jump: their data share no cache lines, nor likely pages.
inline constexpr std::uint32_t kLocalityWindow = 4096;

/// Whether the build reorders the mesh: at least kLocalityFewestFaces faces, and more than a
/// quarter of the consecutive faces jump. From the triangles alone, in one pass: the same answer
/// for a build and a refit of the same triangles, and for any thread count. A grid, a scan or a
/// file written in any traversal order jumps only at the ends of its rows or strips.
bool wantsLocalityOrder(std::span<const glm::uvec3> triangles, unsigned threads = 1);

/// A mesh renumbered: internal face i is the caller's face callerFace[i]; its corners in the
/// caller's order, its vertices renamed by first use (the unused ones last, in the caller's order).
struct LocalityOrder {
    Buffer<std::uint32_t> callerFace;
    Buffer<glm::uvec3> triangles;
    Buffer<glm::vec3> positions, normals;

    MeshView view() const { return {positions, triangles, normals}; }
    /// Frees the renumbered mesh, keeping callerFace (what restoreCallerOrder reads).
    void releaseMesh();
};

/// The faces sorted by the Morton code of their first vertex (10 bits an axis over the bounding
/// cube of the positions), equal codes in the caller's order (a stable radix sort: the order is a
/// function of the mesh alone, not of `threads`).
LocalityOrder localityOrder(const MeshView& mesh, unsigned threads = 1);

/// A Cubic or Phong field built on the renumbered mesh, its clamped faces' list (and Cubic's
/// records; Phong's are built at the caller's faces) moved to the caller's face numbers.
void restoreCallerOrder(FieldStorage& storage, std::span<const std::uint32_t> callerFace, unsigned threads = 1);

}  // namespace bsnormal::detail
