// Topology, the facade of build/pipeline.cpp's prepareTopology: what a refit reuses.

#include <bsnormal/topology.hpp>

#include "build/pipeline.hpp"
#include "common/parallel.hpp"

namespace bsnormal {

Topology::Topology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads) {
    prepared_ = std::make_shared<const detail::PreparedTopology>(
        detail::prepareTopology(triangles, vertexCount, detail::resolveThreads(threads)));
}

Topology::Topology() noexcept = default;

std::size_t Topology::faceCount() const noexcept { return prepared_ ? prepared_->triangles.size() : 0; }
std::size_t Topology::vertexCount() const noexcept { return prepared_ ? prepared_->vertexCount : 0; }
std::size_t Topology::memoryBytes() const noexcept { return prepared_ ? prepared_->memoryBytes() : 0; }

}  // namespace bsnormal
