// The prototype fields of tools/prototypes/ (docs/prototypes.md) on one small real asset
// (spot_500, computed and baked normals): every construction interpolates the vertex normals at
// the corners and is C0 across the joined edges, the PN prototype is the library's PN to its
// storage rounding, and the averaging correction matches the two faces' cross derivatives.

#include "prototypes.hpp"
#include "real_assets.hpp"
#include "tools_test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>

using namespace bsnormal;
using bsnormal::tools_test::degreesBetween;

namespace {

const std::filesystem::path kData = BSNORMAL_DATA_DIR;

struct Case {
    const char* regime;
    const Mesh* mesh;
    MeshView view;
};

// Face f's barycentric (u, v) of the point at parameter t from corner a to corner b.
glm::dvec2 onEdge(int a, int b, double t) {
    double w[3] = {0, 0, 0};
    w[a] = 1.0 - t;
    w[b] = t;
    return {w[1], w[2]};
}

}  // namespace

TEST_CASE("Prototypes on spot_500: corners, C0 on joined edges, PN equals the library's", "[prototypes]") {
    const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "spot", 500);
    const Case cases[] = {{"computed", &asset.computed, asset.computed.viewWithoutNormals()},
                          {"baked", &asset.baked, asset.baked.view()}};
    for (const Case& c : cases) {
        const Mesh& mesh = *c.mesh;
        const NormalField libPN = NormalField::build(c.view, {Method::PN, VertexWeighting::Angle, 180.0f});
        std::vector<suite::EdgeSides> joined;
        for (const suite::EdgeSides& e : suite::sharedEdges(mesh))
            if (suite::joins(libPN, e)) joined.push_back(e);
        REQUIRE(joined.size() > 600);

        for (const prototypes::Variant& v : prototypes::standardVariants()) {
            INFO(c.regime << " " << v.name);
            const prototypes::PrototypeField field(mesh, libPN, v);

            // The corners: the vertex normal (where it is above the face: else the hemisphere rule lifts it).
            double corner = 0.0;
            const glm::dvec2 corners[3] = {{0, 0}, {1, 0}, {0, 1}};
            for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
                for (int k = 0; k < 3; ++k) {
                    const glm::dvec3 n(libPN.vertexNormal(f, k));
                    if (glm::dot(n, tools_test::faceNormal(mesh, f)) > 0.0)
                        corner = std::max(corner, degreesBetween(field.evaluate(f, corners[k]), n));
                }
            CHECK(corner < 1e-6);

            // C0: the unnormalized field of both faces at nine points of every joined edge.
            double gap = 0.0;
            for (const suite::EdgeSides& e : joined)
                for (double t = 0.1; t < 0.95; t += 0.1) {
                    const glm::dvec3 a = field.evaluateRaw(e.face[0], onEdge(e.from[0], e.to[0], t));
                    const glm::dvec3 b = field.evaluateRaw(e.face[1], onEdge(e.from[1], e.to[1], t));
                    gap = std::max(gap, degreesBetween(a, b));
                }
            CHECK(gap < 1e-7);

            if (v.name == "pn") {
                // The library stores PN's mid-edge normals as snorm16 and evaluates in float.
                double worst = 0.0;
                for (const Hit& h : suite::uniformFaceHits(mesh.triangles.size(), 20000, 7))
                    worst = std::max(worst, degreesBetween(field.evaluate(h.face, glm::dvec2(h.barycentric)),
                                                           glm::dvec3(libPN.evaluateNormal(h.face, h.barycentric))));
                CHECK(worst < 0.01);
            }
        }
    }
}

TEST_CASE("The averaging correction gives both faces of an edge opposite cross derivatives", "[prototypes]") {
    const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "spot", 500);
    const Mesh& mesh = asset.computed;
    const NormalField libPN = NormalField::build(mesh.viewWithoutNormals(), {Method::PN, VertexWeighting::Angle, 180.0f});
    const std::vector<suite::EdgeSides> edges = suite::smoothEdges(mesh, {}, 180.0f);
    auto kink = [&](const prototypes::Variant& v) {
        const prototypes::PrototypeField field(mesh, libPN, v);
        return suite::crossEdgeKink(mesh, edges, [&](std::uint32_t f, glm::vec2 b) {
            return glm::vec3(field.evaluate(f, glm::dvec2(b)));
        });
    };
    const std::vector<prototypes::Variant> variants = prototypes::standardVariants();
    const double pn = kink(variants[0]), pnG = kink(variants[1]);
    INFO("kink pn " << pn << ", pn-g " << pnG);
    CHECK(pnG < 0.25 * pn);
}

TEST_CASE("Method::Cubic is the prototype hpnj-g-sym-half-cadapt25-ktg-midg to its storage rounding on spot_500", "[prototypes]") {
    const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "spot", 500);
    const Case cases[] = {{"computed", &asset.computed, asset.computed.viewWithoutNormals()},
                          {"baked", &asset.baked, asset.baked.view()}};
    const std::vector<prototypes::Variant> variants = prototypes::standardVariants();
    const auto variant = std::find_if(variants.begin(), variants.end(),
                                      [](const prototypes::Variant& v) { return v.name == "hpnj-g-sym-half-cadapt25-ktg-midg"; });
    REQUIRE(variant != variants.end());
    for (const Case& c : cases) {
        INFO(c.regime);
        const NormalField cubic = NormalField::build(c.view, {Method::Cubic, VertexWeighting::Angle, 180.0f});
        const prototypes::PrototypeField field(*c.mesh, cubic, *variant);
        // The library keeps the edge controls as int16 with one scale per mesh, the correction as
        // int16 with one power-of-two scale per face, the centre rule's fade as 8 bits, and
        // evaluates in float (measured: at most 0.024 degrees apart, 0.001 on average).
        double worst = 0.0, sum = 0.0;
        const std::vector<Hit> hits = suite::uniformFaceHits(c.mesh->triangles.size(), 20000, 11);
        for (const Hit& h : hits) {
            const double d = degreesBetween(field.evaluate(h.face, glm::dvec2(h.barycentric)),
                                            glm::dvec3(cubic.evaluateNormal(h.face, h.barycentric)));
            worst = std::max(worst, d);
            sum += d;
        }
        INFO("largest difference " << worst << " degrees, mean " << sum / double(hits.size()));
        CHECK(worst < 0.05);
        CHECK(sum / double(hits.size()) < 0.003);
    }
}
