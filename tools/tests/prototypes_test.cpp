// The prototype fields of tools/prototypes/ (docs/prototypes.md) on one small real asset
// (spot_500, computed and baked normals): every construction interpolates the vertex normals at
// the corners and is C0 across the joined edges, the PN prototype is the library's PN to its
// storage rounding, and the averaging correction matches the two faces' cross derivatives; the
// midpoint shift, the library's Cubic on the analytic surfaces where it used to lose to PN, and
// the x: variants' names.

#include "metrics.hpp"
#include "prototypes.hpp"
#include "real_assets.hpp"
#include "surfaces.hpp"
#include "tools_test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <vector>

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
        const std::vector<suite::EdgeSides> joined = suite::joinedEdges(suite::sharedEdges(mesh), libPN);
        REQUIRE(joined.size() > 600);

        for (const prototypes::Variant& v : prototypes::standardVariants()) {
            INFO(c.regime << " " << v.name);
            const prototypes::PrototypeField field(mesh, libPN, v, 180.0);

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
        const prototypes::PrototypeField field(mesh, libPN, v, 180.0);
        return suite::crossEdgeKink(mesh, edges, [&](std::uint32_t f, glm::vec2 b) {
            return glm::vec3(field.evaluate(f, glm::dvec2(b)));
        });
    };
    const std::vector<prototypes::Variant> variants = prototypes::standardVariants();
    const double pn = kink(variants[0]), pnG = kink(variants[1]);
    INFO("kink pn " << pn << ", pn-g " << pnG);
    CHECK(pnG < 0.25 * pn);
}

TEST_CASE("Method::Cubic is the prototype hpnj-g-sym-half-cadapt25-ktg-midg-fall-cut to its storage rounding on spot_500 and "
          "teapot_499 (36 cut edges)",
          "[prototypes]") {
    const std::vector<prototypes::Variant> variants = prototypes::standardVariants();
    const auto variant = std::find_if(variants.begin(), variants.end(),
                                      [](const prototypes::Variant& v) { return v.name == "hpnj-g-sym-half-cadapt25-ktg-midg-fall-cut"; });
    REQUIRE(variant != variants.end());
    for (const auto& [name, size] : {std::pair{"spot", 500}, std::pair{"teapot", 499}}) {
        INFO(name << "_" << size);
        const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", name, size);
        const Case cases[] = {{"computed", &asset.computed, asset.computed.viewWithoutNormals()},
                              {"baked", &asset.baked, asset.baked.view()}};
        for (const Case& c : cases) {
            INFO(c.regime);
            const NormalField cubic = NormalField::build(c.view, {Method::Cubic, VertexWeighting::Angle, 180.0f});
            const prototypes::PrototypeField field(*c.mesh, cubic, *variant, 180.0);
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
}

namespace {

// PN's mid-edge normal (Vlachos et al.): n_i + n_j reflected in the plane perpendicular to the chord.
glm::dvec3 pnMidEdge(const glm::dvec3& pi, const glm::dvec3& ni, const glm::dvec3& pj, const glm::dvec3& nj) {
    const glm::dvec3 chord = pj - pi, sum = ni + nj;
    return glm::normalize(sum - (2.0 * glm::dot(chord, sum) / glm::dot(chord, chord)) * chord);
}

// The largest distance, over every face's three edges, between the prototype's unnormalized field
// at the edge's midpoint and PN's there, (n_i + 2 m_ij + n_j) / 4.
double largestMidpointGap(const Mesh& mesh, const NormalField& corners, const prototypes::Variant& v) {
    const prototypes::PrototypeField field(mesh, corners, v, 180.0);
    double worst = 0.0;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int j = (k + 1) % 3;
            const glm::dvec3 pi(mesh.positions[mesh.triangles[f][k]]), pj(mesh.positions[mesh.triangles[f][j]]);
            const glm::dvec3 ni = field.vertexNormal(f, k), nj = field.vertexNormal(f, j);
            const glm::dvec3 pn = (ni + 2.0 * pnMidEdge(pi, ni, pj, nj) + nj) / 4.0;
            worst = std::max(worst, glm::length(field.evaluateRaw(f, onEdge(k, j, 0.5)) - pn));
        }
    return worst;
}

}  // namespace

TEST_CASE("The midpoint shift at full weight puts PN's value at every edge's midpoint, and the plain cubic does not", "[prototypes]") {
    const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "spot", 500);
    const Mesh& mesh = asset.computed;
    const NormalField libPN = NormalField::build(mesh.viewWithoutNormals(), {Method::PN, VertexWeighting::Angle, 180.0f});
    // Without the correction (which vanishes on the edges anyway) the raw field is the cubic alone.
    const auto shifted = prototypes::parseVariant("x:mid=1;none"), plain = prototypes::parseVariant("x:none");
    REQUIRE(shifted);
    REQUIRE(plain);
    CHECK(largestMidpointGap(mesh, libPN, *shifted) < 1e-12);
    CHECK(largestMidpointGap(mesh, libPN, *plain) > 1e-2);
}

TEST_CASE("Method::Cubic is at most PN's mean error where PN's mid-edge normal is near exact and the averaging alone was not", "[prototypes]") {
    // The icosphere 80, the UV sphere 32 x 16 and the cylinder 24 x 8 with exact normals: before the kink target and the midpoint shift Cubic was
    // 1.54, 1.29 and 1.04 x PN on them (docs/prototypes.md, section 7).
    const suite::Surface surfaces[] = {suite::icosphere(1), suite::uvSphere(32, 16), suite::cylinder(24, 8)};
    const std::vector<prototypes::Variant> variants = prototypes::standardVariants();
    const auto before = std::ranges::find_if(variants, [](const prototypes::Variant& v) { return v.name == "hpnj-g-sym-half-cadapt25"; });
    REQUIRE(before != variants.end());
    for (const suite::Surface& s : surfaces) {
        INFO(s.name);
        const auto hits = suite::sampleHits(s.mesh, {}, 20000, 1);
        const auto truths = suite::truthAt(hits, s.trueNormal);
        auto mean = [&](const suite::Evaluator& e) { return suite::angularError(hits, e, truths).mean; };
        const NormalField pn = NormalField::build(s.mesh.view(), {Method::PN, VertexWeighting::Angle, 180.0f});
        const NormalField cubic = NormalField::build(s.mesh.view(), {Method::Cubic, VertexWeighting::Angle, 180.0f});
        const prototypes::PrototypeField old(s.mesh, pn, *before, 180.0);
        const double pnMean = mean([&](std::uint32_t f, glm::vec2 b) { return pn.evaluateNormal(f, b); });
        const double cubicMean = mean([&](std::uint32_t f, glm::vec2 b) { return cubic.evaluateNormal(f, b); });
        const double oldMean = mean([&](std::uint32_t f, glm::vec2 b) { return glm::vec3(old.evaluate(f, glm::dvec2(b))); });
        INFO("PN " << pnMean << ", Cubic " << cubicMean << ", before " << oldMean);
        CHECK(cubicMean <= pnMean);
        CHECK(oldMean > pnMean);  // the bad case: the construction without them
    }
    // The kink target: on the icosphere's folds the truth's own kink is not zero, nor is Cubic's.
    const suite::Surface ico = suite::icosphere(1);
    const auto edges = suite::smoothEdges(ico.mesh, {}, 180.0f);
    const NormalField cubic = NormalField::build(ico.mesh.view(), {Method::Cubic, VertexWeighting::Angle, 180.0f});
    const double truth = suite::crossEdgeKink(ico.mesh, edges, ico.trueNormal);
    const double kink = suite::crossEdgeKink(ico.mesh, edges, [&](std::uint32_t f, glm::vec2 b) { return cubic.evaluateNormal(f, b); });
    INFO("kink " << kink << ", truth " << truth);
    CHECK(kink > 0.25 * truth);
    CHECK(kink < truth);
}

TEST_CASE("x: variants set the options their keys name, and unknown keys or malformed values give none", "[prototypes]") {
    const auto v = prototypes::parseVariant("x:kink=1;mid=1;gpow=4;kgate=0.15;mgate=0.2");
    REQUIRE(v);
    CHECK(v->base == prototypes::Base::Hermite);
    CHECK(v->correction == prototypes::Correction::Average);
    CHECK(v->fit.symmetric);
    CHECK(v->fit.constantAlpha == 0.5);
    CHECK(v->fit.adaptiveStep == 0.25);
    CHECK(v->fit.kinkTarget == 1.0);
    CHECK(v->fit.midpoint == 1.0);
    CHECK(v->fit.gatePower == 4.0);
    CHECK(v->fit.kinkGate == 0.15);
    CHECK(v->fit.midGate == 0.2);
    const auto falloff = prototypes::parseVariant("x:kink=1;fall=0.75;fitw=1;aniso=0.5;xpn=0.25");
    REQUIRE(falloff);
    CHECK(falloff->fit.correctionFalloff == 0.75);
    CHECK(falloff->fit.fitWeightPower == 1.0);
    CHECK(falloff->fit.anisotropy == 0.5);
    CHECK(falloff->fit.crossTowardPN == 0.25);
    CHECK(v->fit.correctionFalloff == 0.0);  // x: alone is the construction before the falloff
    const auto none = prototypes::parseVariant("x:none;affine");
    REQUIRE(none);
    CHECK(none->correction == prototypes::Correction::None);
    CHECK(none->fit.affine);
    for (const char* bad : {"x:bogus=1", "x:kink=abc", "x:kink=1x", "x:kink=", "kink=1", ""}) {
        INFO(bad);
        CHECK_FALSE(prototypes::parseVariant(bad));
    }
}
