// LoadOptions::weldDistance: merging the vertices of a loaded mesh that lie within a distance.

#include "io/mesh_readers.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bsnormal::detail {

namespace {

// Key of a vertex in the weld grid: three cell coordinates (or, for distance 0, the position
// bits) and, when the mesh has normals, the normal's bits: vertices with different normals are
// never merged, so they never share a key and never lengthen each other's searches.
using WeldKey = std::array<std::uint64_t, 5>;

WeldKey weldKey(const double cell[3], const glm::vec3* normal) {
    WeldKey key{};
    for (int a = 0; a < 3; ++a) key[a] = std::bit_cast<std::uint64_t>(cell[a] + 0.0);  // -0 is +0
    if (normal) {
        key[3] = keyBits(normal->x) | keyBits(normal->y) << 32;
        key[4] = keyBits(normal->z);
    }
    return key;
}

}  // namespace

// Each vertex, in file order, merges into the lowest-numbered kept vertex within `distance`, or
// is kept. Kept vertices with the same normal are more than `distance` apart, so a grid cell of
// side `distance` holds at most 8 of them and each search of the 27 cells around a vertex is
// bounded: linear time however the vertices cluster.
void weldVertices(Mesh& mesh, float distance) {
    const std::size_t n = mesh.positions.size();
    const bool hasNormals = !mesh.normals.empty();
    const double d = distance;
    auto cellOf = [&](std::uint32_t v, double cell[3]) {
        for (int a = 0; a < 3; ++a)
            cell[a] = d > 0.0 ? std::floor(double(mesh.positions[v][a]) / d) : double(mesh.positions[v][a]);
    };
    auto keyOf = [&](std::uint32_t v) {
        double cell[3];
        cellOf(v, cell);
        return weldKey(cell, hasNormals ? &mesh.normals[v] : nullptr);
    };
    IdTable firstInCell(n);                           // the first kept vertex of each occupied cell
    std::vector<std::uint32_t> nextInCell(n, kNone);  // the next kept vertex in the same cell
    std::vector<std::uint32_t> keptAs(n, kNone);      // each vertex's kept vertex

    for (std::uint32_t v = 0; v < n; ++v) {
        const glm::dvec3 p(mesh.positions[v]);
        const glm::vec3* normal = hasNormals ? &mesh.normals[v] : nullptr;
        double cell[3];
        cellOf(v, cell);
        std::uint32_t best = kNone;
        if (d == 0.0) {
            best = firstInCell.find(weldKey(cell, normal), keyOf);
        } else {
            // The neighbour cells; far from the origin cell +- 1 may round to the cell itself.
            double around[3][3];
            int count[3];
            for (int a = 0; a < 3; ++a) {
                count[a] = 0;
                for (const double c : {cell[a] - 1.0, cell[a], cell[a] + 1.0})
                    if (count[a] == 0 || around[a][count[a] - 1] != c) around[a][count[a]++] = c;
            }
            for (int i = 0; i < count[0]; ++i)
                for (int j = 0; j < count[1]; ++j)
                    for (int k = 0; k < count[2]; ++k) {
                        const double neighbour[3] = {around[0][i], around[1][j], around[2][k]};
                        for (std::uint32_t q = firstInCell.find(weldKey(neighbour, normal), keyOf); q != kNone;
                             q = nextInCell[q]) {
                            const glm::dvec3 e = glm::dvec3(mesh.positions[q]) - p;
                            if (e.x * e.x + e.y * e.y + e.z * e.z <= d * d) best = std::min(best, q);
                        }
                    }
        }
        if (best != kNone) {
            keptAs[v] = best;
            continue;
        }
        keptAs[v] = v;
        const WeldKey key = weldKey(cell, normal);
        if (const std::uint32_t first = firstInCell.find(key, keyOf); first == kNone) {
            firstInCell.insert(key, v);
        } else {  // append, so that a cell's list stays in vertex order
            std::uint32_t last = first;
            while (nextInCell[last] != kNone) last = nextInCell[last];
            nextInCell[last] = v;
        }
    }

    // Renumber: the kept vertices in their order.
    std::vector<std::uint32_t> newIndex(n, kNone);
    std::uint32_t kept = 0;
    for (std::uint32_t v = 0; v < n; ++v)
        if (keptAs[v] == v) {
            newIndex[v] = kept;
            mesh.positions[kept] = mesh.positions[v];
            if (hasNormals) mesh.normals[kept] = mesh.normals[v];
            ++kept;
        }
    mesh.positions.resize(kept);
    if (hasNormals) mesh.normals.resize(kept);
    for (glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) t[k] = newIndex[keptAs[t[k]]];
}

}  // namespace bsnormal::detail
