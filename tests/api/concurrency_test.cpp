// One field, evaluated from several threads at once: every thread gets exactly the normals one
// thread gets alone. Run under ThreadSanitizer by scripts/check-robustness.sh, which also sees
// any data race that happens to give the right numbers.

#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <thread>
#include <vector>

using namespace bsnormal;

namespace {

constexpr int kThreads = 4;

bool sameBits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("Concurrency: evaluateNormal and evaluateNormals on one field from 4 threads", "[concurrency]") {
    const suite::Surface surface = suite::irregularTorus(48, 12, 5);
    for (const Method method : test::kMethods) {
        const auto field = NormalField::build(surface.mesh.viewWithoutNormals(), {method});
        const std::vector<Hit> hits = suite::uniformFaceHits(field.faceCount(), 20000, 11);
        std::vector<glm::vec3> expected(hits.size());
        for (std::size_t i = 0; i < hits.size(); ++i) expected[i] = field.evaluateNormal(hits[i].face, hits[i].barycentric);

        // Each thread walks the hits from its own offset, one by one and in batches of 61.
        std::vector<std::size_t> wrong(kThreads, 0);
        std::vector<std::thread> threads;
        for (int t = 0; t < kThreads; ++t)
            threads.emplace_back([&, t] {
                const std::size_t n = hits.size(), start = t * n / kThreads;
                std::vector<glm::vec3> batch(61);
                for (std::size_t k = 0; k < n; ++k) {
                    const std::size_t i = (start + k) % n;
                    wrong[t] += !sameBits(field.evaluateNormal(hits[i].face, hits[i].barycentric), expected[i]);
                }
                for (std::size_t first = 0; first < n; first += batch.size()) {
                    const std::size_t count = std::min(batch.size(), n - first);
                    field.evaluateNormals(std::span(hits).subspan(first, count), std::span(batch).first(count));
                    for (std::size_t i = 0; i < count; ++i) wrong[t] += !sameBits(batch[i], expected[first + i]);
                }
            });
        for (std::thread& thread : threads) thread.join();
        INFO("method " << int(method));
        for (int t = 0; t < kThreads; ++t) CHECK(wrong[t] == 0);
    }
}
