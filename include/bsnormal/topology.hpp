#pragma once
// bsnormal::Topology: what a build computes from the triangles alone, kept so that a deforming
// mesh (new positions, same triangles) gets its fields without computing it again.
//
//   const bsnormal::Topology topology(triangles, positions.size());        // once per mesh
//   auto field = bsnormal::NormalField::build({positions, triangles}, topology);   // per frame

#include <bsnormal/export.hpp>

#include <glm/vec3.hpp>

#include <cstddef>
#include <memory>
#include <span>

namespace bsnormal {

namespace detail {
struct PreparedTopology;  // defined in the library only
}

/// The connectivity of one triangle list over a number of vertices: which faces share each edge,
/// and which corners meet across edges that two faces share with opposite windings (the smooth
/// fans wherever all those edges are smooth). Immutable (nothing in it changes after
/// construction, no cache is filled later); copies share it, and any number of threads may build
/// from one Topology at once. NormalField::build(mesh, topology, options) gives the field
/// NormalField::build(mesh, options) gives, bit for bit, for every method and option, without
/// validating the triangles or computing their edges again, nor their fans where every such edge
/// is smooth at the new positions (docs/method.md, "The parallel build and refits").
class BSNORMAL_API Topology {
public:
    /// Copies `triangles` (12 bytes a face, to check that later meshes have the same ones),
    /// groups their half-edges by edge and their corners into those fans, with up to `threads`
    /// threads (Options::threads' meaning: 0 = all hardware threads); about 82 bytes a face in all
    /// on a closed mesh. Throws Error, as NormalField::build does, when a triangle
    /// indexes a vertex >= vertexCount (naming the lowest such triangle) or there are more than
    /// 2^32 - 1 triangles.
    Topology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads = 1);

    /// No triangles over no vertices: only an empty mesh may be built with it.
    Topology() noexcept;

    std::size_t faceCount() const noexcept;
    std::size_t vertexCount() const noexcept;
    /// Heap bytes held (the triangles' copy, the edge tables and the fans), excluding sizeof(*this).
    std::size_t memoryBytes() const noexcept;

private:
    friend class NormalField;
    std::shared_ptr<const detail::PreparedTopology> prepared_;
};

}  // namespace bsnormal
