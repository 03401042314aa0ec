// The build's arrays (src/common/buffer.hpp): large blocks are aligned to a huge page, so that the
// kernel can back them with transparent huge pages; small ones keep their type's alignment; the
// contents behave as a std::vector's.

#include "common/buffer.hpp"

#include <catch2/catch.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <numeric>

using namespace bsnormal::detail;

namespace {

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

struct alignas(64) Line {
    float values[16];
};

}  // namespace

TEST_CASE("Buffer: blocks of a huge page or more start on a huge-page boundary, smaller ones on their type's",
          "[buffer]") {
    const Buffer<std::uint32_t> large(kHugePageBytes / sizeof(std::uint32_t));
    CHECK(address(large.data()) % kHugePageBytes == 0);
    const Buffer<glm::dvec3> larger(3 * kHugePageBytes / sizeof(glm::dvec3) + 1);
    CHECK(address(larger.data()) % kHugePageBytes == 0);
    const Buffer<Line> lines(kHugePageBytes / sizeof(Line) / 2);  // a cache-line type below the threshold
    CHECK(address(lines.data()) % alignof(Line) == 0);
    const Buffer<double> small(10);
    CHECK(address(small.data()) % alignof(double) == 0);
}

TEST_CASE("Buffer: growing across the huge-page threshold, copying and moving keep the contents", "[buffer]") {
    Buffer<std::uint32_t> values;
    const std::size_t count = 2 * kHugePageBytes / sizeof(std::uint32_t) + 7;
    for (std::size_t i = 0; i < count; ++i) values.push_back(static_cast<std::uint32_t>(i));  // small, then large blocks
    REQUIRE(values.size() == count);
    CHECK(address(values.data()) % kHugePageBytes == 0);
    Buffer<std::uint32_t> copy = values;
    CHECK(copy == values);
    const Buffer<std::uint32_t> moved = std::move(copy);
    CHECK(moved == values);
    values.resize(5);
    values.shrink_to_fit();  // back below the threshold: a small block
    CHECK(values == Buffer<std::uint32_t>{0, 1, 2, 3, 4});
    Buffer<std::uint32_t> empty(0);
    CHECK(empty.empty());
}
