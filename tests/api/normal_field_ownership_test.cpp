// What a field owns: copies share nothing, a move empties its source, and the build keeps none of
// the caller's arrays. (That evaluation allocates nothing is tested in allocation_test.cpp.)

#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

using namespace bsnormal;

namespace {

// Every face at every point of a grid, in order: what a field answers.
std::vector<glm::vec3> allNormals(const NormalField& field) {
    std::vector<glm::vec3> normals;
    for (std::uint32_t f = 0; f < field.faceCount(); ++f)
        for (const glm::vec2 at : test::closedTriangleGrid(4)) normals.push_back(field.evaluateNormal(f, at));
    return normals;
}

}  // namespace

TEST_CASE("A copy answers like its original and lives on without it", "[ownership]") {
    const suite::Surface torus = suite::torus(24, 8);
    for (Method method : test::kMethods) {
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
    for (Method method : test::kMethods)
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
