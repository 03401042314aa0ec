#include "build/2_topology.hpp"

#include <algorithm>

namespace bsnormal::detail {
namespace {

// Stable counting sort of `items` by key(item) in [0, keyCount).
template <class Key>
std::vector<std::uint32_t> countingSort(const std::vector<std::uint32_t>& items, std::size_t keyCount,
                                        Key key) {
    std::vector<std::uint32_t> offset(keyCount + 1, 0);
    for (std::uint32_t item : items) ++offset[key(item) + 1];
    for (std::size_t k = 0; k < keyCount; ++k) offset[k + 1] += offset[k];
    std::vector<std::uint32_t> sorted(items.size());
    for (std::uint32_t item : items) sorted[offset[key(item)]++] = item;
    return sorted;
}

}  // namespace

EdgeTopology buildEdgeTopology(std::span<const glm::uvec3> triangles, std::size_t vertexCount) {
    const auto cornerCount = static_cast<std::uint32_t>(triangles.size() * 3);
    auto lo = [&](std::uint32_t h) {
        return std::min(vertexAt(triangles, h), vertexAt(triangles, nextCorner(h)));
    };
    auto hi = [&](std::uint32_t h) {
        return std::max(vertexAt(triangles, h), vertexAt(triangles, nextCorner(h)));
    };

    std::vector<std::uint32_t> live;
    live.reserve(cornerCount);
    for (std::uint32_t h = 0; h < cornerCount; ++h)
        if (lo(h) != hi(h)) live.push_back(h);

    // LSD radix order: by the larger end, then stably by the smaller one.
    const std::vector<std::uint32_t> byHi = countingSort(live, vertexCount, hi);
    live.clear();
    live.shrink_to_fit();
    EdgeTopology topology;
    topology.halfEdges = countingSort(byHi, vertexCount, lo);

    topology.edgeOfHalfEdge.assign(cornerCount, kNone);
    topology.first.clear();
    const std::vector<std::uint32_t>& sorted = topology.halfEdges;
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        const std::uint32_t h = sorted[i];
        if (i == 0 || lo(h) != lo(sorted[i - 1]) || hi(h) != hi(sorted[i - 1]))
            topology.first.push_back(static_cast<std::uint32_t>(i));
        topology.edgeOfHalfEdge[h] = static_cast<std::uint32_t>(topology.first.size() - 1);
    }
    topology.first.push_back(static_cast<std::uint32_t>(sorted.size()));
    return topology;
}

std::vector<std::uint32_t> firstHalfEdgeOfEdges(const EdgeTopology& topology) {
    std::vector<std::uint32_t> first(topology.edgeOfHalfEdge.size(), kNone);
    for (std::uint32_t e = 0; e < topology.edgeCount(); ++e) {
        const std::span<const std::uint32_t> halfEdges = topology.halfEdgesOf(e);
        for (std::uint32_t h : halfEdges) first[h] = halfEdges.front();  // sorted: the front is lowest
    }
    return first;
}

}  // namespace bsnormal::detail
