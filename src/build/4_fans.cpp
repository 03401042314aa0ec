#include "build/4_fans.hpp"

#include "common/parallel.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace bsnormal::detail {
namespace {

// Union-find over the corners whose every root is the smallest corner of its set: a union links
// the larger root under the smaller one. The partition does not depend on the order of the unions,
// and the roots are then each set's minimum, so the result is the same whichever thread joins
// what first. With several threads the parent links are atomic: a link is a compare-and-swap on
// a root (retried if another thread linked it first), and path halving stores an ancestor, which
// stays an ancestor whatever other threads do (a set's tree only ever grows), so every link a
// thread reads, however stale, points to a smaller corner of the same set.
class CornerSets {
public:
    CornerSets(std::size_t n, unsigned threads) : parent_(n) {
        forEachChunk(threads, n, [&](std::size_t begin, std::size_t end, std::size_t) {
            std::iota(parent_.begin() + std::ptrdiff_t(begin), parent_.begin() + std::ptrdiff_t(end), std::uint32_t(begin));
        });
    }

    template <bool Concurrent>
    void unite(std::uint32_t a, std::uint32_t b) {
        for (;;) {
            a = find<Concurrent>(a);
            b = find<Concurrent>(b);
            if (a == b) return;
            if (b < a) std::swap(a, b);
            if constexpr (Concurrent) {
                std::uint32_t expected = b;  // still a root?
                if (std::atomic_ref<std::uint32_t>(parent_[b]).compare_exchange_weak(expected, a, std::memory_order_relaxed))
                    return;
            } else {
                parent_[b] = a;
                return;
            }
        }
    }

    /// The root of x's set; once no union runs any more, the smallest corner of the set.
    template <bool Concurrent>
    std::uint32_t find(std::uint32_t x) {
        for (;;) {
            const std::uint32_t p = load<Concurrent>(x);
            if (p == x) return x;
            const std::uint32_t g = load<Concurrent>(p);
            if (g == p) return p;
            // Path halving.
            if constexpr (Concurrent) std::atomic_ref<std::uint32_t>(parent_[x]).store(g, std::memory_order_relaxed);
            else parent_[x] = g;
            x = g;
        }
    }

    Buffer<std::uint32_t>& parents() { return parent_; }

private:
    template <bool Concurrent>
    std::uint32_t load(std::uint32_t x) {
        if constexpr (Concurrent) return std::atomic_ref<std::uint32_t>(parent_[x]).load(std::memory_order_relaxed);
        else return parent_[x];
    }

    Buffer<std::uint32_t> parent_;
};

}  // namespace

namespace {
// Above a right angle (pi / 2 = 1.5708) by far more than any rounding of atan2.
constexpr double kSureRightAngle = 1.6;
}  // namespace

bool isJoinableEdge(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles) {
    const auto halfEdges = topology.halfEdgesOf(edge);
    if (halfEdges.size() != 2) return false;
    const std::uint32_t h1 = halfEdges[0], h2 = halfEdges[1];
    return h1 / 3 != h2 / 3 && vertexAt(triangles, h1) == vertexAt(triangles, nextCorner(h2));  // opposite directions
}

namespace {

// How far ahead the loops over the edges fetch what they gather through the half-edges.
constexpr std::uint32_t kAhead = 16;

// Starts fetching what isSmoothEdge reads of an edge's first two faces (the first half-edge's
// alone on a boundary).
void prefetchEdgeFaces(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles,
                       const FaceGeometry& geometry) {
    const std::uint32_t first = topology.first[edge], count = topology.first[edge + 1] - first;
    for (std::uint32_t i = 0; i < std::min<std::uint32_t>(count, 2); ++i) {
        const std::uint32_t f = topology.halfEdges[first + i] / 3;
        __builtin_prefetch(&triangles[f]);
        __builtin_prefetch(&geometry.normal[f]);
        __builtin_prefetch(&geometry.area[f]);
    }
}

// isSmoothEdge of an edge known to be joinable.
bool isSmoothJoinableEdge(const EdgeTopology& topology, std::uint32_t edge, const FaceGeometry& geometry,
                          double creaseAngleRadians) {
    const auto halfEdges = topology.halfEdgesOf(edge);
    const std::uint32_t f1 = halfEdges[0] / 3, f2 = halfEdges[1] / 3;
    if (geometry.degenerate(f1) || geometry.degenerate(f2)) return false;
    const glm::dvec3& n1 = geometry.normal[f1];
    const glm::dvec3& n2 = geometry.normal[f2];
    // Unit normals at a non-negative dot product are at most a right angle apart, whatever atan2's
    // rounding: below any crease angle of kSureRightAngle or more, without the atan2.
    if (creaseAngleRadians >= kSureRightAngle && glm::dot(n1, n2) >= 0.0) return true;
    // atan2 keeps small angles accurate, where acos of the dot product would not.
    const double dihedral = std::atan2(glm::length(glm::cross(n1, n2)), glm::dot(n1, n2));
    return dihedral <= creaseAngleRadians;
}

}  // namespace

bool isSmoothEdge(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles,
                  const FaceGeometry& geometry, double creaseAngleRadians) {
    return isJoinableEdge(topology, edge, triangles) && isSmoothJoinableEdge(topology, edge, geometry, creaseAngleRadians);
}

namespace {

// The fans of the corners joined across the edges with joins[e] set (edge e is joinable).
Fans fansAcross(std::span<const glm::uvec3> triangles, const EdgeTopology& topology,
                std::span<const std::uint8_t> joins, unsigned threads) {
    const std::size_t cornerCount = triangles.size() * 3;
    CornerSets sets(cornerCount, threads);
    const auto join = [&]<bool Concurrent>(std::size_t begin, std::size_t end) {
        for (auto e = std::uint32_t(begin); e < end; ++e) {
            // The corners' links are gathered at random on a mesh of no spatial order (or step
            // 1b's, whose neighbours are often far apart): fetched kAhead edges ahead.
            if (e + kAhead < end && joins[e + kAhead]) {
                const std::uint32_t* ahead = topology.halfEdges.data() + topology.first[e + kAhead];
                __builtin_prefetch(&sets.parents()[ahead[0]]);
                __builtin_prefetch(&sets.parents()[ahead[1]]);  // a joinable edge has two
            }
            if (!joins[e]) continue;
            const auto halfEdges = topology.halfEdgesOf(e);
            // h1 runs a -> b, h2 runs b -> a: join the corners at a, and the corners at b.
            const std::uint32_t h1 = halfEdges[0], h2 = halfEdges[1];
            sets.unite<Concurrent>(h1, nextCorner(h2));
            sets.unite<Concurrent>(nextCorner(h1), h2);
        }
    };
    if (chunkCount(threads, joins.size()) == 1) join.template operator()<false>(0, joins.size());
    else
        forEachChunk(threads, joins.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
            join.template operator()<true>(begin, end);
        });

    // Fans are numbered in the order of their smallest corner, their set's root, and the links
    // become the fans' numbers in place (12 bytes a face fewer at this step's peak than a second
    // array, and on several threads no fresh pages: faulting in such an array took most of this
    // step's time with two threads). A root links to itself, every other corner to a smaller
    // corner of its set.
    Fans fans;
    Buffer<std::uint32_t>& links = sets.parents();
    if (chunkCount(threads, cornerCount) == 1) {
        // On one thread, in one pass: in increasing order a corner is a root, numbered when met,
        // or takes the number its parent already got. Then the fans' vertices, at their roots.
        std::uint32_t fanCount = 0;
        for (std::uint32_t c = 0; c < cornerCount; ++c) links[c] = links[c] == c ? fanCount++ : links[links[c]];
        fans.fanOfCorner = std::move(links);
        fans.vertexOfFan.resize(fanCount);
        for (std::uint32_t c = 0, fan = 0; fan < fanCount; ++c)
            if (fans.fanOfCorner[c] == fan) fans.vertexOfFan[fan++] = vertexAt(triangles, c);
        return fans;
    }
    // On several, each chunk reads and writes only its own links, in two passes. First it counts
    // its roots and, in increasing order, gives each corner whose parent is in the chunk that
    // parent's link (already its root, or a corner of an earlier chunk). Then it numbers its roots
    // from the count of those before it and renames the corners whose root is in it; the others,
    // linked into an earlier chunk (few, on a coherent mesh), take that corner's number after
    // the chunks, chunk by chunk in order, so that the corner has its own by then.
    const std::size_t chunks = chunkCount(threads, cornerCount);
    Buffer<std::uint32_t> fansBefore(chunks + 1, 0);
    forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        std::uint32_t roots = 0;
        for (auto c = std::uint32_t(begin); c < end; ++c) {
            const std::uint32_t parent = links[c];
            if (parent == c) ++roots;
            else if (parent >= begin) links[c] = links[parent];
        }
        fansBefore[chunk + 1] = roots;
    });
    for (std::size_t i = 1; i <= chunks; ++i) fansBefore[i] += fansBefore[i - 1];
    fans.vertexOfFan.resize(fansBefore.back());
    std::vector<Buffer<std::uint32_t>> deferred(chunks);
    forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        std::uint32_t fan = fansBefore[chunk];
        Buffer<std::uint32_t> later;  // a local: the chunks' vector headers share a cache line
        for (auto c = std::uint32_t(begin); c < end; ++c) {
            const std::uint32_t link = links[c];
            if (link == c) {
                fans.vertexOfFan[fan] = vertexAt(triangles, c);
                links[c] = fan++;
            } else if (link >= begin) {
                links[c] = links[link];  // a root of this chunk, below c: numbered already
            } else {
                later.push_back(c);
            }
        }
        deferred[chunk].swap(later);
    });
    for (const Buffer<std::uint32_t>& corners : deferred)  // in chunk order
        forEachChunk(threads, corners.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
            for (std::size_t i = begin; i < end; ++i) links[corners[i]] = links[links[corners[i]]];
        });
    fans.fanOfCorner = std::move(links);
    return fans;
}

// A copy of `fans`, its arrays copied chunk by chunk (each page first touched by the thread
// that fills it; the corner groups are shared).
Fans copyOf(const Fans& fans, unsigned threads) {
    Fans copy;
    const auto copyArray = [threads](const auto& from, auto& to) {
        to.resize(from.size());
        forEachChunk(threads, from.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
            std::copy(from.begin() + std::ptrdiff_t(begin), from.begin() + std::ptrdiff_t(end),
                      to.begin() + std::ptrdiff_t(begin));
        });
    };
    copyArray(fans.fanOfCorner, copy.fanOfCorner);
    copyArray(fans.vertexOfFan, copy.vertexOfFan);
    copyArray(fans.normal, copy.normal);
    copy.byFan = fans.byFan;
    return copy;
}

}  // namespace

std::shared_ptr<const CornerGroups> groupCornersByFan(const Fans& fans, unsigned threads) {
    auto groups = std::make_shared<CornerGroups>();
    groups->corners = groupByKey(
        threads, fans.fanOfCorner.size(), fans.count(), [&](std::uint32_t c) { return fans.fanOfCorner[c]; },
        groups->start);
    return groups;
}

Fans findJoinableFans(std::span<const glm::uvec3> triangles, const EdgeTopology& topology, unsigned threads) {
    Buffer<std::uint8_t> joinable(topology.edgeCount());
    forEachChunk(threads, joinable.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto e = std::uint32_t(begin); e < end; ++e) joinable[e] = isJoinableEdge(topology, e, triangles);
    });
    Fans fans = fansAcross(triangles, topology, joinable, threads);
    fans.byFan = groupCornersByFan(fans, threads);
    return fans;
}

Fans findFans(std::span<const glm::uvec3> triangles, const EdgeTopology& topology, const FaceGeometry& geometry,
              double creaseAngleRadians, unsigned threads, const Fans* joinableFans) {
    // With the joinable fans at hand, whether every joinable edge is smooth (the dihedral
    // angles, in parallel), when the fans are those: no edge's flag is stored for that.
    if (joinableFans && findFirst(threads, topology.edgeCount(), [&](std::size_t e) {
            if (e + kAhead < topology.edgeCount()) prefetchEdgeFaces(topology, std::uint32_t(e + kAhead), triangles, geometry);
            return isJoinableEdge(topology, std::uint32_t(e), triangles) &&
                   !isSmoothJoinableEdge(topology, std::uint32_t(e), geometry, creaseAngleRadians);
        }) == topology.edgeCount())
        return copyOf(*joinableFans, threads);
    // Which edges are smooth, in parallel.
    Buffer<std::uint8_t> smooth(topology.edgeCount());
    forEachChunk(threads, smooth.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto e = std::uint32_t(begin); e < end; ++e) {
            if (e + kAhead < end) prefetchEdgeFaces(topology, e + kAhead, triangles, geometry);
            smooth[e] = isSmoothEdge(topology, e, triangles, geometry, creaseAngleRadians);
        }
    });
    Fans fans = fansAcross(triangles, topology, smooth, threads);
    return fans;
}

}  // namespace bsnormal::detail
