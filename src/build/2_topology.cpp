#include "build/2_topology.hpp"

#include "common/parallel.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>
#include <tuple>
#include <utility>

namespace bsnormal::detail {

namespace {

// Sorts a group of half-edges with one smaller end by (larger end, half-edge) and appends to
// `starts` where its edges (runs of one larger end) begin: `offset`, the group's place in the
// sorted half-edges, plus their places in it. `scratch` holds the keys: larger end above,
// half-edge below.
template <class Hi>
void sortByLargerEnd(std::span<std::uint32_t> group, std::uint32_t offset, Hi hi, Buffer<std::uint64_t>& scratch,
                     Buffer<std::uint32_t>& starts) {
    const std::size_t n = group.size();
    if (n == 0) return;
    scratch.resize(n);
    for (std::size_t i = 0; i < n; ++i) scratch[i] = std::uint64_t(hi(group[i])) << 32 | group[i];
    // Groups hold a vertex's edges to its higher neighbours: a handful, where insertion sort is
    // fastest; a hub vertex's many take std::sort's O(n log n). The keys are distinct (the
    // half-edge is part of them): every sort gives the same order.
    if (n <= 32) {
        for (std::size_t i = 1; i < n; ++i) {
            const std::uint64_t x = scratch[i];
            std::size_t j = i;
            for (; j > 0 && scratch[j - 1] > x; --j) scratch[j] = scratch[j - 1];
            scratch[j] = x;
        }
    } else {
        std::sort(scratch.begin(), scratch.begin() + std::ptrdiff_t(n));
    }
    starts.push_back(offset);
    group[0] = std::uint32_t(scratch[0]);
    for (std::size_t i = 1; i < n; ++i) {
        group[i] = std::uint32_t(scratch[i]);
        if ((scratch[i] >> 32) != (scratch[i - 1] >> 32)) starts.push_back(offset + std::uint32_t(i));
    }
}

}  // namespace

EdgeTopology buildEdgeTopology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads,
                               bool withEdgeOfHalfEdge) {
    const auto cornerCount = static_cast<std::uint32_t>(triangles.size() * 3);
    auto hi = [&](std::uint32_t h) {
        return std::max(vertexAt(triangles, h), vertexAt(triangles, nextCorner(h)));
    };
    // The half-edges grouped by their smaller end, increasing within a group; those whose two ends
    // are one vertex under one more key, vertexCount, last.
    const auto loOrNone = [&](std::uint32_t h) {
        const std::uint32_t a = vertexAt(triangles, h), b = vertexAt(triangles, nextCorner(h));
        return a == b ? std::uint32_t(vertexCount) : std::min(a, b);
    };
    EdgeTopology topology;
    Buffer<std::uint32_t> start;
    topology.halfEdges = groupByKey(threads, cornerCount, vertexCount + 1, loOrNone, start);
    Buffer<std::uint32_t>& sorted = topology.halfEdges;
    const std::uint32_t liveCount = start[vertexCount];
    if (withEdgeOfHalfEdge) {
        topology.edgeOfHalfEdge.resize(cornerCount);
        for (std::uint32_t i = liveCount; i < cornerCount; ++i) topology.edgeOfHalfEdge[sorted[i]] = kNone;
    }
    if (liveCount < cornerCount) {
        sorted.resize(liveCount);
        sorted.shrink_to_fit();  // rare: only where faces repeat a vertex
    }

    // Each group sorted by larger end (then half-edge): the order of (smaller end, larger end,
    // half-edge), an edge's half-edges adjacent and increasing. Ranges of groups, each listing
    // where its edges begin as it sorts them (the larger ends at hand: not gathered again), then
    // the lists joined in order: edge numbers from the count of those before each range.
    // One range's list becomes the topology's array itself (made exact where a mesh with
    // boundaries outgrew the guess).
    const std::size_t ranges = chunkCount(threads, vertexCount);
    std::vector<Buffer<std::uint32_t>> starts(ranges);
    Buffer<std::uint32_t> edgesBefore(ranges + 1, 0);
    // Reserved here, on the calling thread (allocations of the short-lived workers land in
    // other malloc arenas, whose freed memory the next build faults in again): two half-edges an
    // edge, on a closed mesh.
    for (std::size_t range = 0; range < ranges; ++range)
        starts[range].reserve((start[chunkBegin(vertexCount, range + 1, ranges)] - start[chunkBegin(vertexCount, range, ranges)]) / 2 + 1);
    forEachChunk(threads, vertexCount, [&](std::size_t begin, std::size_t end, std::size_t range) {
        // The list is filled as a local and put back: the ranges' vector headers share a cache
        // line, and an append per edge to them from two threads took the step's whole speed-up.
        Buffer<std::uint32_t> list;
        list.swap(starts[range]);
        Buffer<std::uint64_t> scratch;
        for (std::size_t v = begin; v < end; ++v)
            sortByLargerEnd({sorted.data() + start[v], sorted.data() + start[v + 1]}, start[v], hi, scratch, list);
        edgesBefore[range + 1] = std::uint32_t(list.size());
        list.swap(starts[range]);
    });
    for (std::size_t i = 1; i <= ranges; ++i) edgesBefore[i] += edgesBefore[i - 1];
    if (ranges == 1) {
        starts[0].swap(topology.first);
        topology.first.push_back(liveCount);
        if (topology.first.capacity() != topology.first.size()) topology.first.shrink_to_fit();
    } else {
        topology.first.resize(std::size_t(edgesBefore.back()) + 1);
        forEachChunk(threads, vertexCount, [&](std::size_t, std::size_t, std::size_t range) {
            std::copy(starts[range].begin(), starts[range].end(),
                      topology.first.begin() + std::ptrdiff_t(edgesBefore[range]));
            Buffer<std::uint32_t>().swap(starts[range]);
        });
        topology.first.back() = liveCount;
    }
    if (withEdgeOfHalfEdge)
        forEachChunk(threads, vertexCount, [&](std::size_t, std::size_t, std::size_t range) {
            for (std::uint32_t e = edgesBefore[range]; e < edgesBefore[range + 1]; ++e)
                for (std::uint32_t i = topology.first[e]; i < topology.first[e + 1]; ++i) topology.edgeOfHalfEdge[sorted[i]] = e;
        });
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
