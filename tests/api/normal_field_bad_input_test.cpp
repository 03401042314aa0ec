// Bad input: build throws bsnormal::Error naming the culprit, and nothing else is rejected.

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <sys/mman.h>

#include <cstdint>
#include <limits>

using namespace bsnormal;
using Catch::Matchers::Contains;

namespace {

struct Quad {
    std::vector<glm::vec3> positions{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    std::vector<glm::uvec3> triangles{{0, 1, 2}, {0, 2, 3}};
    std::vector<glm::vec3> normals;
    MeshView view() const { return {positions, triangles, normals}; }
};

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

}  // namespace

TEST_CASE("build: a NaN or infinite position names its vertex", "[bad input]") {
    for (float bad : {kNaN, kInf, -kInf}) {
        Quad q;
        q.positions[2].y = bad;
        CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("position of vertex 2") && Contains("not finite"));
    }
}

TEST_CASE("build: an unreferenced vertex must still be finite", "[bad input]") {
    Quad q;
    q.positions.push_back({kNaN, 0, 0});
    CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("vertex 4"));
}

TEST_CASE("build: an index out of range names its triangle", "[bad input]") {
    Quad q;
    q.triangles[1] = {0, 2, 4};
    CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("triangle 1") && Contains("vertex 4") && Contains("4 vertices"));
    q.triangles[1] = {0, 2, 0xffffffffu};
    CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("triangle 1"));
}

TEST_CASE("build: 2^32 triangles are rejected before any is read", "[bad input]") {
    // 2^32 triangles are 48 GiB: the array is address space only (anonymous, read-only, not
    // reserved), which reads as zeros if touched. A build that read it before rejecting the count
    // would take minutes; the count check comes first.
    const std::size_t count = std::size_t(std::numeric_limits<std::uint32_t>::max()) + 1;
    const std::size_t bytes = count * sizeof(glm::uvec3);
    void* memory = mmap(nullptr, bytes, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    INFO("mmap of 48 GiB of address space (fails under a ulimit -v)");
    REQUIRE(memory != MAP_FAILED);
    const std::span<const glm::uvec3> triangles(static_cast<const glm::uvec3*>(memory), count);
    const std::vector<glm::vec3> positions{{0, 0, 0}};
    CHECK_THROWS_WITH(NormalField::build({positions, triangles}),
                      Contains("4294967296 triangles") && Contains("at most 4294967295"));
    // The same check, first, where a refit's Topology is made.
    CHECK_THROWS_WITH(Topology(triangles, positions.size()),
                      Contains("4294967296 triangles") && Contains("at most 4294967295"));
    munmap(memory, bytes);
}

TEST_CASE("build: normals of another size than positions", "[bad input]") {
    Quad q;
    q.normals.assign(3, {0, 0, 1});
    CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("normals has 3 entries") && Contains("positions has 4"));
    q.normals.assign(5, {0, 0, 1});
    CHECK_THROWS_AS(NormalField::build(q.view()), Error);
}

TEST_CASE("build: a NaN, infinite or zero supplied normal names its vertex", "[bad input]") {
    for (glm::vec3 bad : {glm::vec3(kNaN, 0, 1), glm::vec3(0, kInf, 0)}) {
        Quad q;
        q.normals.assign(4, {0, 0, 1});
        q.normals[3] = bad;
        CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("normal of vertex 3") && Contains("not finite"));
    }
    Quad q;
    q.normals.assign(4, {0, 0, 1});
    q.normals[1] = glm::vec3(0.0f);
    CHECK_THROWS_WITH(NormalField::build(q.view()), Contains("normal of vertex 1") && Contains("zero length"));
}

TEST_CASE("build: a tiny but non-zero supplied normal is a direction", "[bad input]") {
    Quad q;
    q.normals.assign(4, {0, 0, 1e-30f});
    const auto field = NormalField::build(q.view());
    CHECK(test::degreesBetween(field.evaluateNormal(0, {0.3f, 0.3f}), {0, 0, 1}) < 1e-4);
}

TEST_CASE("build: options out of range", "[bad input]") {
    Quad q;
    for (float crease : {-1.0f, 180.5f, kNaN})
        CHECK_THROWS_WITH(NormalField::build(q.view(), {Method::BSpline, VertexWeighting::Angle, crease}),
                          Contains("creaseAngleDegrees"));
    CHECK_THROWS_WITH(NormalField::build(q.view(), {static_cast<Method>(17)}), Contains("method"));
    CHECK_THROWS_WITH(NormalField::build(q.view(), {Method::BSpline, static_cast<VertexWeighting>(9)}),
                      Contains("weighting"));
    CHECK_THROWS_WITH(NormalField::build(q.view(), {Method::BSpline, VertexWeighting::Angle, 180.0f,
                                                    static_cast<SeamJoining>(3)}),
                      Contains("seams"));
}

TEST_CASE("build: the error type is bsnormal::Error, a std::runtime_error", "[bad input]") {
    Quad q;
    q.positions[0].x = kNaN;
    CHECK_THROWS_AS(NormalField::build(q.view()), Error);
    CHECK_THROWS_AS(NormalField::build(q.view()), std::runtime_error);
}

TEST_CASE("build: an empty mesh gives an empty field", "[bad input]") {
    const auto field = NormalField::build({});
    CHECK(field.faceCount() == 0);
    CHECK(field.memoryBytes() == 0);
}
