// Evaluation allocates nothing, and a build holds a bounded heap. Allocations are counted by
// replacing every global operator new and delete of this test program (each operator new in the
// library, static or shared, resolves to them); the counters are per thread, so no other thread
// can disturb a count. Its own program: ThreadSanitizer defines these operators itself, and the
// concurrency tests run under it.

#include "replace_new.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace {
thread_local std::size_t tAllocations = 0;
// Bytes asked for and not yet released on this thread, and their largest since the test reset it.
thread_local std::int64_t tBytes = 0, tPeakBytes = 0;
}  // namespace

// The program's operator new and delete (replace_new.hpp) come here. Each block starts kHeader
// bytes (or its alignment, if larger) after what malloc returned, and keeps the size asked for and
// that start just before it: the bytes counted are the ones asked for, not malloc's rounding or an
// aligned block's slack.
namespace {
constexpr std::size_t kHeader = 2 * sizeof(std::size_t);
static_assert(kHeader <= alignof(std::max_align_t));
}  // namespace

void* countedAllocate(std::size_t size, std::size_t align) noexcept {
    ++tAllocations;
    size = size == 0 ? 1 : size;
    const std::size_t offset = std::max(align, kHeader);
    void* base = offset <= alignof(std::max_align_t) ? std::malloc(size + offset)
                                                     : std::aligned_alloc(offset, (size + 2 * offset - 1) / offset * offset);
    if (!base) return nullptr;
    char* p = static_cast<char*>(base) + offset;
    std::memcpy(p - kHeader, &size, sizeof size);
    std::memcpy(p - sizeof base, &base, sizeof base);
    tBytes += std::int64_t(size);
    tPeakBytes = std::max(tPeakBytes, tBytes);
    return p;
}
void countedRelease(void* p) noexcept {
    if (!p) return;
    std::size_t size;
    void* base;
    std::memcpy(&size, static_cast<char*>(p) - kHeader, sizeof size);
    std::memcpy(&base, static_cast<char*>(p) - sizeof base, sizeof base);
    tBytes -= std::int64_t(size);
    std::free(base);
}

using namespace bsnormal;

TEST_CASE("Evaluation allocates nothing: evaluateNormal, evaluateNormals, vertexNormal, shadowRayOrigin",
          "[ownership]") {
    const suite::Surface torus = suite::torus(24, 8);
    const std::vector<glm::vec2> points = test::closedTriangleGrid(4);
    for (Method method : test::kMethods) {
        INFO(toString(method));
        const std::size_t beforeBuild = tAllocations;
        const auto field = NormalField::build(torus.mesh.viewWithoutNormals(), {method});
        CHECK(tAllocations > beforeBuild);  // the counter sees the library's allocations

        std::vector<Hit> hits;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (const glm::vec2 at : points) hits.push_back({f, at});
        std::vector<glm::vec3> batch(hits.size());
        const std::size_t before = tAllocations;
        glm::vec3 sum(0.0f);
        for (const Hit& hit : hits) {
            const glm::uvec3 t = torus.mesh.triangles[hit.face];
            sum += field.evaluateNormal(hit.face, hit.barycentric) + field.vertexNormal(hit.face, 1) +
                   field.shadowRayOrigin(hit.face, hit.barycentric, torus.mesh.positions[t[0]],
                                         torus.mesh.positions[t[1]], torus.mesh.positions[t[2]]);
        }
        field.evaluateNormals(hits, batch);
        const std::size_t during = tAllocations - before;
        CHECK(during == 0);
        CHECK(std::isfinite(sum.x + sum.y + sum.z));  // the loop's results are used
    }
}

TEST_CASE("Derivatives allocate nothing: evaluateNormalDerivatives, single and batch, textureDerivatives",
          "[ownership][derivatives]") {
    const suite::Surface torus = suite::torus(24, 8);
    const std::vector<glm::vec2> points = test::closedTriangleGrid(4);
    for (Method method : test::kMethods) {
        INFO(toString(method));
        const auto field = NormalField::build(torus.mesh.viewWithoutNormals(), {method});
        std::vector<Hit> hits;
        for (std::uint32_t f = 0; f < field.faceCount(); ++f)
            for (const glm::vec2 at : points) hits.push_back({f, at});
        std::vector<NormalDerivatives> batch(hits.size());
        const std::size_t before = tAllocations;
        glm::vec3 sum(0.0f);
        for (const Hit& hit : hits) {
            const NormalDerivatives d = field.evaluateNormalDerivatives(hit.face, hit.barycentric);
            const TextureDerivatives t = textureDerivatives(d, {0.0f, 0.0f}, {1.0f, 0.25f}, {0.5f, 1.0f});
            sum += d.normal + d.dndu + d.dndv + t.dds + t.ddt;
        }
        field.evaluateNormalDerivatives(hits, batch);
        const std::size_t during = tAllocations - before;
        CHECK(during == 0);
        CHECK(std::isfinite(sum.x + sum.y + sum.z));
    }
}

// Issue 13's targets, on a torus of 100K faces (large enough that the build's per-face arrays,
// not its few fixed ones, make the peak): the most heap a 1-thread build holds at once, the field
// it returns included, is at most 4x the field's memoryBytes() and at most 512 bytes a face. The
// base of this test held 5.4x (Cubic: the topology, PN's steps and every control at once) and
// 4.7x (Phong: the topology through the vertex normals).
TEST_CASE("Build: a 1-thread build holds at most 4x its field's bytes and 512 bytes a face at once, Cubic and Phong",
          "[ownership]") {
    const suite::Surface torus = suite::torus(316, 158);
    const double faces = double(torus.mesh.triangles.size());
    for (Method method : {Method::Cubic, Method::Phong}) {
        INFO(toString(method));
        Options options{method};
        options.threads = 1;
        const std::int64_t before = tBytes;
        tPeakBytes = tBytes;
        const auto field = NormalField::build(torus.mesh.viewWithoutNormals(), options);
        const double peak = double(tPeakBytes - before);
        INFO("peak " << peak / faces << " bytes a face, field " << double(field.memoryBytes()) / faces);
        CHECK(double(tBytes - before) >= double(field.memoryBytes()));  // the counter sees the field
        CHECK(peak <= 4.0 * double(field.memoryBytes()));
        CHECK(peak <= 512.0 * faces);
    }
}

// The same bounds where the Cubic build reorders (src/build/1b_locality.cpp): the torus with its
// vertices and faces shuffled. The renumbered copy of the mesh lives through step 6b.
TEST_CASE("Build: a shuffled mesh's 1-thread Cubic build, which runs on a renumbered copy, holds at most 4x its "
          "field's bytes and 512 bytes a face",
          "[ownership]") {
    const Mesh mixed = test::shuffled(suite::torus(316, 158).mesh, 5);
    const double faces = double(mixed.triangles.size());
    Options options{Method::Cubic};
    options.threads = 1;
    const std::int64_t before = tBytes;
    tPeakBytes = tBytes;
    const auto field = NormalField::build(mixed.viewWithoutNormals(), options);
    const double peak = double(tPeakBytes - before);
    INFO("peak " << peak / faces << " bytes a face, field " << double(field.memoryBytes()) / faces);
    CHECK(peak <= 4.0 * double(field.memoryBytes()));
    CHECK(peak <= 512.0 * faces);
}
