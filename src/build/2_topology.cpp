#include "build/2_topology.hpp"

#include "common/parallel.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>
#include <tuple>
#include <utility>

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
    auto isLive = [&](std::size_t h) { return lo(std::uint32_t(h)) != hi(std::uint32_t(h)); };
    Buffer<std::uint32_t> live;
    {
        const Buffer<std::uint32_t> offset = keptBeforeChunks(threads, cornerCount, isLive);
        live.resize(offset.back());
        forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
            std::uint32_t at = offset[chunk];
            for (auto h = std::uint32_t(begin); h < end; ++h)
                if (isLive(h)) live[at++] = h;
        });
    }

    // LSD radix order: by the larger end, then stably by the smaller one.
    const Buffer<std::uint32_t> byHi = stableCountingSort(threads, live, vertexCount, hi);
    live = {};
    EdgeTopology topology;
    topology.halfEdges = stableCountingSort(threads, byHi, vertexCount, lo);

    // An edge starts where the pair (lo, hi) changes: each chunk numbers its starts from the
    // count of those before it.
    parallelFill(threads, topology.edgeOfHalfEdge, cornerCount, kNone);
    const Buffer<std::uint32_t>& sorted = topology.halfEdges;
    auto starts = [&](std::size_t i) {
        return i == 0 || lo(sorted[i]) != lo(sorted[i - 1]) || hi(sorted[i]) != hi(sorted[i - 1]);
    };
    const Buffer<std::uint32_t> edgesBefore = keptBeforeChunks(threads, sorted.size(), starts);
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

Buffer<std::uint32_t> firstHalfEdgeOfEdges(const EdgeTopology& topology, unsigned threads) {
    Buffer<std::uint32_t> first;
    parallelFill(threads, first, topology.edgeOfHalfEdge.size(), kNone);
    forEachChunk(threads, topology.edgeCount(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto e = std::uint32_t(begin); e < end; ++e) {
            const std::span<const std::uint32_t> halfEdges = topology.halfEdgesOf(e);
            for (std::uint32_t h : halfEdges) first[h] = halfEdges.front();  // sorted: the front is lowest
        }
    });
    return first;
}

namespace {

// A vertex's position (and supplied normal) as bits, with -0 read as +0: equal keys are the
// coincident vertices a seam may join. Validation has excluded NaN.
using VertexKey = std::array<std::uint32_t, 6>;

VertexKey vertexKey(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals, std::uint32_t v) {
    VertexKey key{};
    for (int i = 0; i < 3; ++i) {
        key[std::size_t(i)] = std::bit_cast<std::uint32_t>(positions[v][i] + 0.0f);
        if (!normals.empty()) key[std::size_t(3 + i)] = std::bit_cast<std::uint32_t>(normals[v][i] + 0.0f);
    }
    return key;
}

}  // namespace

Buffer<glm::uvec3> joinSeams(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                             std::span<const glm::vec3> normals) {
    const auto vertexCount = static_cast<std::uint32_t>(positions.size());
    // Per vertex, the lowest-numbered vertex with its key (its "place"); shared: whether another
    // vertex has it too. Most meshes have no coincident vertices, and then nothing more is done.
    Buffer<std::uint32_t> place(vertexCount);
    {
        // Sorted by key, then vertex: each run's first is its lowest vertex.
        Buffer<std::pair<VertexKey, std::uint32_t>> keyed(vertexCount);
        for (std::uint32_t v = 0; v < vertexCount; ++v) keyed[v] = {vertexKey(positions, normals, v), v};
        std::sort(keyed.begin(), keyed.end());
        for (std::uint32_t i = 0; i < vertexCount; ++i)
            place[keyed[i].second] = i > 0 && keyed[i].first == keyed[i - 1].first ? place[keyed[i - 1].second] : keyed[i].second;
    }
    Buffer<bool> shared(vertexCount, false);
    bool any = false;
    for (std::uint32_t v = 0; v < vertexCount; ++v)
        if (place[v] != v) shared[v] = shared[place[v]] = any = true;
    if (!any) return {};

    // The half-edges with an end at a coincident vertex, by the places of their ends; in each run of
    // one pair of places, the first half-edge (in corner order) is the edge, the others copies of
    // it whose ends join its ends at the same place.
    struct Half {
        std::uint32_t lo, hi, corner;
    };
    Buffer<Half> halves;
    const auto cornerCount = static_cast<std::uint32_t>(triangles.size() * 3);
    for (std::uint32_t c = 0; c < cornerCount; ++c) {
        const std::uint32_t a = vertexAt(triangles, c), b = vertexAt(triangles, nextCorner(c));
        // Between two vertices that no other shares, a copy would be the same two vertices.
        if ((!shared[a] && !shared[b]) || place[a] == place[b]) continue;
        halves.push_back({std::min(place[a], place[b]), std::max(place[a], place[b]), c});
    }
    std::sort(halves.begin(), halves.end(),
              [](const Half& x, const Half& y) { return std::tie(x.lo, x.hi, x.corner) < std::tie(y.lo, y.hi, y.corner); });

    Buffer<std::uint32_t> parent(vertexCount);
    std::iota(parent.begin(), parent.end(), 0u);
    const auto root = [&](std::uint32_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    const auto unite = [&](std::uint32_t a, std::uint32_t b) {
        a = root(a), b = root(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    };
    bool joined = false;
    for (std::size_t i = 0, first = 0; i < halves.size(); ++i) {
        if (halves[i].lo != halves[first].lo || halves[i].hi != halves[first].hi) first = i;
        if (i == first) continue;
        const std::uint32_t a = vertexAt(triangles, halves[i].corner), b = vertexAt(triangles, nextCorner(halves[i].corner));
        const std::uint32_t c = vertexAt(triangles, halves[first].corner), d = vertexAt(triangles, nextCorner(halves[first].corner));
        const bool same = place[a] == place[c];
        joined = joined || (same ? a != c || b != d : a != d || b != c);
        unite(a, same ? c : d);
        unite(b, same ? d : c);
    }
    if (!joined) return {};

    Buffer<glm::uvec3> result(triangles.begin(), triangles.end());
    for (glm::uvec3& t : result)
        for (int k = 0; k < 3; ++k) t[k] = root(t[k]);
    return result;
}

}  // namespace bsnormal::detail
