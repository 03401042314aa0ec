#include "benchmark_meshes.hpp"

#include "metrics.hpp"
#include "surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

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

const NormalField& fieldFor(Method method, std::size_t faces) {
    static std::map<std::pair<Method, std::size_t>, std::unique_ptr<NormalField>> cache;
    auto& slot = cache[{method, faces}];
    if (!slot) slot = std::make_unique<NormalField>(NormalField::build(torusWithFaces(faces).view(), {method}));
    return *slot;
}

std::vector<Hit> randomHits(std::size_t faceCount, std::size_t count) { return suite::uniformFaceHits(faceCount, count, 12345); }

std::vector<Hit> coherentHits(std::size_t faceCount, std::size_t count) {
    std::vector<Hit> hits = randomHits(faceCount, count);
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.face < b.face; });
    return hits;
}

}  // namespace bsnormal::bench
