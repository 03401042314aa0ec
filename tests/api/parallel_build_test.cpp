// Options::threads and refits (bsnormal::Topology): a field built with any thread count, and one
// refitted for new positions, is bit for bit the field one thread builds from scratch; bad input
// throws the same Error. The first test case is tagged [concurrency], so that
// scripts/check-robustness.sh runs a multi-threaded build under ThreadSanitizer too.
//
// The meshes have 10K to 33K faces, enough that every step is cut into several chunks (steps of
// fewer than 8192 items run on one thread): a test on a small mesh would pass without threads.

#include "mesh_files.hpp"
#include "metrics.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace bsnormal;

namespace {

bool sameBits(const glm::vec3& a, const glm::vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The number of differences between two fields: evaluateNormal at scattered hits and at every
// face's corners, edge midpoints and centre, vertexNormal at every corner, and the sizes.
std::size_t differences(const NormalField& a, const NormalField& b) {
    if (a.faceCount() != b.faceCount() || a.method() != b.method() || a.memoryBytes() != b.memoryBytes()) return ~std::size_t(0);
    std::vector<Hit> hits = suite::uniformFaceHits(a.faceCount(), 20000, 5);
    const glm::vec2 fixed[] = {{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 1.0f}, {0.5f, 0.0f}, {0.5f, 0.5f}, {0.0f, 0.5f}, {1 / 3.0f, 1 / 3.0f}};
    for (std::uint32_t f = 0; f < a.faceCount(); ++f)
        for (const glm::vec2 at : fixed) hits.push_back({f, at});
    std::size_t count = 0;
    for (const Hit& hit : hits) count += !sameBits(a.evaluateNormal(hit.face, hit.barycentric), b.evaluateNormal(hit.face, hit.barycentric));
    for (std::uint32_t f = 0; f < a.faceCount(); ++f)
        for (int k = 0; k < 3; ++k) count += !sameBits(a.vertexNormal(f, k), b.vertexNormal(f, k));
    return count;
}

// A torus with what exercises the rare paths: degenerate faces (a vertex moved onto its
// neighbour), faces wound the other way, and supplied normals of which some point away (folds).
Mesh hardTorus() {
    Mesh mesh = suite::irregularTorus(200, 60, 9).mesh;
    for (std::size_t t = 0; t < mesh.triangles.size(); t += 97) mesh.positions[mesh.triangles[t][1]] = mesh.positions[mesh.triangles[t][0]];
    for (std::size_t t = 5; t < mesh.triangles.size(); t += 311) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    for (std::size_t v = 3; v < mesh.normals.size(); v += 53) mesh.normals[v] = -mesh.normals[v];
    return mesh;
}

struct Case {
    std::string name;
    Mesh mesh;
    bool supplied;  // build from the mesh's normals
    Options options;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    const Mesh torus = suite::irregularTorus(256, 64, 7).mesh;
    out.push_back({"irregular torus", torus, false, {}});
    out.push_back({"irregular torus, crease 20, area weights", torus, false, {Method::BSpline, VertexWeighting::Area, 20.0f}});
    out.push_back({"irregular torus, shuffled", test::shuffled(torus, 3), false, {}});
    out.push_back({"irregular torus, supplied normals", torus, true, {}});
    const Mesh hard = hardTorus();
    out.push_back({"torus with degenerate, flipped faces", hard, false, {Method::BSpline, VertexWeighting::Uniform, 180.0f}});
    out.push_back({"torus with folded supplied normals", hard, true, {}});
    out.push_back({"armadillo.obj", loadMesh(test::meshDir() / "armadillo.obj"), false, {}});
    out.push_back({"fandisk.obj, crease 45", loadMesh(test::meshDir() / "fandisk.obj"), false, {Method::BSpline, VertexWeighting::Angle, 45.0f}});
    out.push_back({"skull_low_resolution.obj", loadMesh(test::meshDir() / "skull_low_resolution.obj"), false, {}});
    return out;
}

MeshView viewOf(const Case& c) { return c.supplied ? c.mesh.view() : c.mesh.viewWithoutNormals(); }

}  // namespace

TEST_CASE("Parallel build: 4 threads give the field 1 thread gives, bit for bit, every method, in order and shuffled",
          "[concurrency]") {
    // Shuffled, PN's and BSpline's fans (built in the caller's order; Cubic and Phong reorder a
    // mesh this large) link across chunks at most of their corners: step 4's numbering defers
    // them, and its chunks must not touch each other's links (ThreadSanitizer).
    const Mesh torus = suite::irregularTorus(256, 64, 7).mesh;
    const Mesh shuffled = test::shuffled(torus, 5);
    for (const Mesh* mesh : {&torus, &shuffled})
        for (const Method method : test::kMethods) {
            INFO("method " << toString(method) << (mesh == &torus ? ", in order" : ", shuffled"));
            Options one{method};
            Options four = one;
            four.threads = 4;
            const NormalField a = NormalField::build(mesh->viewWithoutNormals(), one);
            const NormalField b = NormalField::build(mesh->viewWithoutNormals(), four);
            CHECK(differences(a, b) == 0);
        }
}

TEST_CASE("Parallel build: threads 2, 3, 8 and 0 give the 1-thread field on generated, shuffled, broken and real meshes",
          "[parallel]") {
    for (const Case& c : cases()) {
        REQUIRE(c.mesh.triangles.size() >= 10000);  // large enough to be cut into chunks
        for (const Method method : test::kMethods) {
            Options options = c.options;
            options.method = method;
            const NormalField reference = NormalField::build(viewOf(c), options);
            for (const unsigned threads : {2u, 3u, 8u, 0u}) {
                INFO(c.name << ", method " << toString(method) << ", threads " << threads);
                options.threads = threads;
                CHECK(differences(reference, NormalField::build(viewOf(c), options)) == 0);
            }
        }
    }
}

TEST_CASE("Parallel build: a bad input throws the 1-thread message, naming the lowest culprit", "[parallel]") {
    const Mesh torus = suite::irregularTorus(256, 64, 7).mesh;  // 32768 faces, 16384 vertices
    const auto message = [&](const Mesh& mesh, bool supplied, unsigned threads) -> std::string {
        Options options;
        options.threads = threads;
        try {
            NormalField::build(supplied ? mesh.view() : mesh.viewWithoutNormals(), options);
        } catch (const Error& e) {
            return e.what();
        }
        return "no error";
    };
    const auto same = [&](const Mesh& mesh, bool supplied, const std::string& expected) {
        for (const unsigned threads : {1u, 2u, 3u, 8u, 0u}) {
            INFO("threads " << threads);
            CHECK(message(mesh, supplied, threads).find(expected) != std::string::npos);
            CHECK(message(mesh, supplied, threads) == message(mesh, supplied, 1));
        }
    };
    SECTION("positions: NaN at vertices 12000 and 9000") {
        Mesh bad = torus;
        bad.positions[12000].y = std::nanf("");
        bad.positions[9000].x = std::nanf("");
        same(bad, false, "position of vertex 9000 is not finite");
    }
    SECTION("normals: zero at vertex 15000, infinite at 11000") {
        Mesh bad = torus;
        bad.normals[15000] = glm::vec3(0.0f);
        bad.normals[11000].z = INFINITY;
        same(bad, true, "supplied normal of vertex 11000 is not finite");
    }
    SECTION("triangles: out of range at triangles 30000 and 20000") {
        Mesh bad = torus;
        bad.triangles[30000][0] = 16384;
        bad.triangles[20000][2] = 99999;
        same(bad, false, "triangle 20000 refers to vertex 99999");
    }
}

TEST_CASE("Refit: new positions with a kept Topology give a fresh build's field, bit for bit, every method", "[parallel]") {
    const Mesh rest = suite::irregularTorus(200, 60, 4).mesh;
    const Topology topology(rest.triangles, rest.positions.size());
    CHECK(topology.faceCount() == rest.triangles.size());
    CHECK(topology.vertexCount() == rest.positions.size());
    CHECK(topology.memoryBytes() >= 12 * rest.triangles.size());
    // A deformation that bends the torus, and one that collapses some faces (degenerate faces and
    // so other fans than the rest pose's).
    Mesh bent = rest, collapsed = rest;
    for (glm::vec3& p : bent.positions) p += glm::vec3(0.2f * p.y * p.y, 0.0f, 0.3f * std::sin(3.0f * p.x));
    for (std::size_t t = 0; t < collapsed.triangles.size(); t += 41)
        collapsed.positions[collapsed.triangles[t][2]] = collapsed.positions[collapsed.triangles[t][0]];
    for (const Mesh* pose : std::initializer_list<const Mesh*>{&rest, &bent, &collapsed})
        for (const bool supplied : {false, true})
            for (const Method method : test::kMethods)
                for (const unsigned threads : {1u, 3u}) {
                    INFO("pose " << (pose == &rest ? "rest" : pose == &bent ? "bent" : "collapsed") << ", supplied "
                                 << supplied << ", method " << toString(method) << ", threads " << threads);
                    Options options{method, VertexWeighting::Angle, 60.0f};
                    options.threads = threads;
                    const MeshView view = supplied ? pose->view() : pose->viewWithoutNormals();
                    CHECK(differences(NormalField::build(view, options), NormalField::build(view, topology, options)) == 0);
                }
}

TEST_CASE("Refit: other triangles, another vertex count or bad triangles are rejected, naming what differs", "[parallel]") {
    const Mesh mesh = suite::irregularTorus(64, 16, 2).mesh;
    const Topology topology(mesh.triangles, mesh.positions.size(), 2);
    const auto refitMessage = [&](const MeshView& view, const Topology& with) -> std::string {
        try {
            NormalField::build(view, with);
        } catch (const Error& e) {
            return e.what();
        }
        return "no error";
    };
    SECTION("one triangle fewer") {
        const MeshView view{mesh.positions, std::span(mesh.triangles).first(mesh.triangles.size() - 1)};
        CHECK(refitMessage(view, topology) == "bsnormal: the mesh has 2047 triangles but its topology was made for 2048");
    }
    SECTION("a triangle changed: the lowest is named") {
        Mesh other = mesh;
        std::swap(other.triangles[1500][0], other.triangles[1500][1]);
        std::swap(other.triangles[700][1], other.triangles[700][2]);
        CHECK(refitMessage(other.viewWithoutNormals(), topology) ==
              "bsnormal: triangle 700 of the mesh is not the one its topology was made for");
    }
    SECTION("another vertex count") {
        Mesh other = mesh;
        other.positions.push_back(glm::vec3(0.0f));
        CHECK(refitMessage(other.viewWithoutNormals(), topology) ==
              "bsnormal: the mesh has 1025 vertices but its topology was made for 1024");
    }
    SECTION("an empty Topology takes only an empty mesh") {
        CHECK(refitMessage(mesh.viewWithoutNormals(), Topology()) ==
              "bsnormal: the mesh has 2048 triangles but its topology was made for 0");
        CHECK(NormalField::build(MeshView{}, Topology()).faceCount() == 0);
    }
    SECTION("the other bad inputs of build still throw, with build's message") {
        Mesh other = mesh;
        other.positions[10].x = std::nanf("");
        CHECK(refitMessage(other.viewWithoutNormals(), topology).find("position of vertex 10 is not finite") != std::string::npos);
    }
    SECTION("a Topology of triangles that index past the vertices throws build's message") {
        Mesh other = mesh;
        other.triangles[321][1] = 5000;
        std::string message;
        try {
            const Topology bad(other.triangles, other.positions.size(), 3);
        } catch (const Error& e) {
            message = e.what();
        }
        CHECK(message == "bsnormal: triangle 321 refers to vertex 5000, but the mesh has 1024 vertices");
    }
}

namespace {

// A torus with holes (boundary edges), a repeated face (non-manifold edges) and a face wound the
// other way, and poses of it that change which edges are smooth and which fans fold: the rest
// pose; bent past the crease angle along a ridge; dented (vertices pushed in through the surface:
// fans folded over); with a fin folded flat (two faces back to back: a cancelled fan); with
// collapsed faces (degenerate).
struct Poses {
    Mesh rest;
    std::vector<std::pair<std::string, Mesh>> poses;
};

Poses refitPoses() {
    Poses out;
    Mesh mesh = suite::irregularTorus(160, 48, 11).mesh;
    for (std::size_t t = 0; t < mesh.triangles.size(); t += 157) mesh.triangles[t] = mesh.triangles[t + 1];  // holes, repeats
    std::swap(mesh.triangles[999][1], mesh.triangles[999][2]);
    out.rest = mesh;
    Mesh ridge = mesh, dented = mesh, fin = mesh, collapsed = mesh;
    for (glm::vec3& p : ridge.positions) p.z += 1.5f * std::abs(p.x);
    for (std::size_t v = 0; v < dented.positions.size(); v += 29) dented.positions[v] *= 0.8f;
    // A fin: the two faces of an edge folded onto each other (their third vertices made one).
    for (std::size_t t = 500; t < fin.triangles.size(); t += 2003) {
        const glm::uvec3 a = fin.triangles[t];
        for (std::size_t u = 0; u < fin.triangles.size(); ++u) {
            const glm::uvec3 b = fin.triangles[u];
            for (int k = 0; k < 3; ++k)
                if (u != t && b[k] == a[1] && b[(k + 1) % 3] == a[0]) fin.positions[b[(k + 2) % 3]] = fin.positions[a[2]];
        }
    }
    for (std::size_t t = 0; t < collapsed.triangles.size(); t += 53)
        collapsed.positions[collapsed.triangles[t][2]] = collapsed.positions[collapsed.triangles[t][0]];
    out.poses = {{"rest", mesh}, {"ridge past the crease", ridge}, {"rest again", mesh}, {"dented (folds)", dented},
                 {"fin (cancelled fans)", fin},   {"collapsed faces", collapsed}, {"rest at the end", mesh}};
    return out;
}

}  // namespace

TEST_CASE("Refit: one Topology through poses whose smooth edges, folds and cancelled fans change gives each pose's fresh build",
          "[parallel]") {
    const Poses poses = refitPoses();
    const Topology topology(poses.rest.triangles, poses.rest.positions.size(), 2);
    for (const Method method : test::kMethods)
        for (const float crease : {180.0f, 50.0f})
            for (const unsigned threads : {1u, 3u})
                for (const auto& [name, pose] : poses.poses)
                    for (const bool supplied : {false, true}) {
                        INFO(name << ", method " << toString(method) << ", crease " << crease << ", threads " << threads
                                  << ", supplied " << supplied);
                        Options options{method, VertexWeighting::Angle, crease};
                        options.threads = threads;
                        const MeshView view = supplied ? pose.view() : pose.viewWithoutNormals();
                        CHECK(differences(NormalField::build(view, options), NormalField::build(view, topology, options)) == 0);
                    }
}

TEST_CASE("Parallel build and refit: meshes with boundaries, non-manifold edges, folds and cancelled fans, 1 and 2 threads",
          "[concurrency]") {
    // Under ThreadSanitizer too (scripts/check-robustness.sh): the fans' concurrent union-find and
    // their numbering on the meshes where sets are many and small.
    const Poses poses = refitPoses();
    const Topology topology(poses.rest.triangles, poses.rest.positions.size(), 2);
    for (const Method method : {Method::Phong, Method::BSpline})
        for (const auto& [name, pose] : poses.poses) {
            INFO(name << ", method " << toString(method));
            Options one{method, VertexWeighting::Angle, 50.0f};
            Options two = one;
            two.threads = 2;
            const NormalField reference = NormalField::build(pose.viewWithoutNormals(), one);
            CHECK(differences(reference, NormalField::build(pose.viewWithoutNormals(), two)) == 0);
            CHECK(differences(reference, NormalField::build(pose.viewWithoutNormals(), topology, two)) == 0);
        }
}

// Step 1b (src/build/1b_locality.cpp): the Cubic build of a large shuffled mesh runs on a renumbered
// copy and puts the records back at the caller's faces. 73728 faces: above the size it reorders at.
TEST_CASE("Locality order: a large shuffled mesh gives the unshuffled field at each of its faces, Cubic and Phong",
          "[parallel]") {
    const Mesh torus = suite::irregularTorus(256, 144, 8).mesh;
    REQUIRE(torus.triangles.size() >= 65536);
    std::vector<std::uint32_t> faceOf;
    const Mesh mixed = test::shuffled(torus, 12, &faceOf);
    for (const Method method : {Method::Cubic, Method::Phong})
    for (const bool supplied : {false, true}) {
        INFO(toString(method) << ", supplied " << supplied);
        Options options{method};
        options.threads = 1;
        const NormalField a = NormalField::build(supplied ? torus.view() : torus.viewWithoutNormals(), options);
        const NormalField b = NormalField::build(supplied ? mixed.view() : mixed.viewWithoutNormals(), options);
        REQUIRE(b.faceCount() == a.faceCount());
        CHECK(b.memoryBytes() == a.memoryBytes());
        double worst = 0.0;
        for (std::uint32_t i = 0; i < b.faceCount(); ++i) {
            for (const glm::vec2 at : test::closedTriangleGrid(3))
                worst = std::max(worst, test::degreesBetween(a.evaluateNormal(faceOf[i], at), b.evaluateNormal(i, at)));
            for (int k = 0; k < 3; ++k)
                worst = std::max(worst, test::degreesBetween(a.vertexNormal(faceOf[i], k), b.vertexNormal(i, k)));
        }
        // The fans' and the fit's sums add their corners in another order: they round differently.
        CHECK(worst <= 1e-4);
    }
}

TEST_CASE("Locality order: a large shuffled mesh's Cubic and Phong fields are the same bits for threads 1, 2, 0 and "
          "their refits, broken faces and folded normals included",
          "[parallel]") {
    // hardTorus's defects on 73728 faces: degenerate and flipped faces, supplied normals that fold.
    Mesh hard = suite::irregularTorus(256, 144, 9).mesh;
    for (std::size_t t = 0; t < hard.triangles.size(); t += 97) hard.positions[hard.triangles[t][1]] = hard.positions[hard.triangles[t][0]];
    for (std::size_t t = 5; t < hard.triangles.size(); t += 311) std::swap(hard.triangles[t][1], hard.triangles[t][2]);
    for (std::size_t v = 3; v < hard.normals.size(); v += 53) hard.normals[v] = -hard.normals[v];
    std::vector<std::uint32_t> faceOf;
    const Mesh mixed = test::shuffled(hard, 13, &faceOf);
    const Topology topology(mixed.triangles, mixed.positions.size());
    for (const Method method : {Method::Cubic, Method::Phong})
    for (const bool supplied : {false, true}) {
        INFO(toString(method) << ", supplied " << supplied);
        const MeshView view = supplied ? mixed.view() : mixed.viewWithoutNormals();
        Options options{method};
        options.threads = 1;
        const NormalField reference = NormalField::build(view, options);
        for (const unsigned threads : {1u, 2u, 0u}) {
            INFO("threads " << threads);
            options.threads = threads;
            if (threads != 1) CHECK(differences(reference, NormalField::build(view, options)) == 0);
            CHECK(differences(reference, NormalField::build(view, topology, options)) == 0);
        }
    }
}
