// Options::seams: vertices split at one position (texture or material seams) are one vertex for
// the field wherever two faces have an edge between the same two positions (and, with supplied
// normals, the same normals); the caller's faces and corners are kept. Against the same mesh
// welded, bit for bit; points that only touch stay apart; inconsistent winding and three faces on
// one edge are what the welded mesh gives; the default leaves computed normals' splits alone.

#include "mesh_files.hpp"
#include "surfaces.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstring>
#include <set>
#include <vector>

using namespace bsnormal;

namespace {

// The mesh cut open between the faces with chart(f) true and the others: every vertex used by
// both sides gets a copy, appended, which the `true` side uses. Positions (and normals) copied
// bit for bit: a texture seam.
template <class Chart>
Mesh splitAlong(const Mesh& welded, Chart chart) {
    Mesh split = welded;
    std::vector<int> side(welded.positions.size(), 0);  // bit 1: used by a false face, bit 2: by a true one
    for (std::uint32_t f = 0; f < welded.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) side[welded.triangles[f][k]] |= chart(f) ? 2 : 1;
    std::vector<std::uint32_t> copy(welded.positions.size(), 0);
    for (std::uint32_t v = 0; v < welded.positions.size(); ++v) {
        if (side[v] != 3) continue;
        copy[v] = std::uint32_t(split.positions.size());
        split.positions.push_back(welded.positions[v]);
        if (!welded.normals.empty()) split.normals.push_back(welded.normals[v]);
    }
    for (std::uint32_t f = 0; f < welded.triangles.size(); ++f)
        if (chart(f))
            for (int k = 0; k < 3; ++k)
                if (const std::uint32_t v = welded.triangles[f][k]; side[v] == 3) split.triangles[f][k] = copy[v];
    return split;
}

// Whether two fields over the same faces give bit-identical normals at every corner, centroid
// and point of a grid of each face, and bit-identical vertex normals.
bool sameField(const NormalField& a, const NormalField& b) {
    if (a.faceCount() != b.faceCount()) return false;
    const std::vector<glm::vec2> grid = test::closedTriangleGrid(6);
    for (std::uint32_t f = 0; f < a.faceCount(); ++f) {
        for (int k = 0; k < 3; ++k)
            if (a.vertexNormal(f, k) != b.vertexNormal(f, k)) return false;
        for (const glm::vec2& p : grid) {
            const glm::vec3 x = a.evaluateNormal(f, p), y = b.evaluateNormal(f, p);
            if (std::memcmp(&x, &y, sizeof x) != 0) return false;
        }
    }
    return true;
}

double centroidX(const Mesh& mesh, std::uint32_t f) {
    const glm::uvec3 t = mesh.triangles[f];
    return double(mesh.positions[t[0]].x) + double(mesh.positions[t[1]].x) + double(mesh.positions[t[2]].x);
}

Options with(Method method, SeamJoining seams) {
    Options o;
    o.method = method;
    o.seams = seams;
    return o;
}

constexpr SeamJoining kNone = SeamJoining::None, kSameNormals = SeamJoining::SameNormals,
                      kSamePositions = SeamJoining::SamePositions;

}  // namespace

TEST_CASE("Seams: a sphere split along a seam gives, joined, the welded sphere's field bit for bit",
          "[seams][properties]") {
    const Mesh welded = suite::icosphere(3).mesh;
    const Mesh split = splitAlong(welded, [&](std::uint32_t f) { return centroidX(welded, f) > 0.1; });
    REQUIRE(split.positions.size() > welded.positions.size() + 10);
    for (const bool normals : {false, true})
        for (const Method method : test::kMethods) {
            INFO(toString(method) << (normals ? ", supplied normals" : ", computed normals"));
            const MeshView wv = normals ? welded.view() : welded.viewWithoutNormals();
            const MeshView sv = normals ? split.view() : split.viewWithoutNormals();
            const NormalField reference = NormalField::build(wv, with(method, kNone));
            CHECK(sameField(NormalField::build(sv, with(method, kSamePositions)), reference));
            CHECK(sameField(NormalField::build(wv, with(method, kSamePositions)), reference));  // nothing to join
            // The default joins the seam where the normals are supplied (and agree), not otherwise.
            CHECK(sameField(NormalField::build(sv, with(method, kSameNormals)),
                            NormalField::build(sv, with(method, normals ? kSamePositions : kNone))));
            CHECK(Options{}.seams == kSameNormals);
            // Not joined, the seam is a boundary: computed normals differ there.
            if (!normals && method != Method::Flat)
                CHECK_FALSE(sameField(NormalField::build(sv, with(method, kNone)), reference));
        }
}

TEST_CASE("Seams: the default keeps a split made on purpose with computed normals (the cone's apex)",
          "[seams][properties]") {
    // The suite's cone has one apex vertex per side face, so that the apex stays hard; the side
    // faces meet at small dihedral angles, so joined at crease 60 the apex becomes one smooth fan.
    const suite::Surface cone = suite::cone(32);
    const auto apexNormals = [&](SeamJoining seams) {
        const NormalField field = NormalField::build(cone.mesh.viewWithoutNormals(),
                                                     {Method::Phong, VertexWeighting::Angle, cone.creaseAngleDegrees, seams});
        std::set<std::array<float, 3>> normals;
        for (std::uint32_t f = 0; f < 32; ++f) {
            const glm::vec3 n = field.vertexNormal(f, 2);  // side face f: (rim, rim, apex)
            normals.insert({n.x, n.y, n.z});
        }
        return normals.size();
    };
    CHECK(apexNormals(kSameNormals) == 32);
    CHECK(apexNormals(kNone) == 32);
    CHECK(apexNormals(kSamePositions) == 1);
}

TEST_CASE("Seams: a split whose copies have different supplied normals is a hard edge, not joined",
          "[seams][properties]") {
    const Mesh welded = suite::icosphere(2).mesh;
    Mesh split = splitAlong(welded, [&](std::uint32_t f) { return centroidX(welded, f) > 0.1; });
    for (std::size_t v = welded.positions.size(); v < split.positions.size(); ++v) split.normals[v].z += 0.25f;
    for (const Method method : {Method::Phong, Method::BSpline, Method::PN, Method::Cubic}) {
        INFO(toString(method));
        CHECK(sameField(NormalField::build(split.view(), with(method, kSamePositions)),
                        NormalField::build(split.view(), with(method, kNone))));
    }
}

TEST_CASE("Seams: suzanne's coincident eye corners share no edge and stay apart", "[seams][real]") {
    // Read without its normals, so that only positions decide: the two coincident vertices are
    // then the only candidates, and they touch at a point.
    const Mesh mesh = loadMesh(test::suzanne(), {.keepNormals = false});
    std::size_t coincident = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        for (std::size_t j = i + 1; j < mesh.positions.size(); ++j) coincident += mesh.positions[i] == mesh.positions[j];
    REQUIRE(coincident > 0);
    for (const Method method : test::kMethods) {
        INFO(toString(method));
        CHECK(sameField(NormalField::build(mesh.view(), with(method, kSamePositions)), NormalField::build(mesh.view(), with(method, kNone))));
    }
}

TEST_CASE("Seams: bad cases join as the welded mesh would, inconsistent winding and three faces on an edge",
          "[seams][hard]") {
    // A square of two triangles, split along its diagonal 0-2 (copies 4 and 5), bent into a
    // roof so that the normals vary; and a third face on the same diagonal (copies 6, 7).
    Mesh welded;
    welded.positions = {{0, 0, 0}, {1, 0, 0.3f}, {1, 1, 0}, {0, 1, 0.3f}};
    welded.triangles = {{0, 1, 2}, {0, 2, 3}};
    Mesh split = welded;
    split.positions.push_back(welded.positions[0]);
    split.positions.push_back(welded.positions[2]);
    split.triangles[1] = {4, 5, 3};
    Mesh flipped = split, flippedWelded = welded;  // face 1 wound the other way: same direction on 0-2
    flipped.triangles[1] = {4, 3, 5};
    flippedWelded.triangles[1] = {0, 3, 2};
    Mesh three = split, threeWelded = welded;
    three.positions.push_back(welded.positions[0]);
    three.positions.push_back(welded.positions[2]);
    three.positions.push_back({0.5f, 0.5f, 1.0f});
    three.triangles.push_back({7, 6, 8});
    threeWelded.positions.push_back({0.5f, 0.5f, 1.0f});
    threeWelded.triangles.push_back({2, 0, 4});
    for (const Method method : test::kMethods) {
        INFO(toString(method));
        CHECK(sameField(NormalField::build(split.viewWithoutNormals(), with(method, kSamePositions)),
                        NormalField::build(welded.viewWithoutNormals(), with(method, kNone))));
        CHECK(sameField(NormalField::build(flipped.viewWithoutNormals(), with(method, kSamePositions)),
                        NormalField::build(flippedWelded.viewWithoutNormals(), with(method, kNone))));
        CHECK(sameField(NormalField::build(three.viewWithoutNormals(), with(method, kSamePositions)),
                        NormalField::build(threeWelded.viewWithoutNormals(), with(method, kNone))));
    }
    // Joined, the square's two faces agree along the diagonal (Phong: they share both normals).
    const NormalField joined = NormalField::build(split.viewWithoutNormals(), with(Method::Phong, kSamePositions));
    const NormalField apart = NormalField::build(split.viewWithoutNormals(), with(Method::Phong, kNone));
    CHECK(joined.vertexNormal(0, 0) == joined.vertexNormal(1, 0));
    CHECK(apart.vertexNormal(0, 0) != apart.vertexNormal(1, 0));
}

// Joining depends on the positions, a Topology only on the triangles: a refit of a split mesh
// must still give what a fresh build gives, with the seam joined (in any pose, on any threads).
TEST_CASE("Seams: a refit and a parallel build of a split mesh give the fresh 1-thread build's field, seam joined",
          "[seams][parallel]") {
    const Mesh welded = suite::icosphere(4).mesh;
    const Mesh split = splitAlong(welded, [&](std::uint32_t f) { return centroidX(welded, f) > 0.1; });
    Mesh bent = split;
    for (glm::vec3& p : bent.positions) p += glm::vec3(0.2f * p.y * p.y, 0.0f, 0.1f * p.x);
    const Topology topology(split.triangles, split.positions.size());
    for (const Mesh* pose : std::initializer_list<const Mesh*>{&split, &bent})
        for (const Method method : test::kMethods)
            for (const unsigned threads : {1u, 2u}) {
                INFO(toString(method) << ", threads " << threads << (pose == &bent ? ", bent" : ", rest"));
                Options options = with(method, kSamePositions);
                const NormalField fresh = NormalField::build(pose->viewWithoutNormals(), options);
                options.threads = threads;
                CHECK(sameField(NormalField::build(pose->viewWithoutNormals(), options), fresh));
                CHECK(sameField(NormalField::build(pose->viewWithoutNormals(), topology, options), fresh));
            }
    // And the seam is joined: the split sphere's field is the welded one's.
    CHECK(sameField(NormalField::build(split.viewWithoutNormals(), topology, with(Method::BSpline, kSamePositions)),
                    NormalField::build(welded.viewWithoutNormals(), with(Method::BSpline, kNone))));
}
