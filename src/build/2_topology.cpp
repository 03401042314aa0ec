#include "build/2_topology.hpp"

#include "common/parallel.hpp"

#include <algorithm>

namespace bsnormal::detail {

EdgeTopology buildEdgeTopology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads) {
    const auto cornerCount = static_cast<std::uint32_t>(triangles.size() * 3);
    auto lo = [&](std::uint32_t h) {
        return std::min(vertexAt(triangles, h), vertexAt(triangles, nextCorner(h)));
    };
    auto hi = [&](std::uint32_t h) {
        return std::max(vertexAt(triangles, h), vertexAt(triangles, nextCorner(h)));
    };

    // The half-edges with two distinct ends, in increasing order: each chunk counts its own, then
    // writes them at its place.
    std::vector<std::uint32_t> live;
    {
        std::vector<std::uint32_t> offset(chunkCount(threads, cornerCount) + 1, 0);
        forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
            std::uint32_t n = 0;
            for (auto h = std::uint32_t(begin); h < end; ++h) n += lo(h) != hi(h);
            offset[chunk + 1] = n;
        });
        for (std::size_t i = 1; i < offset.size(); ++i) offset[i] += offset[i - 1];
        live.resize(offset.back());
        forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
            std::uint32_t at = offset[chunk];
            for (auto h = std::uint32_t(begin); h < end; ++h)
                if (lo(h) != hi(h)) live[at++] = h;
        });
    }

    // LSD radix order: by the larger end, then stably by the smaller one.
    const std::vector<std::uint32_t> byHi = stableCountingSort(threads, live, vertexCount, hi);
    live = {};
    EdgeTopology topology;
    topology.halfEdges = stableCountingSort(threads, byHi, vertexCount, lo);

    // An edge starts where the pair (lo, hi) changes: each chunk numbers its starts from the
    // count of those before it.
    topology.edgeOfHalfEdge.assign(cornerCount, kNone);
    const std::vector<std::uint32_t>& sorted = topology.halfEdges;
    auto starts = [&](std::size_t i) {
        return i == 0 || lo(sorted[i]) != lo(sorted[i - 1]) || hi(sorted[i]) != hi(sorted[i - 1]);
    };
    std::vector<std::uint32_t> edgesBefore(chunkCount(threads, sorted.size()) + 1, 0);
    forEachChunk(threads, sorted.size(), [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        std::uint32_t n = 0;
        for (std::size_t i = begin; i < end; ++i) n += starts(i);
        edgesBefore[chunk + 1] = n;
    });
    for (std::size_t i = 1; i < edgesBefore.size(); ++i) edgesBefore[i] += edgesBefore[i - 1];
    topology.first.resize(std::size_t(edgesBefore.back()) + 1);
    forEachChunk(threads, sorted.size(), [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        std::uint32_t edge = edgesBefore[chunk];  // edges started before this chunk
        for (std::size_t i = begin; i < end; ++i) {
            if (starts(i)) topology.first[edge++] = static_cast<std::uint32_t>(i);
            topology.edgeOfHalfEdge[sorted[i]] = edge - 1;
        }
    });
    topology.first.back() = static_cast<std::uint32_t>(sorted.size());
    return topology;
}

std::vector<std::uint32_t> firstHalfEdgeOfEdges(const EdgeTopology& topology, unsigned threads) {
    std::vector<std::uint32_t> first(topology.edgeOfHalfEdge.size(), kNone);
    forEachChunk(threads, topology.edgeCount(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto e = std::uint32_t(begin); e < end; ++e) {
            const std::span<const std::uint32_t> halfEdges = topology.halfEdgesOf(e);
            for (std::uint32_t h : halfEdges) first[h] = halfEdges.front();  // sorted: the front is lowest
        }
    });
    return first;
}

}  // namespace bsnormal::detail
