#include "seams.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

namespace bsn_render {

bsnormal::Mesh rejoinSeams(const bsnormal::Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    // Each vertex's position as a number: vertices at bit-identical positions share it.
    std::map<std::array<float, 3>, std::uint32_t> positionIds;
    std::vector<std::uint32_t> positionOf(n);
    for (std::size_t v = 0; v < n; ++v) {
        const glm::vec3& p = mesh.positions[v];
        positionOf[v] = positionIds.try_emplace({p.x, p.y, p.z}, std::uint32_t(positionIds.size())).first->second;
    }

    // Union-find over the vertices; a set's root is its lowest vertex.
    std::vector<std::uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](std::uint32_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    auto merge = [&](std::uint32_t a, std::uint32_t b) {
        a = root(a), b = root(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    };

    // The first edge seen between each pair of positions; a later edge between the same positions
    // is the same edge of the surface, split: its ends join the first edge's ends at equal positions.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, std::uint32_t>> firstEdge;
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            if (positionOf[a] == positionOf[b]) continue;  // a zero-length edge joins nothing
            const auto key = std::minmax(positionOf[a], positionOf[b]);
            const auto [it, first] = firstEdge.try_emplace(key, a, b);
            if (first) continue;
            const auto [c, d] = it->second;
            if (positionOf[a] == positionOf[c]) merge(a, c), merge(b, d);
            else merge(a, d), merge(b, c);
        }

    bsnormal::Mesh result;
    std::vector<std::uint32_t> newIndex(n);
    for (std::uint32_t v = 0; v < n; ++v) {
        if (root(v) == v) {
            newIndex[v] = std::uint32_t(result.positions.size());
            result.positions.push_back(mesh.positions[v]);
        } else {
            newIndex[v] = newIndex[root(v)];  // the root is lower, so already numbered
        }
    }
    result.triangles.reserve(mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles) result.triangles.emplace_back(newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]);
    return result;
}

}  // namespace bsn_render
