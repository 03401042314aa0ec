// NormalField::evaluateNormalDerivatives and textureDerivatives (docs/method.md, section 11):
// against finite differences of evaluateNormal on every surface of the suite and every real asset,
// every method; the normal bit for bit evaluateNormal's, tangential derivatives, zero for Flat,
// the batch form bit for bit the single one, the lifted blends, and the uv helper's inverse and
// its fallback for degenerate mappings.
//
// The reference. The field is evaluated in float, so a finite difference of it carries the
// rounding of its samples divided by the step, and the field may bend fast (Cubic's correction
// near a corner, whose weights are rational): no single step serves everywhere. The reference is
// Richardson-extrapolated central differences, R(h) = (4 D(h) - D(2h)) / 3 with
// D(h) = (f(x + h) - f(x - h)) / 2h (the h^2 error term cancels, h^4 f^(5) / 30 is left), at
// h = 2^-6 .. 2^-9, taking the one after the smallest change |R(h) - R(h / 2)| (Ridders' choice of
// step, as in Numerical Recipes' dfridr). Its own error bound is that change plus what rounding can
// do, 1.5 sqrt(3) 2^-22 / h (2^-22 per component and sample: the noise measured on nearly flat
// fandisk faces is up to 1.5 of it). The widest stencil reaches 2h = 0.03125, so every sample of a
// point at least 0.05 from every edge stays inside the face; centres and steps are multiples of
// 2^-12, exact in float.
//
// Each comparison allows the issue's tolerance, |difference| <= 1e-3 |derivative| + 1e-5 per unit
// barycentric, plus the reference's bound. The bound matters only where the derivative is tiny
// (the rounding allowance is 4e-5 at h = 2^-6, above the issue's 1e-5): measured, 0.03% of the
// comparisons need it (169 of 597440 on the suite, 961 of 2799822 on the real assets) and the
// largest |difference| is 0.18 of what is allowed; the test fails if more than 0.2% need it.
// BSNORMAL_DERIVATIVE_STATS=1 prints these figures per mesh and method.

#include "mesh_files.hpp"
#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <bsnormal/texture_derivatives.hpp>

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

using namespace bsnormal;

namespace {

constexpr float kStep = 1.0f / 64.0f;
constexpr double kRelative = 1e-3, kAbsolute = 1e-5;  // the issue's tolerance
// What rounding can do to R(h), times h: each sample's components off by at most 2^-22 (two units
// in the last place near 1; the noise measured on flat fandisk faces is up to 1.5), times the
// stencil's 1.5 / h per component, times sqrt 3 for the length.
constexpr double kRounding = 1.5 * 0x1p-22 * 1.7320508075688772;

// Points with every barycentric at least 0.05 (in units of 2^-10: 52 / 1024 = 0.0508).
std::vector<glm::vec2> interiorPoints() {
    const int at[][2] = {{341, 341}, {52, 52}, {920, 52}, {52, 920}, {600, 200}, {200, 600}, {100, 450}, {450, 100}};
    std::vector<glm::vec2> points;
    for (const auto& p : at) points.emplace_back(float(p[0]) / 1024.0f, float(p[1]) / 1024.0f);
    return points;
}

// The analytic surfaces of tools/suite/surfaces.hpp, every one.
std::vector<suite::Surface> allSurfaces() {
    return {suite::uvSphere(32, 16),         suite::icosphere(1),        suite::torus(48, 12),
            suite::irregularTorus(24, 8, 7), suite::jitteredIcosphere(2, 3), suite::ellipsoid(24, 12),
            suite::cylinder(16, 4),          suite::cone(32),            suite::planarLattice(6),
            suite::cube(2)};
}

struct Case {
    std::string name;
    Mesh mesh;
    MeshView view;
    float crease;
};

// Every surface with its exact normals and with computed ones, at its own crease angle.
std::vector<Case> suiteCases() {
    std::vector<Case> cases;
    for (suite::Surface& s : allSurfaces()) {
        cases.push_back({s.name + ", exact normals", s.mesh, {}, s.creaseAngleDegrees});
        cases.back().view = cases.back().mesh.view();
        cases.push_back({s.name + ", computed normals", std::move(s.mesh), {}, s.creaseAngleDegrees});
        cases.back().view = cases.back().mesh.viewWithoutNormals();
    }
    return cases;
}

// data/realasset, every file with its own normals where it has them (the _baked ones).
std::vector<Case> realAssetCases() {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(test::meshDir().parent_path() / "realasset"))
        if (entry.path().extension() == ".obj") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::vector<Case> cases;
    for (const auto& file : files) {
        cases.push_back({file.filename().string(), loadMesh(file), {}, 180.0f});
        cases.back().view = cases.back().mesh.view();
    }
    return cases;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Where the stencil's samples lie with respect to the face plane: all well above it (the blend is
// never lifted there), all within 1e-4 of it (lifted, for a flagged BSpline or Cubic face), or
// mixed (the kink of the lift may be inside: no finite difference is meaningful).
enum class Side { Above, Lifted, Mixed };

struct Stencil {
    glm::dvec3 derivative;  // the Richardson-extrapolated central difference
    double uncertainty;     // its own error bound: rounding at its step, and the change to the next
    Side side;
};

// Along u (direction 0, v fixed) or v (direction 1, u fixed): Richardson-extrapolated central
// differences R(h) = (4 D(h) - D(2h)) / 3 at h = 2^-6 .. 2^-9, of which the one after the
// smallest change |R(h) - R(h / 2)| (Ridders' choice of step, as in Numerical Recipes' dfridr):
// large steps lose to the h^4 term where the field bends fast (Cubic's correction near a corner),
// small ones to rounding.
Stencil finiteDifference(const NormalField& field, std::uint32_t face, glm::vec2 at, int direction,
                         const glm::dvec3& faceNormal) {
    bool above = true, lifted = true;
    auto sample = [&](float offset) {
        glm::vec2 p = at;
        p[direction] += offset;  // exact: multiples of 2^-12 below 1
        const glm::dvec3 n(field.evaluateNormal(face, p));
        const double height = glm::dot(n, faceNormal);
        above = above && height > 1e-3;
        lifted = lifted && height < 1e-4;
        return n;
    };
    constexpr int kSteps = 4;
    glm::dvec3 r[kSteps];
    for (int j = 0; j < kSteps; ++j) {
        const float h = kStep / float(1 << j);
        const glm::dvec3 d1 = (sample(h) - sample(-h)) / (2.0 * double(h));
        const glm::dvec3 d2 = (sample(2.0f * h) - sample(-2.0f * h)) / (4.0 * double(h));
        r[j] = (4.0 * d1 - d2) / 3.0;
    }
    int best = 0;
    for (int j = 1; j + 1 < kSteps; ++j)
        if (glm::length(r[j] - r[j + 1]) < glm::length(r[best] - r[best + 1])) best = j;
    const double h = double(kStep) / double(1 << (best + 1));
    return {r[best + 1], glm::length(r[best] - r[best + 1]) + kRounding / h, above ? Side::Above : lifted ? Side::Lifted : Side::Mixed};
}

struct Tally {
    std::size_t compared = 0, failed = 0, skipped = 0, notIdentical = 0, notTangential = 0, notFinite = 0;
    std::size_t beyondIssue = 0;  // differences above the issue's tolerance alone (the reference's own error)
    double worst = 0.0;           // largest |difference| / allowed
    double worstUncertainty = 0.0;
};

// A denser set for the search of lifted points: a grid of step 2^-5 with every barycentric at
// least 0.05 (in units of 2^-10 again).
std::vector<glm::vec2> interiorGrid() {
    std::vector<glm::vec2> points;
    for (int i = 64; i <= 1024 - 128; i += 32)
        for (int j = 64; i + j <= 1024 - 64; j += 32) points.emplace_back(float(i) / 1024.0f, float(j) / 1024.0f);
    return points;
}

// Every face with a normal of its own, at `points`: the single form against evaluateNormal and
// against the finite differences of the stencils on `side`.
void compare(const NormalField& field, const Mesh& mesh, Side side, Tally& t,
             const std::vector<glm::vec2>& points = interiorPoints()) {
    for (std::uint32_t face = 0; face < field.faceCount(); ++face) {
        const glm::dvec3 faceNormal = test::faceNormal(mesh, face);
        if (faceNormal == glm::dvec3(0.0)) continue;
        for (const glm::vec2 at : points) {
            const NormalDerivatives d = field.evaluateNormalDerivatives(face, at);
            t.notIdentical += d.normal != field.evaluateNormal(face, at);
            t.notFinite += !finite(d.dndu) || !finite(d.dndv);
            const glm::vec3 derivative[2] = {d.dndu, d.dndv};
            for (int direction = 0; direction < 2; ++direction) {
                const glm::dvec3 analytic(derivative[direction]);
                t.notTangential += std::abs(glm::dot(glm::dvec3(d.normal), analytic)) > 1e-5 * (1.0 + glm::length(analytic));
                const Stencil s = finiteDifference(field, face, at, direction, faceNormal);
                if (s.side != side) {
                    ++t.skipped;
                    continue;
                }
                const double issue = kRelative * glm::length(analytic) + kAbsolute;
                const double allowed = issue + s.uncertainty;
                const double difference = glm::length(s.derivative - analytic);
                t.beyondIssue += difference > issue;
                t.worst = std::max(t.worst, difference / allowed);
                t.worstUncertainty = std::max(t.worstUncertainty, s.uncertainty);
                t.failed += !(difference <= allowed);
                ++t.compared;
            }
        }
    }
}

void checkAgainstFiniteDifferences(const std::vector<Case>& cases) {
    std::size_t compared = 0, beyondIssue = 0;
    for (const Case& c : cases)
        for (const Method method : test::kMethods) {
            const NormalField field = NormalField::build(c.view, {method, VertexWeighting::Angle, c.crease});
            Tally t;
            compare(field, c.mesh, Side::Above, t);
            INFO(c.name << ", " << toString(method) << ": " << t.compared << " compared, " << t.skipped
                        << " skipped near the face plane, " << t.beyondIssue << " beyond the issue's tolerance alone,"
                        << " worst |difference| / allowed " << t.worst << ", largest uncertainty " << t.worstUncertainty);
            if (std::getenv("BSNORMAL_DERIVATIVE_STATS"))
                std::printf("%s %s compared %zu skipped %zu beyondIssue %zu worst %.3g uncertainty %.3g\n", c.name.c_str(),
                            std::string(toString(method)).c_str(), t.compared, t.skipped, t.beyondIssue, t.worst,
                            t.worstUncertainty);
            CHECK(t.compared > 0);
            CHECK(t.failed == 0);
            CHECK(t.notIdentical == 0);
            CHECK(t.notTangential == 0);
            CHECK(t.notFinite == 0);
            // Skipped stencils come near the face plane, which Phong's and PN's blends never reach here.
            if (method == Method::Phong || method == Method::PN || method == Method::Flat) CHECK(t.skipped == 0);
            compared += t.compared;
            beyondIssue += t.beyondIssue;
        }
    // The reference's rounding allowance matters only on nearly flat faces: almost every
    // comparison meets the issue's tolerance alone (measured: 0.035% do not, on the real assets).
    INFO(beyondIssue << " of " << compared << " comparisons beyond the issue's tolerance alone");
    CHECK(beyondIssue * 500 <= compared);
}

}  // namespace

TEST_CASE("Normal derivatives match finite differences of evaluateNormal on every suite surface, every method",
          "[derivatives]") {
    checkAgainstFiniteDifferences(suiteCases());
}

TEST_CASE("Normal derivatives match finite differences of evaluateNormal on every real asset, every method",
          "[derivatives][real]") {
    checkAgainstFiniteDifferences(realAssetCases());
}

TEST_CASE("Normal derivatives where BSpline and Cubic lift the blend are those of the lifted function",
          "[derivatives][real]") {
    // Flagged faces whose blend is lifted over a whole stencil: the baked real assets have them
    // (docs/method.md, sections 7 and 10).
    // Every asset at the usual points, and the three where those points met lifted stencils on the
    // denser grid. Cubic's bound flags many faces (method.md, section 10), but at none of these
    // points is a whole Cubic stencil lifted: its lift goes through the same finishing code.
    std::size_t lifted[2] = {0, 0};
    const std::vector<glm::vec2> grid = interiorGrid();
    for (const Case& c : realAssetCases())
        for (const Method method : {Method::BSpline, Method::Cubic}) {
            const NormalField field = NormalField::build(c.view, {method, VertexWeighting::Angle, c.crease});
            const bool dense = method == Method::BSpline &&
                               (c.name == "fandisk_1000.obj" || c.name == "fandisk_2000.obj" || c.name == "teapot_2000_baked.obj");
            Tally t;
            compare(field, c.mesh, Side::Lifted, t, dense ? grid : interiorPoints());
            INFO(c.name << ", " << toString(method) << ": " << t.compared << " lifted stencils, worst "
                        << t.worst);
            CHECK(t.failed == 0);
            CHECK(t.notIdentical == 0);
            CHECK(t.notTangential == 0);
            lifted[method == Method::Cubic] += t.compared;
        }
    INFO("lifted stencils compared: BSpline " << lifted[0] << ", Cubic " << lifted[1]);
    CHECK(lifted[0] > 0);  // else this test checked nothing
}

TEST_CASE("Normal derivatives are zero for Flat, and the normal is evaluateNormal's at corners and edges too",
          "[derivatives]") {
    const suite::Surface torus = suite::torus(24, 8);
    for (const Method method : test::kMethods) {
        const NormalField field = NormalField::build(torus.mesh.view(), {method, VertexWeighting::Angle, 180.0f});
        std::size_t different = 0, nonZero = 0, notFinite = 0;
        for (std::uint32_t face = 0; face < field.faceCount(); ++face)
            for (const glm::vec2 at : test::closedTriangleGrid(4)) {
                const NormalDerivatives d = field.evaluateNormalDerivatives(face, at);
                different += d.normal != field.evaluateNormal(face, at);
                nonZero += d.dndu != glm::vec3(0.0f) || d.dndv != glm::vec3(0.0f);
                notFinite += !finite(d.dndu) || !finite(d.dndv);
            }
        INFO(toString(method));
        CHECK(different == 0);
        CHECK(notFinite == 0);
        if (method == Method::Flat)
            CHECK(nonZero == 0);
        else
            CHECK(nonZero > 0);
    }
}

// Ray tracers' barycentrics fall just outside an edge by rounding all the time: there the
// derivatives must be those just inside. (Cubic once held a negative weight at 0 to keep its
// correction bounded 1e-6 outside the triangle; dn/du then jumped by 1.7 times its size across the
// edge. It keeps t_k in [0, 1] instead: docs/method.md, section 10, "Hemisphere".)
TEST_CASE("Normal derivatives are continuous across an edge for hits just outside it, every method",
          "[derivatives]") {
    const suite::Surface torus = suite::irregularTorus(24, 8, 3);
    for (const Method method : test::kMethods) {
        const NormalField field = NormalField::build(torus.mesh.viewWithoutNormals(), {method});
        double worst = 0.0;
        for (std::uint32_t face = 0; face < field.faceCount(); ++face)
            for (const float t : {0.2f, 0.5f, 0.8f}) {
                // Across edge 0 (v = 0) and edge 2 (u = 0), 2e-7 inside and outside.
                for (const auto& [inside, outside] : {std::pair{glm::vec2(t, 2e-7f), glm::vec2(t, -2e-7f)},
                                                      std::pair{glm::vec2(2e-7f, t), glm::vec2(-2e-7f, t)}}) {
                    const NormalDerivatives a = field.evaluateNormalDerivatives(face, inside);
                    const NormalDerivatives b = field.evaluateNormalDerivatives(face, outside);
                    const double size = glm::length(a.dndu) + glm::length(a.dndv) + 1e-3;
                    worst = std::max(worst, double(glm::length(a.dndu - b.dndu) + glm::length(a.dndv - b.dndv)) / size);
                }
            }
        INFO(toString(method));
        CHECK(worst <= 0.02);
    }
}

TEST_CASE("Normal derivatives: the batch form is the single form bit for bit", "[derivatives]") {
    const suite::Surface sphere = suite::uvSphere(16, 8);
    for (const Method method : test::kMethods) {
        const NormalField field = NormalField::build(sphere.mesh.view(), {method, VertexWeighting::Angle, 180.0f});
        const std::vector<Hit> hits = suite::uniformFaceHits(field.faceCount(), 2001, 5);
        std::vector<NormalDerivatives> batch(hits.size());
        field.evaluateNormalDerivatives(hits, batch);
        std::size_t different = 0;
        for (std::size_t i = 0; i < hits.size(); ++i) {
            const NormalDerivatives d = field.evaluateNormalDerivatives(hits[i].face, hits[i].barycentric);
            different += d.normal != batch[i].normal || d.dndu != batch[i].dndu || d.dndv != batch[i].dndv;
        }
        INFO(toString(method));
        CHECK(different == 0);
        field.evaluateNormalDerivatives({}, {});  // an empty batch touches nothing
    }
}

TEST_CASE("textureDerivatives inverts a known affine uv mapping", "[derivatives][texture]") {
    const glm::vec3 ddu(1.0f, -2.0f, 0.5f), ddv(0.25f, 3.0f, -1.0f);
    // s = 2u, t = v / 2: d/ds = (d/du) / 2, d/dt = 2 d/dv.
    const TextureDerivatives scaled = textureDerivatives(ddu, ddv, {0.0f, 0.0f}, {2.0f, 0.0f}, {0.0f, 0.5f});
    CHECK_FALSE(scaled.degenerate);
    CHECK(glm::length(scaled.dds - 0.5f * ddu) < 1e-6f);
    CHECK(glm::length(scaled.ddt - 2.0f * ddv) < 1e-6f);
    // Swapped axes: s = v, t = u.
    const TextureDerivatives swapped = textureDerivatives(ddu, ddv, {3.0f, 1.0f}, {3.0f, 2.0f}, {4.0f, 1.0f});
    CHECK_FALSE(swapped.degenerate);
    CHECK(glm::length(swapped.dds - ddv) < 1e-6f);
    CHECK(glm::length(swapped.ddt - ddu) < 1e-6f);
    // A sheared, offset mapping: the chain rule back gives the barycentric derivatives.
    const glm::vec2 uv0(0.3f, -0.7f), uv1(1.1f, -0.2f), uv2(0.1f, 0.9f);
    const TextureDerivatives sheared = textureDerivatives(ddu, ddv, uv0, uv1, uv2);
    CHECK_FALSE(sheared.degenerate);
    const glm::vec2 e1 = uv1 - uv0, e2 = uv2 - uv0;
    CHECK(glm::length(sheared.dds * e1.x + sheared.ddt * e1.y - ddu) < 1e-5f);
    CHECK(glm::length(sheared.dds * e2.x + sheared.ddt * e2.y - ddv) < 1e-5f);
}

TEST_CASE("textureDerivatives of a field: dn/ds matches a finite difference along s", "[derivatives][texture]") {
    // uv = (s, t) with s = u + v / 2, t = v: moving along s at fixed t is moving along u.
    const suite::Surface sphere = suite::icosphere(1);
    const NormalField field = NormalField::build(sphere.mesh.view(), {Method::BSpline, VertexWeighting::Angle, 180.0f});
    const glm::vec2 uv0(0.0f, 0.0f), uv1(1.0f, 0.0f), uv2(0.5f, 1.0f);
    const glm::vec2 at(0.25f, 0.375f);
    const TextureDerivatives t = textureDerivatives(field.evaluateNormalDerivatives(3, at), uv0, uv1, uv2);
    CHECK_FALSE(t.degenerate);
    // d/dt at fixed s: v changes by dt and u by -dt/2.
    const float h = kStep;
    const glm::dvec3 alongS = (glm::dvec3(field.evaluateNormal(3, {at.x + h, at.y})) -
                               glm::dvec3(field.evaluateNormal(3, {at.x - h, at.y}))) / (2.0 * h);
    const glm::dvec3 alongT = (glm::dvec3(field.evaluateNormal(3, {at.x - h / 2, at.y + h})) -
                               glm::dvec3(field.evaluateNormal(3, {at.x + h / 2, at.y - h}))) / (2.0 * h);
    // Plain central differences (h^2 error) at this step: 1e-3 of the derivative's size is ample.
    CHECK(glm::length(alongS - glm::dvec3(t.dds)) < 1e-3 * glm::length(alongS) + 1e-4);
    CHECK(glm::length(alongT - glm::dvec3(t.ddt)) < 1e-3 * glm::length(alongT) + 1e-4);
}

TEST_CASE("textureDerivatives falls back to the barycentric derivatives for degenerate uv mappings",
          "[derivatives][texture][bad]") {
    const glm::vec3 ddu(1.0f, -2.0f, 0.5f), ddv(0.25f, 3.0f, -1.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const glm::vec2 mappings[][3] = {
        {{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}},        // zero area: one point
        {{0.0f, 0.0f}, {1.0f, 1.0f}, {2.0f, 2.0f}},        // collinear
        {{0.0f, 0.0f}, {1.0f, 0.0f}, {2.0f, 1e-7f}},       // collinear to a ten-millionth
        {{0.1f, 0.3f}, {0.1f, 0.3f}, {0.9f, 0.4f}},        // two corners at one point
        {{0.0f, 0.0f}, {nan, 0.0f}, {0.0f, 1.0f}},         // not a number
        {{0.0f, 0.0f}, {inf, 0.0f}, {0.0f, 1.0f}},         // infinite
        {{0.0f, 0.0f}, {1e-40f, 0.0f}, {0.0f, 1e-40f}},    // denormal: the inverse overflows float
    };
    for (const auto& uv : mappings) {
        INFO(uv[0].x << " " << uv[0].y << ", " << uv[1].x << " " << uv[1].y << ", " << uv[2].x << " " << uv[2].y);
        const TextureDerivatives t = textureDerivatives(ddu, ddv, uv[0], uv[1], uv[2]);
        CHECK(t.degenerate);
        CHECK(t.dds == ddu);
        CHECK(t.ddt == ddv);
    }
    // Thin but invertible, and tiny but invertible: not degenerate, finite.
    for (const auto& uv : {std::array<glm::vec2, 3>{{{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1e-3f}}},
                           std::array<glm::vec2, 3>{{{0.0f, 0.0f}, {1e-20f, 0.0f}, {0.0f, 1e-20f}}}}) {
        const TextureDerivatives t = textureDerivatives(ddu, ddv, uv[0], uv[1], uv[2]);
        CHECK_FALSE(t.degenerate);
        CHECK((finite(t.dds) && finite(t.ddt)));
    }
}
