// Evaluation allocates nothing. Allocations are counted by replacing every global operator new
// and delete of this test program (each operator new in the library, static or shared, resolves
// to them); the counter is per thread, so no other thread can disturb a count. Its own program:
// ThreadSanitizer defines these operators itself, and the concurrency tests run under it.

#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace {
thread_local std::size_t tAllocations = 0;
}  // namespace

// Every replaceable allocation function ([new.delete]) is replaced, so that a sanitizer's own
// versions never pair with these: the ordinary, array, aligned and nothrow forms all count.
namespace {
void* allocate(std::size_t size, std::size_t align) {
    ++tAllocations;
    size = size == 0 ? 1 : size;
    return align <= alignof(std::max_align_t) ? std::malloc(size) : std::aligned_alloc(align, (size + align - 1) / align * align);
}
void* allocateOrThrow(std::size_t size, std::size_t align) {
    if (void* p = allocate(size, align)) return p;
    throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return allocateOrThrow(size, 0); }
void* operator new[](std::size_t size) { return allocateOrThrow(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return allocateOrThrow(size, std::size_t(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocateOrThrow(size, std::size_t(a)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept { return allocate(size, std::size_t(a)); }
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept { return allocate(size, std::size_t(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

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
