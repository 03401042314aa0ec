// Topology, the facade of build/pipeline.cpp's prepareTopology: what a refit reuses.

#include <bsnormal/error.hpp>
#include <bsnormal/topology.hpp>

#include "build/pipeline.hpp"
#include "common/parallel.hpp"

#include <cstdint>
#include <limits>
#include <string>

namespace bsnormal {

Topology::Topology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads) {
    if (triangles.size() > std::numeric_limits<std::uint32_t>::max())
        throw Error("bsnormal: the mesh has " + std::to_string(triangles.size()) +
                    " triangles; at most 4294967295 are supported");
    prepared_ = std::make_shared<const detail::PreparedTopology>(
        detail::prepareTopology(triangles, vertexCount, detail::resolveThreads(threads)));
}

Topology::Topology() noexcept = default;

std::size_t Topology::faceCount() const noexcept { return prepared_ ? prepared_->triangles.size() : 0; }
std::size_t Topology::vertexCount() const noexcept { return prepared_ ? prepared_->vertexCount : 0; }
std::size_t Topology::memoryBytes() const noexcept { return prepared_ ? prepared_->memoryBytes() : 0; }

}  // namespace bsnormal
