// The evaluation kernels for each instruction set compute the same normals, on ordinary faces
// and on faces that take the clamping path.

#include "build/pipeline.hpp"
#include "eval/blend.hpp"
#include "eval/kernels.hpp"
#include "eval/records.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>

using namespace bsnormal;
using bsnormal::detail::InstructionSet;
using bsnormal::detail::bestInstructionSet;
using bsnormal::detail::selectKernel;

namespace {

std::vector<InstructionSet> available() {
    std::vector<InstructionSet> sets = {InstructionSet::Scalar};
    if (bestInstructionSet() != InstructionSet::Scalar) sets.push_back(InstructionSet::Sse2);
    if (bestInstructionSet() == InstructionSet::Avx2) sets.push_back(InstructionSet::Avx2);
    return sets;
}

glm::dvec3 faceNormalOf(const Mesh& mesh, std::uint32_t f) {
    const glm::uvec3 t = mesh.triangles[f];
    const glm::dvec3 p0(mesh.positions[t[0]]), p1(mesh.positions[t[1]]), p2(mesh.positions[t[2]]);
    return glm::normalize(glm::cross(p1 - p0, p2 - p0));
}

void tipNormalsAwayFrom(Mesh& mesh, std::uint32_t face, double margin) {
    const glm::uvec3 tri = mesh.triangles[face];
    const glm::dvec3 centroid =
        (glm::dvec3(mesh.positions[tri[0]]) + glm::dvec3(mesh.positions[tri[1]]) + glm::dvec3(mesh.positions[tri[2]])) / 3.0;
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = tri[k];
        const glm::dvec3 n(mesh.normals[v]);
        glm::dvec3 away = glm::dvec3(mesh.positions[v]) - centroid;
        away = glm::normalize(away - glm::dot(away, n) * n);
        glm::dvec3 tipped = n;
        for (double angle = 0.0; angle < 1.6; angle += 1e-3) {
            const glm::dvec3 candidate = std::cos(angle) * n + std::sin(angle) * away;
            bool above = true;
            for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
                for (int j = 0; j < 3; ++j)
                    if (mesh.triangles[f][j] == v) above = above && glm::dot(candidate, faceNormalOf(mesh, f)) >= margin;
            if (!above) break;
            tipped = candidate;
        }
        mesh.normals[v] = glm::vec3(tipped);
    }
}

}  // namespace

TEST_CASE("Kernels: every instruction set gives the same normals", "[kernels]") {
    INFO("best instruction set here: " << detail::toString(bestInstructionSet()));
    suite::Surface sphere = suite::uvSphere(16, 8);
    // Supplied normals of one face's vertices tipped away from it, each as far as keeps it 0.002
    // above all of its faces (above the build's fold margin, so the build keeps them): the
    // B-spline's edge terms then send the blend below faces there, the clamping path. (A normal
    // below a face, the old way to get there, now gives way to the face normal at build time.)
    tipNormalsAwayFrom(sphere.mesh, 40, 0.002);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(-0.1f, 1.1f);
    std::size_t clampedFaces = 0;
    for (const Mesh& mesh : {sphere.mesh, suite::torus(24, 8).mesh})
        for (Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic})
            for (bool supplied : {true, false}) {
                const auto field =
                    detail::buildFieldStorage(supplied ? mesh.view() : mesh.viewWithoutNormals(), {method});
                const void* records = field->records();
                const auto reference = selectKernel(field.get(), InstructionSet::Scalar);
                for (InstructionSet isa : available()) {
                    INFO("method " << toString(method) << ", " << detail::toString(isa) << (supplied ? ", supplied" : ""));
                    const auto kernel = selectKernel(field.get(), isa);
                    double worst = 0.0, worstClamped = 0.0;
                    clampedFaces += field->clampedFaces.size();
                    for (std::uint32_t f = 0; f < field->faceCount; ++f) {
                        const bool clamped = std::binary_search(field->clampedFaces.begin(), field->clampedFaces.end(), f);
                        for (int i = 0; i < 16; ++i) {
                            float u = unit(rng), v = unit(rng);
                            if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
                            u = std::max(u, 0.0f), v = std::max(v, 0.0f);
                            // Cubic's in the closed triangle: the points above reach 0.1 beyond it,
                            // where its kernels need not agree (the scalar one and the divided form
                            // keep t in [0, 1], the fast form has no t).
                            if (method == Method::Cubic && u + v > 1.0f) u /= u + v, v = 1.0f - u;
                            const double angle = test::degreesBetween(kernel(records, field.get(), f, {u, v}),
                                                                      reference(records, field.get(), f, {u, v}));
                            (clamped ? worstClamped : worst) = std::max(clamped ? worstClamped : worst, angle);
                        }
                    }
                    // Different operation order (FMA, shuffles) moves the last bits; the clamping
                    // path's projection onto the face plane amplifies that near grazing.
                    CHECK(worst <= 5e-5);
                    CHECK(worstClamped <= 1e-3);
                }
            }
    CHECK(clampedFaces > 0);  // the clamping path was taken (BSpline, supplied normals: 3 faces)
}

TEST_CASE("Kernels: the field evaluates with the best instruction set", "[kernels]") {
    const Mesh mesh = suite::torus(24, 8).mesh;
    const auto field = NormalField::build(mesh.view(), {Method::BSpline});
    const auto storage = detail::buildFieldStorage(mesh.view(), {Method::BSpline});  // the same, deterministically
    const auto best = selectKernel(storage.get());
    for (std::uint32_t f = 0; f < field.faceCount(); f += 7)
        CHECK(field.evaluateNormal(f, {0.2f, 0.3f}) == best(storage->records(), storage.get(), f, {0.2f, 0.3f}));
}

TEST_CASE("Records: each method keeps only what it reads", "[kernels][memory]") {
    const Mesh mesh = suite::torus(48, 12).mesh;  // closed: one fan per vertex, nothing clamped
    const double faces = double(mesh.triangles.size()), fans = double(mesh.positions.size());
    auto perFace = [&](Method m) { return double(NormalField::build(mesh.viewWithoutNormals(), {m}).memoryBytes()) / faces; };
    CHECK(perFace(Method::Flat) == 12.0);                      // a face normal
    CHECK(perFace(Method::Phong) == 12.0 + 16.0 * fans / faces);  // three indices, and the normals
    CHECK(perFace(Method::PN) == 64.0);                        // one cache line, self-contained
    CHECK(perFace(Method::BSpline) == 64.0);
    CHECK(perFace(Method::Cubic) == 128.0);  // two cache lines, self-contained
}

TEST_CASE("Records: the build rounds stored values as std::lround does, halves away from zero, ties and their neighbours included", "[kernels][memory]") {
    std::vector<double> values = {0.0, -0.0, 0.49999999999999994, -0.49999999999999994, 0x1p31, -0x1p31,
                                  0x1p31 - 0.5, -0x1p31 + 0.5, 1e300, -1e300, 4503599627370497.0};
    for (int k = -70000; k <= 70000; ++k) {  // every half-integer of the int16 range and beyond, and its neighbours
        const double tie = 0.5 * k;
        values.insert(values.end(), {tie, std::nextafter(tie, -1e9), std::nextafter(tie, 1e9)});
    }
    std::mt19937 random(7);
    std::uniform_real_distribution<double> anywhere(-40000.0, 40000.0);
    for (int i = 0; i < 100000; ++i) values.push_back(anywhere(random));
    std::size_t differing = 0;
    for (const double x : values) differing += detail::roundHalfAway(x) != std::lround(x) ? 1 : 0;
    CHECK(differing == 0);
    CHECK(detail::roundHalfAway(2.5) == 3);
    CHECK(detail::roundHalfAway(-2.5) == -3);
    CHECK(detail::roundHalfAway(32766.5) == 32767);
}

TEST_CASE("Cubic records: both faces of a joined edge store the same edge controls, bit for bit", "[kernels][cubic]") {
    for (const Mesh& mesh : {suite::irregularTorus(24, 8, 5).mesh, suite::jitteredIcosphere(2, 3).mesh, suite::cube(3).mesh})
        for (const bool supplied : {false, true}) {
            const auto storage = detail::buildFieldStorage(supplied ? mesh.view() : mesh.viewWithoutNormals(), {Method::Cubic});
            std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, int>> byDirectedEdge;
            for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
                for (int k = 0; k < 3; ++k) byDirectedEdge[{mesh.triangles[f][k], mesh.triangles[f][(k + 1) % 3]}] = {f, k};
            std::size_t joined = 0, different = 0;
            for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
                for (int k = 0; k < 3; ++k) {
                    const int l = (k + 1) % 3;
                    const auto other = byDirectedEdge.find({mesh.triangles[f][l], mesh.triangles[f][k]});
                    if (other == byDirectedEdge.end()) continue;
                    const auto [g, kg] = other->second;
                    if (storage->vertexNormal(f, k) != storage->vertexNormal(g, (kg + 1) % 3) ||
                        storage->vertexNormal(f, l) != storage->vertexNormal(g, kg))
                        continue;
                    ++joined;
                    const detail::CubicFace &a = storage->cubic[f], &b = storage->cubic[g];
                    for (int i = 0; i < 3; ++i)
                        different += a.edge[k][0][i] != b.edge[kg][1][i] || a.edge[k][1][i] != b.edge[kg][0][i];
                }
            INFO("supplied normals " << supplied);
            CHECK(joined > 100);
            CHECK(different == 0);
        }
}

TEST_CASE("Cubic's correction reaches a quarter less far to a face's centroid where its corner normals agree, and not at all less where they spread, with the same cross-edge derivative", "[kernels][cubic]") {
    // One face, all corner normals up, no edge offsets, a correction on edge 0 alone (V = 1000 units
    // along x at t = 0, 1/2, 1, scale 1): the blend's x is then the correction's term alone.
    auto face = [](std::uint8_t centre) {
        detail::CubicFace r{};
        for (auto& n : r.normal) n[2] = 1.0f;
        for (auto& v : r.correction[0]) v[0] = 1000;
        r.centre = centre;
        r.flags = std::uint8_t(detail::kCubicCorrectionBias << detail::kCubicCorrectionShift);
        return r;
    };
    const detail::CubicFace agree = face(0), spread = face(255);  // fade 0: falloff 0.75; fade 1: none
    REQUIRE(agree.correctionScale() == 1.0f);
    auto x = [](const detail::CubicFace& r, float w2) {
        const float w0 = 0.5f * (1.0f - w2);
        return double(detail::cubicBlendScalar(r, 1.0f, {w0, w0, w2}).x);
    };
    // At the centroid: omega_0 = 1/3, lambda_0 = 1/3 without the falloff, (1/3) (1 - 0.75 / 3) with it.
    CHECK(x(spread, 1.0f / 3.0f) == Approx(1000.0 / 9.0).epsilon(1e-5));
    CHECK(x(agree, 1.0f / 3.0f) == Approx(0.75 * 1000.0 / 9.0).epsilon(1e-5));
    // Next to edge 0 both rise alike: the derivative across the edge is the same.
    const float h = 1e-3f;
    CHECK(x(agree, h) / x(spread, h) == Approx(1.0 - 0.75 * h).epsilon(1e-5));
    CHECK(x(agree, 0.0f) == 0.0);  // and the correction still vanishes on the edge
}

// The build flags a face for the clamping path unless a bound shows its blend stays above the face
// (docs/method.md, section 7, "The hemisphere"; Cubic's bound: section 10). The kernels only
// normalize the blends of the other faces, so the bound must hold: no unflagged face may have a
// blend below it. Checked on the real assets, where Cubic's bound is closest to binding (its
// centroid, where the correction's weights reach their 1/3, and points around it included).
TEST_CASE("Kernels: no face off the clamping path has a blend below it", "[kernels][hemisphere]") {
    const std::filesystem::path dir = BSNORMAL_TEST_REALASSETS;
    REQUIRE(std::filesystem::is_directory(dir));
    std::vector<Mesh> meshes;
    for (const char* name : {"armadillo_500_baked.obj", "fandisk_500_baked.obj", "spot_500_baked.obj", "teapot_499_baked.obj",
                             "bunny_500_baked.obj", "armadillo_2000_baked.obj"})
        meshes.push_back(loadMesh(dir / name));
    // And supplied normals tipped as far as the fold rule lets them (the first test's sphere).
    suite::Surface sphere = suite::uvSphere(16, 8);
    for (std::uint32_t face : {40u, 70u, 100u}) tipNormalsAwayFrom(sphere.mesh, face, 0.002);
    meshes.push_back(sphere.mesh);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<glm::vec2> points = {{1.0f / 3.0f, 1.0f / 3.0f}, {0.5f, 0.5f}, {0.0f, 0.5f}, {0.5f, 0.0f}};
    for (int i = 0; i < 60; ++i) {
        float u = unit(rng), v = unit(rng);
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;
        points.push_back({u, v});
    }
    for (int i = 0; i <= 16; ++i)  // and a grid, corners and edges included
        for (int j = 0; i + j <= 16; ++j) points.push_back({float(i) / 16.0f, float(j) / 16.0f});
    std::size_t checked = 0, flagged = 0, cubicFaces = 0, cubicFlagged = 0;
    for (const Mesh& mesh : meshes)
        for (const bool supplied : {true, false})
            for (Method method : {Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
                const auto s = detail::buildFieldStorage(supplied ? mesh.view() : mesh.viewWithoutNormals(), {method});
                if (method == Method::Cubic) cubicFaces += s->faceCount, cubicFlagged += s->clampedFaces.size();
                double lowest = 1.0;
                for (std::uint32_t f = 0; f < s->faceCount; ++f) {
                    if (std::binary_search(s->clampedFaces.begin(), s->clampedFaces.end(), f)) {
                        ++flagged;
                        continue;
                    }
                    const glm::dvec3 ng = faceNormalOf(mesh, f);
                    if (!std::isfinite(ng.x)) continue;  // a degenerate face: flagged or flat
                    for (const glm::vec2 p : points) {
                        const detail::Weights w = detail::weightsOf(p.x, p.y);
                        glm::vec3 blend;
                        switch (method) {
                        case Method::Phong: blend = detail::phongBlendScalar(s->phong[f], s->vertexNormals.data(), w); break;
                        case Method::PN: blend = detail::pnBlendScalar(s->pn[f], w); break;
                        case Method::BSpline: blend = detail::bsplineBlendScalar(s->bspline[f], s->midScale, s->skewScale, w); break;
                        default: blend = detail::cubicBlendScalar(s->cubic[f], s->edgeScale, w); break;
                        }
                        lowest = std::min(lowest, glm::dot(glm::dvec3(blend), ng));
                        ++checked;
                    }
                }
                INFO(toString(method) << (supplied ? ", supplied normals" : ", computed normals"));
                CHECK(lowest > 0.0);
            }
    CHECK(checked > 100000);
    CHECK(flagged > 0);
    // And Cubic's bound is tight enough to leave most faces of these meshes off the path: it
    // counts only what the correction can take away along the face normal, where it can (with
    // the largest stored value taken as a drop everywhere, over 5% of these faces were flagged; now
    // 0.5%).
    INFO(cubicFlagged << " of " << cubicFaces << " Cubic faces flagged");
    CHECK(cubicFlagged * 100 <= cubicFaces * 2);
}

// Cubic's AVX2 kernel scales the blend by M = (sum of a_j^2) s_0^2 s_1^2 s_2^2, which falls like
// eps^4 within eps of a corner; below 2^-40 (eps about 1e-3) it takes the divided form, where the
// scaled one would underflow. Points on both sides of that switch and far past it, next to every
// corner and edge, in every instruction set, one hit at a time and in a batch. (About 1e-20
// from a corner the divided form took the reciprocal of a subnormal sum: NaN, before.)
TEST_CASE("Kernels: Cubic near corners and edges gives finite unit normals, the scalar kernel's, one hit or many",
          "[kernels][cubic]") {
    std::vector<glm::vec2> points;
    for (const float eps : {1e-2f, 3e-3f, 1e-3f, 3e-4f, 1e-4f, 1e-6f, 1e-9f, 1e-20f, 1e-30f, 0.0f})
        for (const glm::vec2 p : {glm::vec2(eps, eps), glm::vec2(1.0f - 2.0f * eps, eps), glm::vec2(eps, 1.0f - 2.0f * eps),
                                  glm::vec2(0.5f, eps), glm::vec2(eps, 0.5f), glm::vec2(0.5f - eps, 0.5f)})
            points.push_back(p);
    for (const Mesh& mesh : {suite::torus(24, 8).mesh, suite::irregularTorus(24, 8, 3).mesh})
        for (const bool supplied : {false, true}) {
            const auto field = detail::buildFieldStorage(supplied ? mesh.view() : mesh.viewWithoutNormals(), {Method::Cubic});
            const void* records = field->records();
            const auto reference = selectKernel(field.get(), InstructionSet::Scalar);
            std::vector<Hit> hits;
            for (std::uint32_t f = 0; f < field->faceCount; ++f)
                for (const glm::vec2 p : points) hits.push_back({f, p});
            for (InstructionSet isa : available()) {
                INFO(detail::toString(isa) << (supplied ? ", supplied normals" : ", computed normals"));
                const auto kernel = selectKernel(field.get(), isa);
                std::vector<glm::vec3> batch(hits.size());
                detail::evaluateMany(*field, hits, batch, isa);
                std::size_t notUnit = 0, different = 0;
                double worst = 0.0;
                for (std::size_t i = 0; i < hits.size(); ++i) {
                    const glm::vec3 n = kernel(records, field.get(), hits[i].face, hits[i].barycentric);
                    notUnit += !test::isUnit(n);
                    different += n != batch[i];
                    worst = std::max(worst, test::degreesBetween(n, reference(records, field.get(), hits[i].face, hits[i].barycentric)));
                }
                CHECK(notUnit == 0);
                CHECK(different == 0);
                CHECK(worst <= 5e-5);
            }
        }
}
