#include "method.hpp"

#include <catch2/catch.hpp>

using namespace bsn_render;
using Catch::Matchers::Contains;

TEST_CASE("parseMethod: every spelling maps to its method and back", "[method]") {
    for (const char* name : {"flat", "phong", "bspline", "pn", "cubic", "subdiv:1", "subdiv:5"}) CHECK(parseMethod(name).name() == name);
    CHECK(parseMethod("flat").normals == bsnormal::Method::Flat);
    CHECK(parseMethod("pn").normals == bsnormal::Method::PN);
    CHECK(parseMethod("cubic").normals == bsnormal::Method::Cubic);
    const ShadingMethod subdivided = parseMethod("subdiv:2");
    CHECK(subdivided.normals == bsnormal::Method::Phong);  // the paper's baseline: subdivide, then Phong
    CHECK(subdivided.subdivisions == 2);
    CHECK(subdivided.label() == "SUBDIV X2 + PHONG");
    CHECK(parseMethod("bspline").label() == "B-SPLINE");
}

TEST_CASE("parseMethod: bad spellings are rejected with the accepted ones", "[method]") {
    CHECK_THROWS_WITH(parseMethod("Flat"), Contains("unknown method 'Flat'") && Contains("subdiv:K"));
    CHECK_THROWS_WITH(parseMethod(""), Contains("unknown method"));
    for (const char* bad : {"subdiv:", "subdiv:0", "subdiv:6", "subdiv:2x", "subdiv:-1"})
        CHECK_THROWS_WITH(parseMethod(bad), Contains("1..5"));
}
