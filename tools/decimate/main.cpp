// bsn-decimate: makes a coarse asset from a dense mesh by the recipe of data/realasset/README.md,
// "How they were made": (1) read with weldDistance 0, normals ignored, moved into the dense mesh's
// unit-diagonal frame; (2) OpenMesh's decimater by halfedge collapses (every coarse vertex is a
// dense vertex, at its dense position), cost the quadric error of the face planes plus planes
// through boundary and feature edges, boundary and feature vertices moving only along them
// (OpenMesh's own collapse rules), collapses refused that turn a face's normal by more than 45
// degrees or make an aspect ratio exceed 10; (3) the checks; (4) the baked file, one dense
// angle-weighted normal per vertex, split at coarse creases where the mesh has features.
//
// With --faces 0 it decimates nothing and takes the input as the coarse mesh (in its own
// unit-diagonal frame), baking its normals from --reference by the closest point of the dense mesh:
// for a coarse mesh another pipeline made (data/holdout/README.md).
//
//   bsn-decimate --in DENSE.obj --faces N --out COARSE.obj [--baked COARSE_baked.obj]
//                [--feature-angle DEG] [--reference DENSE.obj (with --faces 0)]

#include <bsnormal/bsnormal.hpp>

#include "real_assets.hpp"

// TriMesh first: QuadricT.hh uses vector_traits without including it.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace bsnormal;

namespace {

struct Traits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

// Relative weight of a boundary or feature edge's plane against the face planes (which are
// area-weighted): the plane counts as 100 |e|^2 of area. Of 0, 1, 10, 30, 60, 100, 150, 200, 400 and
// 1000, 100 came closest to the committed fandisk_1000 and teapot_1000 (data/holdout/README.md);
// on meshes without boundary or features it plays no part.
constexpr double kEdgePlaneWeight = 100.0;

// The quadric cost of data/realasset/README.md step 2: OpenMesh's ModQuadricT (area-weighted face
// planes, the cost of collapsing v0 into v1 is the summed quadric at p1) with, for every boundary
// or feature edge, a plane through the edge perpendicular to each face beside it.
template <class MeshT>
class ModConstrainedQuadricT : public OpenMesh::Decimater::ModBaseT<MeshT> {
public:
    DECIMATING_MODULE(ModConstrainedQuadricT, MeshT, ConstrainedQuadric);
    using Quadric = OpenMesh::Geometry::QuadricT<double>;

    explicit ModConstrainedQuadricT(MeshT& mesh) : Base(mesh, false) { Base::mesh().add_property(quadrics_); }
    ~ModConstrainedQuadricT() override { Base::mesh().remove_property(quadrics_); }

    void initialize() override {
        MeshT& m = Base::mesh();
        for (auto v : m.vertices()) m.property(quadrics_, v).clear();
        for (auto f : m.faces()) {
            auto fv = m.fv_iter(f);
            const auto v0 = *fv++, v1 = *fv++, v2 = *fv;
            OpenMesh::Vec3d n = (m.point(v1) - m.point(v0)) % (m.point(v2) - m.point(v0));
            const double twiceArea = n.norm();
            if (twiceArea <= 0.0) continue;
            n /= twiceArea;
            Quadric q(n[0], n[1], n[2], -(m.point(v0) | n));
            q *= 0.5 * twiceArea;
            m.property(quadrics_, v0) += q;
            m.property(quadrics_, v1) += q;
            m.property(quadrics_, v2) += q;
        }
        for (auto e : m.edges()) {
            if (!m.is_boundary(e) && !m.status(e).feature()) continue;
            for (int side = 0; side < 2; ++side) {
                const auto h = m.halfedge_handle(e, side);
                if (m.is_boundary(h)) continue;
                const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
                const OpenMesh::Vec3d edge = m.point(b) - m.point(a);
                OpenMesh::Vec3d n = m.calc_face_normal(m.face_handle(h)) % edge;
                if (n.norm() <= 0.0) continue;
                n.normalize();
                Quadric q(n[0], n[1], n[2], -(m.point(a) | n));
                q *= kEdgePlaneWeight * edge.sqrnorm();
                m.property(quadrics_, a) += q;
                m.property(quadrics_, b) += q;
            }
        }
    }

    float collapse_priority(const CollapseInfo& ci) override {
        Quadric q = Base::mesh().property(quadrics_, ci.v0);
        q += Base::mesh().property(quadrics_, ci.v1);
        return float(q(ci.p1));
    }

    void postprocess_collapse(const CollapseInfo& ci) override {
        Base::mesh().property(quadrics_, ci.v1) += Base::mesh().property(quadrics_, ci.v0);
    }

private:
    OpenMesh::VPropHandleT<Quadric> quadrics_;
};

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / std::numbers::pi;
}

glm::dvec3 faceNormal(const std::vector<glm::vec3>& p, const glm::uvec3& t) {
    return glm::normalize(glm::cross(glm::dvec3(p[t[1]]) - glm::dvec3(p[t[0]]), glm::dvec3(p[t[2]]) - glm::dvec3(p[t[0]])));
}

// Step 2: the decimated mesh, its vertices a subset of `dense`'s (same numbers), its faces in the
// decimater's order.
Mesh decimate(const Mesh& dense, std::size_t faces, float featureDegrees, std::vector<std::uint32_t>& denseVertex) {
    TriMesh m;
    m.request_vertex_status();
    m.request_edge_status();
    m.request_face_status();
    m.request_face_normals();
    std::vector<TriMesh::VertexHandle> handles;
    std::vector<std::uint32_t> origin;  // per OpenMesh vertex, the dense vertex it is
    auto addVertex = [&](std::uint32_t v) {
        const glm::vec3& p = dense.positions[v];
        origin.push_back(v);
        return m.add_vertex(TriMesh::Point(p.x, p.y, p.z));
    };
    for (std::uint32_t v = 0; v < dense.positions.size(); ++v) handles.push_back(addVertex(v));
    std::size_t copied = 0;
    for (const glm::uvec3& t : dense.triangles)
        if (!m.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) {
            // A vertex OpenMesh cannot take (two fans meeting at a point, as the welded teapot has):
            // the face gets its own copies of its corners, as OpenMesh's readers do.
            ++copied;
            if (!m.add_face(addVertex(t[0]), addVertex(t[1]), addVertex(t[2])).is_valid())
                throw std::runtime_error("OpenMesh refused a face even with its own vertices");
        }
    if (copied) std::fprintf(stderr, "bsn-decimate: %zu faces with their own copies of their corners\n", copied);
    m.update_face_normals();
    std::size_t features = 0;
    if (featureDegrees < 180.0f)
        for (auto e : m.edges()) {
            if (m.is_boundary(e)) continue;
            const auto n0 = m.normal(m.face_handle(m.halfedge_handle(e, 0)));
            const auto n1 = m.normal(m.face_handle(m.halfedge_handle(e, 1)));
            if (degreesBetween({n0[0], n0[1], n0[2]}, {n1[0], n1[1], n1[2]}) > double(featureDegrees)) {
                m.status(e).set_feature(true);
                m.status(m.to_vertex_handle(m.halfedge_handle(e, 0))).set_feature(true);
                m.status(m.to_vertex_handle(m.halfedge_handle(e, 1))).set_feature(true);
                ++features;
            }
        }
    std::fprintf(stderr, "bsn-decimate: %zu feature edges at %g degrees\n", features, double(featureDegrees));

    using Decimater = OpenMesh::Decimater::DecimaterT<TriMesh>;
    Decimater decimater(m);
    ModConstrainedQuadricT<TriMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle flipping;
    OpenMesh::Decimater::ModAspectRatioT<TriMesh>::Handle aspect;
    decimater.add(quadric);
    decimater.add(flipping);
    decimater.add(aspect);
    decimater.module(flipping).set_max_normal_deviation(45.0);
    decimater.module(aspect).set_aspect_ratio(10.0f);
    if (!decimater.initialize()) throw std::runtime_error("OpenMesh's decimater did not initialize");
    decimater.decimate_to_faces(0, faces);

    // Halfedge collapses move no vertex: the kept vertices are dense vertices, at their positions.
    Mesh coarse;
    std::vector<std::uint32_t> number(m.n_vertices(), ~0u);
    for (auto v : m.vertices()) {
        if (m.status(v).deleted() || m.is_isolated(v)) continue;
        number[std::size_t(v.idx())] = std::uint32_t(coarse.positions.size());
        denseVertex.push_back(origin[std::size_t(v.idx())]);
        coarse.positions.push_back(dense.positions[origin[std::size_t(v.idx())]]);
    }
    for (auto f : m.faces()) {
        if (m.status(f).deleted()) continue;
        glm::uvec3 t;
        int k = 0;
        for (auto v : m.fv_range(f)) t[k++] = number[std::size_t(v.idx())];
        coarse.triangles.push_back(t);
    }
    return coarse;
}

// The sides of a mesh's vertices: corners around a vertex are one side unless an edge sharper than
// the feature angle separates them (always one side at 180, on a manifold fan). Per corner, its
// side's number and the side's angle-weighted normal (unit; computed here in double, so the plain
// angle-weighted normal of README step 4, not the library's, whose fold rule may give a folded
// corner its face's normal).
struct Sides {
    std::vector<std::uint32_t> side;   ///< per corner 3 f + k
    std::vector<glm::dvec3> normal;    ///< per corner, its side's normal
};
Sides vertexSides(const Mesh& mesh, float featureDegrees) {
    const std::size_t corners = 3 * mesh.triangles.size();
    std::vector<std::uint32_t> parent(corners);
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](std::uint32_t c) {
        while (parent[c] != c) c = parent[c] = parent[parent[c]];
        return c;
    };
    std::vector<glm::dvec3> normals;
    for (const glm::uvec3& t : mesh.triangles) normals.push_back(faceNormal(mesh.positions, t));
    // Corners meet across shared, consistently wound edges that are not creases.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, int>> open;
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
            const auto twin = open.find({b, a});
            if (twin == open.end()) {
                open[{a, b}] = {f, k};
                continue;
            }
            const auto [g, j] = twin->second;
            open.erase(twin);
            if (featureDegrees < 180.0f && degreesBetween(normals[f], normals[g]) > double(featureDegrees)) continue;
            // f's corner k (at a) meets g's corner (j + 1) % 3 (at a); f's (k + 1) % 3 meets g's j (at b).
            parent[root(3 * f + std::uint32_t(k))] = root(3 * g + std::uint32_t((j + 1) % 3));
            parent[root(3 * f + std::uint32_t((k + 1) % 3))] = root(3 * g + std::uint32_t(j));
        }
    Sides s;
    std::vector<glm::dvec3> sum(corners, glm::dvec3(0.0));
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const glm::uvec3& t = mesh.triangles[f];
            const glm::dvec3 p = mesh.positions[t[k]];
            const double angle = degreesBetween(glm::dvec3(mesh.positions[t[(k + 1) % 3]]) - p,
                                                glm::dvec3(mesh.positions[t[(k + 2) % 3]]) - p);
            sum[root(3 * f + std::uint32_t(k))] += angle * normals[f];
        }
    for (std::uint32_t c = 0; c < corners; ++c) {
        s.side.push_back(root(c));
        s.normal.push_back(glm::normalize(sum[root(c)]));
    }
    return s;
}

// Step 4: the baked mesh, one vertex per side of each coarse vertex (numbered in order of first
// use), its normal `normalFor(coarseVertex, coarseSideNormal)`.
template <class NormalFor>
Mesh bake(const Mesh& coarse, float featureDegrees, NormalFor normalFor) {
    const Sides sides = vertexSides(coarse, featureDegrees);
    Mesh baked;
    std::vector<std::uint32_t> number(sides.side.size(), ~0u);
    for (std::uint32_t f = 0; f < coarse.triangles.size(); ++f) {
        glm::uvec3 t;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t c = 3 * f + std::uint32_t(k), r = sides.side[c];
            if (number[r] == ~0u) {
                number[r] = std::uint32_t(baked.positions.size());
                baked.positions.push_back(coarse.positions[coarse.triangles[f][k]]);
                baked.normals.push_back(glm::vec3(normalFor(coarse.triangles[f][k], sides.normal[c])));
            }
            t[k] = number[r];
        }
        baked.triangles.push_back(t);
    }
    return baked;
}

void writeObj(const std::filesystem::path& path, const Mesh& mesh, const std::string& header) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + path.string());
    std::fprintf(f, "# %s\n", header.c_str());
    for (const glm::vec3& p : mesh.positions) std::fprintf(f, "v %.9g %.9g %.9g\n", double(p.x), double(p.y), double(p.z));
    for (const glm::vec3& n : mesh.normals) std::fprintf(f, "vn %.9g %.9g %.9g\n", double(n.x), double(n.y), double(n.z));
    const bool normals = !mesh.normals.empty();
    for (const glm::uvec3& t : mesh.triangles) {
        if (normals)
            std::fprintf(f, "f %u//%u %u//%u %u//%u\n", t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1);
        else
            std::fprintf(f, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

// Step 3: every number finite, no face of zero area, every angle at least `minDegrees` (6 for what
// this program decimates), edge-manifold and consistently wound, and loadMesh reads the file back
// to the same arrays. Throws otherwise; returns the number of boundary edges.
std::size_t check(const std::filesystem::path& path, const Mesh& mesh, double minDegrees) {
    const std::string name = path.filename().string();
    auto fail = [&](const std::string& what) { throw std::runtime_error(name + ": " + what); };
    for (const glm::vec3& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) fail("a position is not finite");
    for (const glm::vec3& n : mesh.normals)
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) fail("a normal is not finite");
    double smallest = 180.0;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const glm::uvec3& t = mesh.triangles[f];
        const glm::dvec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
        if (glm::length(glm::cross(b - a, c - a)) <= 0.0) fail("face " + std::to_string(f) + " has zero area");
        smallest = std::min({smallest, degreesBetween(b - a, c - a), degreesBetween(a - b, c - b), degreesBetween(a - c, b - c)});
    }
    if (smallest < minDegrees) fail("an angle of " + std::to_string(smallest) + " degrees (under 6)");
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (++directed[{t[k], t[(k + 1) % 3]}] > 1) fail("an edge is used twice in one direction");
    std::size_t boundary = 0;
    for (const auto& [edge, count] : directed) boundary += directed.count({edge.second, edge.first}) == 0;
    LoadOptions options;
    options.keepNormals = !mesh.normals.empty();
    const Mesh back = loadMesh(path, options);
    if (back.positions != mesh.positions || back.triangles != mesh.triangles || back.normals != mesh.normals)
        fail("loadMesh does not read back the arrays written");
    std::fprintf(stderr, "bsn-decimate: %s: %zu vertices, %zu triangles, %zu boundary edges, smallest angle %.2f degrees\n",
                 name.c_str(), mesh.positions.size(), mesh.triangles.size(), boundary, smallest);
    return boundary;
}

std::string degreesText(float degrees) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", double(degrees));
    return text;
}

Mesh inFrame(const std::filesystem::path& path) {
    LoadOptions options;
    options.weldDistance = 0.0f;
    options.keepNormals = false;
    Mesh mesh = loadMesh(path, options);
    const suite::Frame frame = suite::unitDiagonalFrame(mesh);
    for (glm::vec3& p : mesh.positions) p = glm::vec3(frame.apply(glm::dvec3(p)));
    return mesh;
}

}  // namespace

int main(int argc, char** argv) {
    std::filesystem::path in, out, bakedPath, reference;
    long faces = -1;
    float featureDegrees = 180.0f;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--in" && i + 1 < argc) in = argv[++i];
        else if (arg == "--faces" && i + 1 < argc) faces = std::strtol(argv[++i], nullptr, 10);
        else if (arg == "--out" && i + 1 < argc) out = argv[++i];
        else if (arg == "--baked" && i + 1 < argc) bakedPath = argv[++i];
        else if (arg == "--feature-angle" && i + 1 < argc) featureDegrees = std::strtof(argv[++i], nullptr);
        else if (arg == "--reference" && i + 1 < argc) reference = argv[++i];
        else {
            faces = -1;
            break;
        }
    }
    // --faces 0 bakes the truth at each vertex, which has one normal: no features to split at.
    if (in.empty() || out.empty() || faces < 0 || !(featureDegrees > 0.0f && featureDegrees <= 180.0f) ||
        (faces == 0) != !reference.empty() || (faces == 0 && featureDegrees < 180.0f)) {
        std::printf("usage: bsn-decimate --in DENSE.obj --faces N --out COARSE.obj [--baked COARSE_baked.obj]\n"
                    "                    [--feature-angle DEG (dense edges sharper are features; default 180: none)]\n"
                    "       bsn-decimate --in COARSE.obj --faces 0 --reference DENSE.obj --out COARSE.obj [--baked ...]\n"
                    "                    (no --feature-angle)\n"
                    "The recipe of data/realasset/README.md, \"How they were made\"; with --faces 0 the input is kept\n"
                    "(in its own unit-diagonal frame) and baked from the reference's closest points.\n");
        return 2;
    }
    try {
        const Mesh source = inFrame(in);
        Mesh coarse;
        std::string header;
        Mesh baked;
        if (faces > 0) {
            std::vector<std::uint32_t> denseVertex;
            coarse = decimate(source, std::size_t(faces), featureDegrees, denseVertex);
            header = "bsn-decimate --faces " + std::to_string(faces) + " from " + in.filename().string() +
                     (featureDegrees < 180.0f ? " --feature-angle " + degreesText(featureDegrees) : "");
            // The dense mesh's angle-weighted vertex normals, split at its features; per coarse side,
            // the dense side (of the same vertex) whose normal is nearest.
            const Sides dense = vertexSides(source, featureDegrees);
            std::vector<std::vector<std::uint32_t>> denseCorners(source.positions.size());
            for (std::uint32_t f = 0; f < source.triangles.size(); ++f)
                for (int k = 0; k < 3; ++k) denseCorners[source.triangles[f][k]].push_back(3 * f + std::uint32_t(k));
            if (!bakedPath.empty())
                baked = bake(coarse, featureDegrees, [&](std::uint32_t v, const glm::dvec3& sideNormal) {
                    glm::dvec3 best(0.0);
                    double bestAngle = 1e9;
                    for (std::uint32_t c : denseCorners[denseVertex[v]]) {
                        const double a = degreesBetween(dense.normal[c], sideNormal);
                        if (a < bestAngle) bestAngle = a, best = dense.normal[c];
                    }
                    return best;
                });
        } else {
            coarse = source;
            header = "bsn-decimate --faces 0: " + in.filename().string() + " in its unit-diagonal frame, baked from " +
                     reference.filename().string();
            const suite::DenseReference dense(reference, featureDegrees);
            // Whether the frames agree: the coarse vertices' distances to the dense surface.
            std::vector<double> distance;
            for (const glm::vec3& p : coarse.positions) distance.push_back(dense.truth(glm::dvec3(p)).distance);
            std::sort(distance.begin(), distance.end());
            std::fprintf(stderr, "bsn-decimate: distance of the %zu vertices to %s (unit diagonal): median %.2g, 99th percentile %.2g, max %.2g\n",
                         distance.size(), reference.filename().c_str(), distance[distance.size() / 2],
                         distance[std::min(distance.size() - 1, distance.size() * 99 / 100)], distance.back());
            if (!bakedPath.empty())
                baked = bake(coarse, featureDegrees, [&](std::uint32_t v, const glm::dvec3&) {
                    return dense.truth(glm::dvec3(coarse.positions[v])).normal;
                });
        }
        // Another pipeline's mesh is taken as it is: its angles are reported, not required.
        const double minDegrees = faces > 0 ? 6.0 : 0.0;
        writeObj(out, coarse, header);
        check(out, coarse, minDegrees);
        if (!bakedPath.empty()) {
            writeObj(bakedPath, baked, header + " (the baked file)");
            check(bakedPath, baked, minDegrees);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bsn-decimate: %s\n", e.what());
        return 1;
    }
    return 0;
}
