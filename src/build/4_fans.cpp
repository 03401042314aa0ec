#include "build/4_fans.hpp"

#include "common/parallel.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <numeric>

namespace bsnormal::detail {
namespace {

struct DisjointSets {
    Buffer<std::uint32_t> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];  // path halving
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a < b) parent[b] = a;
        else if (b < a) parent[a] = b;
    }
};

}  // namespace

bool isSmoothEdge(const EdgeTopology& topology, std::uint32_t edge, std::span<const glm::uvec3> triangles,
                  const FaceGeometry& geometry, double creaseAngleRadians) {
    const auto halfEdges = topology.halfEdgesOf(edge);
    if (halfEdges.size() != 2) return false;
    const std::uint32_t h1 = halfEdges[0], h2 = halfEdges[1];
    const std::uint32_t f1 = h1 / 3, f2 = h2 / 3;
    if (f1 == f2 || geometry.degenerate(f1) || geometry.degenerate(f2)) return false;
    if (vertexAt(triangles, h1) != vertexAt(triangles, nextCorner(h2))) return false;  // same direction
    const glm::dvec3& n1 = geometry.normal[f1];
    const glm::dvec3& n2 = geometry.normal[f2];
    // atan2 keeps small angles accurate, where acos of the dot product would not.
    const double dihedral = std::atan2(glm::length(glm::cross(n1, n2)), glm::dot(n1, n2));
    return dihedral <= creaseAngleRadians;
}

Fans findFans(std::span<const glm::uvec3> triangles, const EdgeTopology& topology,
              const FaceGeometry& geometry, double creaseAngleRadians, unsigned threads) {
    const std::size_t cornerCount = triangles.size() * 3;
    // Which edges are smooth (the dihedral angles: most of the work) in parallel; the joins, whose
    // result does not depend on their order, on one thread.
    Buffer<std::uint8_t> smooth(topology.edgeCount());
    forEachChunk(threads, smooth.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (auto e = std::uint32_t(begin); e < end; ++e)
            smooth[e] = isSmoothEdge(topology, e, triangles, geometry, creaseAngleRadians);
    });
    DisjointSets sets(cornerCount);
    for (std::uint32_t e = 0; e < topology.edgeCount(); ++e) {
        if (!smooth[e]) continue;
        const auto halfEdges = topology.halfEdgesOf(e);
        // h1 runs a -> b, h2 runs b -> a: join the corners at a, and the corners at b.
        const std::uint32_t h1 = halfEdges[0], h2 = halfEdges[1];
        sets.unite(h1, nextCorner(h2));
        sets.unite(nextCorner(h1), h2);
    }

    Fans fans;
    fans.fanOfCorner.assign(cornerCount, kNone);
    for (std::uint32_t c = 0; c < cornerCount; ++c) {
        const std::uint32_t root = sets.find(c);
        if (fans.fanOfCorner[root] == kNone) {  // roots are the smallest corner of their set
            fans.fanOfCorner[root] = static_cast<std::uint32_t>(fans.vertexOfFan.size());
            fans.vertexOfFan.push_back(vertexAt(triangles, c));
        }
        fans.fanOfCorner[c] = fans.fanOfCorner[root];
    }
    return fans;
}

}  // namespace bsnormal::detail
