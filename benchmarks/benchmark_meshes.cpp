#include "benchmark_meshes.hpp"

#include "surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>

namespace bsnormal::bench {

const Mesh& torusWithFaces(std::size_t faces) {
    static std::map<std::size_t, std::unique_ptr<Mesh>> cache;
    auto& slot = cache[faces];
    if (!slot) {
        // faces = 2 * segments * sides with segments = 2 * sides.
        const int sides = std::max(3, int(std::lround(std::sqrt(double(faces) / 4.0))));
        slot = std::make_unique<Mesh>(suite::torus(2 * sides, sides).mesh);
        slot->normals.clear();
    }
    return *slot;
}

std::vector<Hit> randomHits(std::size_t faceCount, std::size_t count) {
    std::mt19937_64 rng(12345);
    std::uniform_int_distribution<std::uint32_t> face(0, static_cast<std::uint32_t>(faceCount - 1));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Hit> hits(count);
    for (Hit& h : hits) {
        float u = unit(rng), v = unit(rng);
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        h = {face(rng), {u, v}};
    }
    return hits;
}

std::vector<Hit> coherentHits(std::size_t faceCount, std::size_t count) {
    std::vector<Hit> hits = randomHits(faceCount, count);
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.face < b.face; });
    return hits;
}

}  // namespace bsnormal::bench
