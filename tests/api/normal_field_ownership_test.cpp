// What a field owns and what evaluation costs in memory: evaluation allocates nothing, copies
// share nothing, a move empties its source, and the build keeps none of the caller's arrays.
//
// Allocations are counted by replacing the global operator new of this test program (every
// operator new in the library, static or shared, resolves to it); the counter is per thread, so
// other tests' threads cannot disturb a count.

#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <memory>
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

namespace {

constexpr Method kMethods[] = {Method::Flat, Method::Phong, Method::BSpline, Method::PN, Method::Cubic};

// Every face at every point of a grid, in order: what a field answers.
std::vector<glm::vec3> allNormals(const NormalField& field) {
    std::vector<glm::vec3> normals;
    for (std::uint32_t f = 0; f < field.faceCount(); ++f)
        for (const glm::vec2 at : test::closedTriangleGrid(4)) normals.push_back(field.evaluateNormal(f, at));
    return normals;
}

}  // namespace

TEST_CASE("Evaluation allocates nothing: evaluateNormal, evaluateNormals, vertexNormal, shadowRayOrigin",
          "[ownership]") {
    const suite::Surface torus = suite::torus(24, 8);
    const std::vector<glm::vec2> points = test::closedTriangleGrid(4);
    for (Method method : kMethods) {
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

TEST_CASE("A copy answers like its original and lives on without it", "[ownership]") {
    const suite::Surface torus = suite::torus(24, 8);
    for (Method method : kMethods) {
        INFO(toString(method));
        auto original = std::make_unique<NormalField>(NormalField::build(torus.mesh.viewWithoutNormals(), {method}));
        const std::vector<glm::vec3> expected = allNormals(*original);
        const std::size_t bytes = original->memoryBytes();

        NormalField copied(*original);
        NormalField assigned = NormalField::build(suite::icosphere(1).mesh.view(), {Method::Phong});
        assigned = *original;
        // The original is replaced by another field, then destroyed: neither copy may notice.
        *original = NormalField::build(suite::uvSphere(8, 4).mesh.view(), {method});
        CHECK(allNormals(*original) != expected);
        original.reset();
        for (const NormalField* copy : {&copied, &assigned}) {
            CHECK(copy->faceCount() == torus.mesh.triangles.size());
            CHECK(copy->method() == method);
            CHECK(copy->memoryBytes() == bytes);
            CHECK(allNormals(*copy) == expected);
        }
        // Self-assignment keeps the field.
        NormalField& self = copied;
        copied = self;
        CHECK(allNormals(copied) == expected);
    }
}

TEST_CASE("A move takes the field and leaves its source empty", "[ownership]") {
    const suite::Surface torus = suite::torus(24, 8);
    auto source = NormalField::build(torus.mesh.viewWithoutNormals());
    const std::vector<glm::vec3> expected = allNormals(source);

    NormalField moved(std::move(source));
    CHECK(allNormals(moved) == expected);
    CHECK(source.faceCount() == 0);  // NOLINT(bugprone-use-after-move): the documented state
    CHECK(source.memoryBytes() == 0);

    NormalField target = NormalField::build(suite::icosphere(1).mesh.view(), {Method::PN});
    target = std::move(moved);
    CHECK(allNormals(target) == expected);
    CHECK(moved.faceCount() == 0);  // NOLINT(bugprone-use-after-move)

    source = std::move(target);  // a moved-from field can be assigned again
    CHECK(allNormals(source) == expected);
}

TEST_CASE("build keeps none of the caller's arrays: overwritten and freed, the field answers the same",
          "[ownership]") {
    for (Method method : kMethods)
        for (bool supplied : {false, true}) {
            INFO(toString(method) << (supplied ? ", supplied normals" : ", computed normals"));
            auto mesh = std::make_unique<Mesh>(suite::torus(24, 8).mesh);
            if (!supplied) mesh->normals.clear();
            const auto field = NormalField::build(mesh->view(), {method});
            const std::vector<glm::vec3> expected = allNormals(field);
            // A field that still read the arrays would now see NaN, or freed memory (the
            // sanitizer build reports that).
            const float nan = std::numeric_limits<float>::quiet_NaN();
            for (glm::vec3& p : mesh->positions) p = glm::vec3(nan);
            for (glm::vec3& n : mesh->normals) n = glm::vec3(nan);
            for (glm::uvec3& t : mesh->triangles) t = glm::uvec3(0xffffffffu);
            CHECK(allNormals(field) == expected);
            mesh.reset();
            CHECK(allNormals(field) == expected);
        }
}
