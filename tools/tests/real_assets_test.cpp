// The real assets' truth (tools/suite/closest_point.hpp, real_assets.hpp): the closest point of a
// triangle in each of its regions, the box tree against a loop over every triangle, the frame the
// coarse assets share with their dense originals, the truth at a coarse vertex, and a small run.

#include "closest_point.hpp"
#include "real_assets.hpp"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

using namespace bsnormal;

namespace {

const std::filesystem::path kData = BSNORMAL_DATA_DIR;

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

}  // namespace

TEST_CASE("Closest point on a triangle: the face, each edge and each vertex region", "[realasset]") {
    // The right triangle (0,0,0), (2,0,0), (0,2,0); queries 1 above the plane z = 0.
    const glm::dvec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
    struct Case {
        const char* region;
        glm::dvec3 p, point, weights;
    };
    const Case cases[] = {
        {"face", {0.5, 0.5, 1}, {0.5, 0.5, 0}, {0.5, 0.25, 0.25}},
        {"edge ab", {1, -1, 1}, {1, 0, 0}, {0.5, 0.5, 0}},
        {"edge ac", {-1, 1.5, 1}, {0, 1.5, 0}, {0.25, 0, 0.75}},
        {"edge bc", {1.5, 1.5, 1}, {1, 1, 0}, {0, 0.5, 0.5}},
        {"vertex a", {-1, -1, 1}, {0, 0, 0}, {1, 0, 0}},
        {"vertex b", {3, -0.5, 1}, {2, 0, 0}, {0, 1, 0}},
        {"vertex c", {-0.5, 3, 1}, {0, 2, 0}, {0, 0, 1}},
    };
    for (const Case& k : cases) {
        INFO(k.region);
        const suite::TrianglePoint q = suite::closestPointOnTriangle(k.p, a, b, c);
        CHECK(glm::length(q.point - k.point) < 1e-12);
        CHECK(glm::length(q.weights - k.weights) < 1e-12);
        CHECK(q.distanceSquared == Approx(glm::dot(k.p - k.point, k.p - k.point)));
        // The same point for any order of the corners.
        const suite::TrianglePoint r = suite::closestPointOnTriangle(k.p, c, a, b);
        CHECK(glm::length(r.point - k.point) < 1e-12);
    }
    // A collinear triangle: the nearest of its edges.
    const suite::TrianglePoint d = suite::closestPointOnTriangle({1, 1, 0}, a, b, {1, 0, 0});
    CHECK(std::isfinite(d.distanceSquared));
    CHECK(glm::length(d.point - glm::dvec3(1, 0, 0)) < 1e-12);
    CHECK(suite::segmentDistanceSquared({1, 1, 0}, a, b) == Approx(1.0));
    CHECK(suite::segmentDistanceSquared({3, 1, 0}, a, b) == Approx(2.0));
}

TEST_CASE("The box tree finds what a loop over every triangle finds", "[realasset]") {
    // Random triangles and a real mesh; random points near and far.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<glm::dvec3> positions;
    std::vector<glm::uvec3> triangles;
    for (std::uint32_t t = 0; t < 300; ++t) {
        const glm::dvec3 centre(unit(rng), unit(rng), unit(rng));
        for (int k = 0; k < 3; ++k) positions.push_back(centre + 0.2 * glm::dvec3(unit(rng), unit(rng), unit(rng)));
        triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    }
    const suite::TriangleTree tree(positions, triangles);
    for (int i = 0; i < 2000; ++i) {
        const glm::dvec3 p = (i % 2 ? 1.0 : 3.0) * glm::dvec3(unit(rng), unit(rng), unit(rng));
        const auto fast = tree.nearest(p), slow = tree.bruteForce(p);
        REQUIRE(fast.at.distanceSquared == slow.at.distanceSquared);
        CHECK(fast.triangle == slow.triangle);
    }
    // Shared vertices and edges (ties): the same distance, the lowest index.
    const suite::DenseReference dense(kData / "meshes" / "spot.obj", 180.0f);
    std::vector<glm::dvec3> spot;
    for (const glm::vec3& v : dense.mesh().positions) spot.emplace_back(v);
    const suite::TriangleTree spotTree(spot, dense.mesh().triangles);
    for (int i = 0; i < 300; ++i) {
        const glm::dvec3 p = i % 3 == 0 ? spot[std::size_t(i) * 7 % spot.size()] : 0.6 * glm::dvec3(unit(rng), unit(rng), unit(rng));
        const auto fast = spotTree.nearest(p), slow = spotTree.bruteForce(p);
        REQUIRE(fast.at.distanceSquared == slow.at.distanceSquared);
        CHECK(fast.triangle == slow.triangle);
    }
}

TEST_CASE("Real assets: the coarse vertices are dense vertices in the dense mesh's unit-diagonal frame", "[realasset]") {
    const suite::DenseReference dense(kData / "meshes" / "spot.obj", 180.0f);
    // The frame: centred box, unit diagonal.
    suite::BoxTree::Box box;
    for (const glm::vec3& v : dense.mesh().positions) box.add(glm::dvec3(v));
    CHECK(glm::length(box.hi - box.lo) == Approx(1.0).margin(1e-6));
    CHECK(glm::length(box.hi + box.lo) < 1e-6);
    for (int size : {500, 2000}) {
        const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "spot", size);
        INFO(size);
        CHECK(suite::frameResidual(asset.computed, dense) < 1e-6);  // float rounding of a unit-diagonal mesh
        CHECK(suite::frameResidual(asset.baked, dense) < 1e-6);
    }
    // Without the frame they would be far apart.
    const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "spot", 500);
    Mesh moved = asset.computed;
    for (glm::vec3& v : moved.positions) v *= 1.01f;
    CHECK(suite::frameResidual(moved, dense) > 1e-4);
}

TEST_CASE("Real assets: the truth at a coarse vertex is the dense vertex normal there", "[realasset]") {
    for (const char* name : {"spot", "fandisk"}) {
        const float crease = std::string(name) == "fandisk" ? 40.0f : 180.0f;
        const suite::DenseReference dense(kData / "meshes" / (std::string(name) + ".obj"), crease);
        const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", name, 500);
        INFO(name);
        // The dense vertex's normal, as the faces around it give it (one on smooth vertices).
        std::vector<std::vector<glm::dvec3>> around(dense.mesh().positions.size());
        for (std::uint32_t f = 0; f < dense.mesh().triangles.size(); ++f)
            for (int k = 0; k < 3; ++k) around[dense.mesh().triangles[f][k]].push_back(dense.cornerNormal(f, k));
        int checked = 0;
        double worstTruth = 0.0, worstBaked = 0.0;
        for (std::size_t v = 0; v < asset.computed.positions.size(); ++v) {
            const glm::dvec3 p(asset.computed.positions[v]);
            std::uint32_t dv = 0;
            dense.vertexDistance(p, &dv);
            bool smooth = true;
            for (const glm::dvec3& n : around[dv]) smooth = smooth && degreesBetween(n, around[dv][0]) < 1e-9;
            if (!smooth) continue;  // a crease vertex: its normal depends on the side
            worstTruth = std::max(worstTruth, degreesBetween(dense.truth(p).normal, around[dv][0]));
            ++checked;
        }
        // The baked files' normals are these dense normals too, where the dense vertex is smooth (README:
        // within 0.02 degrees; at fandisk's crease vertices they differ by up to 0.64 degrees, since
        // the baking split them by the coarse mesh's creases, not the dense mesh's).
        for (std::size_t v = 0; v < asset.baked.positions.size(); ++v) {
            const glm::dvec3 p(asset.baked.positions[v]);
            std::uint32_t dv = 0;
            dense.vertexDistance(p, &dv);
            bool smooth = true;
            for (const glm::dvec3& n : around[dv]) smooth = smooth && degreesBetween(n, around[dv][0]) < 1e-9;
            if (smooth) worstBaked = std::max(worstBaked, degreesBetween(glm::dvec3(asset.baked.normals[v]), around[dv][0]));
        }
        CHECK(checked > (crease < 180.0f ? 40 : 200));  // most of fandisk's coarse vertices are on its creases
        CHECK(worstTruth < 1e-3);
        CHECK(worstBaked < 0.05);
    }
}

TEST_CASE("Real assets: a small run gives finite figures", "[realasset]") {
    const suite::DenseReference dense(kData / "meshes" / "fandisk.obj", 40.0f);
    CHECK(dense.creaseCount() > 100);
    const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", "fandisk", 500);
    const suite::RealSample sample = suite::sampleRealAsset(asset.computed, dense, 4000, 1);
    CHECK(sample.hits.size() == 4000);
    CHECK(sample.clean + sample.nearCrease >= sample.hits.size() - sample.farSide);
    CHECK(sample.nearCrease > 0);  // fandisk's creases are sampled
    CHECK(sample.clean > 3000);
    for (const Mesh* m : {&asset.computed, &asset.baked})
        for (Method method : {Method::Flat, Method::Phong, Method::PN, Method::BSpline, Method::Cubic}) {
            INFO(int(method));
            const NormalField field = NormalField::build(m == &asset.baked ? m->view() : m->viewWithoutNormals(),
                                                         {method, VertexWeighting::Angle, 40.0f});
            const suite::RealFigures r = suite::measureRealField(*m, field, sample, 40.0f, 1);
            CHECK(std::isfinite(r.mean));
            CHECK(r.mean > 0.0);
            CHECK(r.mean <= r.p95);
            CHECK(r.p95 <= r.p99);
            CHECK(r.p99 <= r.max);
            CHECK(r.max < 180.0);
            CHECK(std::isfinite(r.kink));
            CHECK(std::isfinite(r.kinkJoined));
            CHECK(std::isfinite(r.c0Joined));
            CHECK(r.unjoinedShare >= 0.0);
            CHECK(r.unjoinedShare < 1.0);
            CHECK(r.worstFaces.size() == 3);
            CHECK(r.nsPerHit > 0.0);
            if (method == Method::Flat) CHECK(r.kink < 1e-6);  // constant in each face, to float rounding
        }
    const double truthKink = suite::realTruthKink(asset.computed, dense, 40.0f);
    CHECK(std::isfinite(truthKink));
    CHECK(truthKink > 0.0);
}

TEST_CASE("Real assets: the kink over joined edges leaves out the edges the fold rule cut, and is the kink where every smooth edge is joined",
          "[realasset]") {
    auto figures = [](const char* name, int size) {
        const suite::DenseReference dense(kData / "meshes" / (std::string(name) + ".obj"), 180.0f);
        const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", name, size);
        const suite::RealSample sample = suite::sampleRealAsset(asset.computed, dense, 1000, 1);
        const NormalField field = NormalField::build(asset.computed.viewWithoutNormals(), {Method::Cubic, VertexWeighting::Angle, 180.0f});
        return suite::measureRealField(asset.computed, field, sample, 180.0f, 0);
    };
    // teapot_499: 36 of its smooth edges (5%) are cut at folds; they still carry about half of the
    // cubic's kink (kinkJoined 0.51 x kink), although the correction reaches them.
    const suite::RealFigures folded = figures("teapot", 499);
    CHECK(folded.unjoinedShare > 0.01);
    CHECK(folded.kinkJoined < 0.6 * folded.kink);
    // spot_1000: no fold, every smooth edge joined: the same edges, the same figure.
    const suite::RealFigures whole = figures("spot", 1000);
    CHECK(whole.kinkJoined == whole.kink);
}

TEST_CASE("Real assets: across the edges the fold rule cut, the cubic's correction brings its kink below Phong's",
          "[realasset][folds]") {
    for (const auto& [name, size] : {std::pair{"teapot", 499}, std::pair{"armadillo", 500}}) {
        INFO(name << "_" << size);
        const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / "realasset", name, size);
        const Mesh& mesh = asset.computed;
        auto build = [&](Method method) {
            return NormalField::build(mesh.viewWithoutNormals(), {method, VertexWeighting::Angle, 180.0f});
        };
        const NormalField cubic = build(Method::Cubic), phong = build(Method::Phong);
        std::vector<suite::EdgeSides> cut;  // smooth, not joined: the fold rule's cuts
        for (const suite::EdgeSides& e : suite::smoothEdges(mesh, {}, 180.0f))
            if (!suite::joins(cubic, e)) cut.push_back(e);
        REQUIRE(cut.size() >= 10);
        auto kink = [&](const NormalField& field) {
            return suite::crossEdgeKink(mesh, cut, [&](std::uint32_t f, glm::vec2 b) { return field.evaluateNormal(f, b); });
        };
        const double cubicKink = kink(cubic), phongKink = kink(phong);
        INFO("kink over " << cut.size() << " cut edges: cubic " << cubicKink << ", phong " << phongKink);
        // 0.64 and 0.65 x Phong's; without the correction there 1.29 and 1.66 x (docs/method.md, 10).
        CHECK(cubicKink < 0.8 * phongKink);
    }
}

TEST_CASE("Held-out assets: decimated ones keep dense vertices, bunny_lowres lies near the dense bunny, baked normals are the dense ones",
          "[realasset]") {
    for (const suite::RealAssetFamily& family : suite::heldOutFamilies()) {
        const suite::DenseReference dense(kData / "meshes" / (family.sourceName() + ".obj"), family.creaseDegrees);
        std::vector<std::vector<glm::dvec3>> around(dense.mesh().positions.size());
        for (std::uint32_t f = 0; f < dense.mesh().triangles.size(); ++f)
            for (int k = 0; k < 3; ++k) around[dense.mesh().triangles[f][k]].push_back(dense.cornerNormal(f, k));
        const bool decimated = family.name != "bunny_lowres";  // made by another pipeline (data/holdout/README.md)
        const int genus = family.name == "skull" ? 2 : 0;
        for (int size : family.sizes) {
            INFO(family.meshName(size));
            const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / family.folder, family.name, size);
            CHECK(asset.computed.triangles.size() == std::size_t(size));
            // Closed and edge-manifold: every edge twice, once each way; Euler's formula gives the genus.
            std::size_t open = 0;
            for (const suite::EdgeSides& e : suite::sharedEdges(asset.computed)) open += !e.consistent();
            CHECK(open == 0);
            CHECK(3 * asset.computed.triangles.size() == 2 * suite::sharedEdges(asset.computed).size());
            CHECK(long(asset.computed.positions.size()) == long(size) / 2 + 2 - 2 * genus);
            if (decimated) {
                CHECK(suite::frameResidual(asset.computed, dense) < 1e-6);
            } else {
                CHECK(suite::frameResidual(asset.computed, dense) > 1e-3);  // not dense vertices
                double farthest = 0.0;
                for (const glm::vec3& p : asset.computed.positions)
                    farthest = std::max(farthest, dense.truth(glm::dvec3(p)).distance);
                CHECK(farthest < 0.01);  // of the unit diagonal: the frames agree
            }
            // Baked: the dense vertex normal where that is one normal (decimated), the truth at the
            // vertex (bunny_lowres).
            double worst = 0.0;
            std::size_t checked = 0;
            for (std::size_t v = 0; v < asset.baked.positions.size(); ++v) {
                const glm::dvec3 p(asset.baked.positions[v]);
                glm::dvec3 expected = dense.truth(p).normal;
                if (decimated) {
                    std::uint32_t dv = 0;
                    dense.vertexDistance(p, &dv);
                    bool one = true;
                    for (const glm::dvec3& n : around[dv]) one = one && degreesBetween(n, around[dv][0]) < 1e-9;
                    if (!one) continue;  // the library's fold rule gave a corner its face's normal
                    expected = around[dv][0];
                }
                worst = std::max(worst, degreesBetween(glm::dvec3(asset.baked.normals[v]), expected));
                ++checked;
            }
            CHECK(checked > asset.baked.positions.size() * 9 / 10);
            CHECK(worst < 0.05);
        }
    }
    // Held out means apart: none of them is among the real assets' files.
    CHECK_THROWS(suite::loadCoarseAsset(kData / "realasset", "skull", 500));
}

namespace {

// The largest angle (degrees) between the two faces' normals along the edges `field` joins,
// `samples` points an edge from each face (suite::continuityJump), and the number of joined edges.
std::pair<double, std::size_t> joinedEdgeGap(const Mesh& mesh, const NormalField& field, int samples) {
    const std::vector<suite::EdgeSides> joined = suite::joinedEdges(suite::sharedEdges(mesh), field);
    const auto evaluate = [&](std::uint32_t face, glm::vec2 at) { return field.evaluateNormal(face, at); };
    return {suite::continuityJump(mesh, joined, evaluate, samples), joined.size()};
}

}  // namespace

// On a joined edge the cubic is the edge's curve alone, shared by both faces; where that curve
// dipped below one face's plane, that face alone lifted it (docs/method.md, section 10, "Joined
// edges stay above both faces"): 3.3 degrees on skull_2000 with uniform weighting and 5.4 on
// armadillo_250 with area weighting before the edge controls were kept above both faces.
TEST_CASE("Held-out assets: the default cubic is continuous on every edge it joins with every weighting, the folds of "
          "skull_2000 (uniform) and armadillo_250 (area) included",
          "[realasset]") {
    std::size_t checked = 0;
    for (const suite::RealAssetFamily& family : suite::heldOutFamilies())
        for (int size : family.sizes) {
            const suite::CoarseAsset asset = suite::loadCoarseAsset(kData / family.folder, family.name, size);
            for (const VertexWeighting weighting : {VertexWeighting::Uniform, VertexWeighting::Area, VertexWeighting::Angle})
                for (const bool baked : {false, true}) {
                    const Mesh& mesh = baked ? asset.baked : asset.computed;
                    const NormalField field = NormalField::build(baked ? mesh.view() : mesh.viewWithoutNormals(),
                                                                 {Method::Cubic, weighting, family.creaseDegrees});
                    // Densest on the two rows that had a gap; 33 points an edge elsewhere.
                    const bool named = (family.name == "skull" && size == 2000) || (family.name == "armadillo" && size == 250);
                    const auto [gap, joined] = joinedEdgeGap(mesh, field, named ? 257 : 33);
                    INFO(family.meshName(size) << ", weighting " << int(weighting) << ", baked " << baked);
                    CHECK(4 * joined > 3 * (3 * asset.computed.triangles.size() / 2));  // the fold rule unjoins a few
                    CHECK(gap <= 1e-3);
                    checked += joined;
                }
        }
    CHECK(checked > 50000);
}
