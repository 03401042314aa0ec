// libFuzzer target: NormalField::build on a mesh decoded from arbitrary bytes (any counts, raw or
// small-integer coordinates with NaN, huge and tiny values, any indices, optional normals, any
// options, valid or not), then evaluation at hits decoded from the rest. build may reject with
// Error; once it accepts, these promises of normal_field.hpp are checked:
// - the face count; finite unit results (|length - 1| <= 1e-5) of evaluateNormal at every hit and
//   at every face's corners and centroid, and of vertexNormal; evaluateNormals bit for bit;
// - on faces that are clearly not degenerate (twice the area above 1e-6 of the longest edge
//   squared): the result on the counter-clockwise side (dot with the face normal >= -1e-4); at a
//   corner whose vertex normal is above the face (dot > 1e-2), that vertex normal (within 1e-5);
//   a finite shadow-ray origin, not below a face whose three vertex normals are above it (by at
//   most 1e-5 of the largest vertex distance from the origin), at any scale (faces wider than
//   FLT_MAX included: fuzzing found that float arithmetic there gave infinite origins, and
//   shadowRayOrigin now computes in double);
// - continuity across joined edges: at t = 1/8, 2/8, ..., 7/8 of an edge (weights 1 - t and t,
//   exact in float, so both faces name the same point), the two faces' normals agree within
//   32 u (c1 + c2) + 8 u radians, u = 2^-24, c = (sum of the lengths of the blend's terms) /
//   (length of the blend), the blend's condition number, computed in double from the records of a
//   second build (src/eval/records.hpp; the vertex normals are checked to be the field's). A float
//   blend has at most nine terms (BSpline), each at most five roundings from the record, summed in
//   eight additions, so to first order it is off by at most 13 u times the sum of its terms'
//   lengths, its direction by 13 u c; normalizing adds a few u. (Method::Cubic's blend on an
//   edge has three corner and six offset terms with a few more roundings each: within the same
//   factor 2.5, not yet measured by fuzzing.) The tolerance is about 2.5 times
//   the two faces' bounds together (fuzzing measured at most 1.4 u (c1 + c2)); 32 u (c1 + c2) is
//   at least 3.8e-6 rad, 2.2e-4 degrees.
//   An edge is checked only where the field joins its faces and the contract promises continuity,
//   so these are skipped:
//   - edges without exactly two faces, or whose two faces run them in the same direction, or whose
//     faces are degenerate or nearly so (as above): the library does not join them;
//   - edges whose dihedral angle (in double, the library's formula) is not at least 1e-6 rad below
//     the crease angle: hard edges, and those too close to the threshold to tell;
//   - edges whose faces do not have bit-identical vertex normals at both ends: not joined there
//     (Method::Flat, whose vertex normals are the face normals; a fan split because its face
//     normals cancel);
//   - edges of a face with a vertex normal below it or almost in its plane (dot with the face
//     normal < 1e-3), and points where either face's blend (from the records) points below its
//     face or within 1e-3 of its plane (relative to its length): where the field lifts the blend
//     into the face plane, the documented exception (docs/method.md, section 7, "The hemisphere").
//     The B-spline's edge terms can pull a blend below its face even where every vertex normal
//     is above it.
//   No scale is skipped: the geometry above is computed in double from the float coordinates, and
//   the tolerance is scale-free. Points along an edge are only those seven; corners are covered by
//   interpolation above.
//
// With seams joined (Options::seams, from two flag bits), the edges checked are those of the
// joined topology (src/build/2_topology.hpp), seams included.
//
// Layout: [method] [weighting] [flags] [crease] [vertex count] [triangle count] [scale exponent]
// [crease as a float, if flagged] then the coordinates, the indices, the normals (if flagged), then hits of 4 bytes each
// (face, u, v, nudge). Missing bytes read as 0.

#include "build/2_topology.hpp"
#include "build/pipeline.hpp"
#include "eval/records.hpp"
#include "metrics.hpp"

#include <bsnormal/bsnormal.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <tuple>
#include <vector>

namespace {

using namespace bsnormal;

class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    template <class T>
    T take() {
        T value{};
        const std::size_t n = std::min(sizeof(T), size_ - pos_);
        std::memcpy(&value, data_ + pos_, n);
        pos_ += n;
        return value;
    }
    bool empty() const { return pos_ == size_; }

private:
    const std::uint8_t* data_;
    std::size_t size_, pos_ = 0;
};

enum Flags : std::uint8_t {
    kNormals = 1,       // supply vertex normals
    kRawCrease = 2,     // the crease angle as a raw float (NaN, negative, huge); else a byte
    kRawFloats = 4,     // coordinates as raw float bits; else small integers times 2^exponent
    kRawIndices = 8,    // indices as raw 32-bit values; else a byte modulo (vertex count + 1)
    kJoinAll = 16,      // Options::seams = SamePositions (with kJoinNone too: an invalid value)
    kJoinNone = 32,     // Options::seams = None; neither: the default
};

[[noreturn]] void broken(const char* what, std::uint32_t face, glm::vec2 at, glm::vec3 n) {
    std::fprintf(stderr, "fuzz_build_field: %s: face %u at (%g, %g): (%g, %g, %g)\n", what, face, double(at.x),
                 double(at.y), double(n.x), double(n.y), double(n.z));
    std::abort();
}

float coordinate(Bytes& in, std::uint8_t flags, int exponent) {
    if (flags & kRawFloats) return in.take<float>();
    return std::ldexp(float(in.take<std::int8_t>()), exponent);
}

// The blend a face's record gives at corner weights w, before normalization, and the sum of the
// lengths of its terms, both in double: rounding moves a float blend by a few units in the last
// place of that sum, so sum / |blend| is the blend's condition number (docs/method.md, sections 3
// and 6, give the terms).
struct Blend {
    glm::dvec3 value{0.0};
    double terms = 0.0;
    void add(double weight, const glm::dvec3& v) {
        value += weight * v;
        terms += std::abs(weight) * glm::length(v);
    }
};

Blend blendOf(const detail::FieldStorage& s, std::uint32_t face, const double (&w)[3]) {
    Blend blend;
    auto int3 = [](const auto& v, double scale) { return scale * glm::dvec3(double(v[0]), double(v[1]), double(v[2])); };
    for (int k = 0; k < 3; ++k) {
        const int l = (k + 1) % 3;  // edge k runs from corner k to corner l
        const glm::dvec3 n(s.vertexNormal(face, k));
        switch (s.method) {
        case Method::Flat:
            if (k == 0) blend.add(1.0, n);
            break;
        case Method::Phong: blend.add(w[k], n); break;
        case Method::PN:
            blend.add(w[k] * w[k], n);
            blend.add(2.0 * w[k] * w[l], int3(s.pn[face].mid[k], 1.0 / double(detail::kInt16Max)));
            break;
        case Method::BSpline:
            blend.add(w[k], n);
            blend.add(w[k] * w[l], int3(s.bspline[face].mid[k], double(s.midScale)));
            blend.add(w[k] * w[l] * (w[l] - w[k]), int3(s.bspline[face].skew[k], double(s.skewScale)));
            break;
        case Method::Cubic: {
            // The cubic Bezier triangle; its correction term is zero on the edges, where this is
            // asked (the centre's term too, kept for completeness).
            const detail::CubicFace& r = s.cubic[face];
            const glm::dvec3 nl(s.vertexNormal(face, l));
            blend.add(w[k] * w[k] * w[k], n);
            blend.add(3.0 * w[k] * w[k] * w[l], n + int3(r.edge[k][0], double(s.edgeScale)));
            blend.add(3.0 * w[k] * w[l] * w[l], nl + int3(r.edge[k][1], double(s.edgeScale)));
            if (k == 0) {
                const double x = double(r.centre) / double(detail::kUint8Max);
                const double step = (1.0 - x) * detail::kCubicCentreStep + x * detail::kCubicAdaptiveStep;
                glm::dvec3 corners(0.0), edges(0.0);
                for (int i = 0; i < 3; ++i) {
                    const glm::dvec3 ni(s.vertexNormal(face, i)), nj(s.vertexNormal(face, (i + 1) % 3));
                    corners += ni;
                    edges += ni + int3(r.edge[i][0], double(s.edgeScale)) + nj + int3(r.edge[i][1], double(s.edgeScale));
                }
                blend.add(w[0] * w[1] * w[2], (8.0 - 18.0 * step) * corners + (9.0 * step - 3.0) * edges);
            }
            break;
        }
        }
    }
    return blend;
}

double radiansBetween(const glm::vec3& a, const glm::vec3& b) {
    const glm::dvec3 x(a), y(b);
    return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y));
}

// The face's unit normal, as the library computes it (docs/method.md, section 2), where the face
// is clearly not degenerate (twice its area above 1e-6 of its longest edge squared, a million
// times the library's own threshold, so that the two tests cannot disagree); zero elsewhere.
glm::dvec3 clearFaceNormal(const MeshView& mesh, std::uint32_t face) {
    const glm::uvec3 t = mesh.triangles[face];
    const glm::dvec3 p0(mesh.positions[t[0]]), p1(mesh.positions[t[1]]), p2(mesh.positions[t[2]]);
    const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0);
    const double longest = std::max({glm::dot(p1 - p0, p1 - p0), glm::dot(p2 - p1, p2 - p1), glm::dot(p0 - p2, p0 - p2)});
    const double twiceArea = glm::length(cross);
    if (!std::isfinite(longest) || !(twiceArea > 1e-6 * longest)) return glm::dvec3(0.0);
    return cross / twiceArea;
}


// Continuity across joined edges: both faces of an edge that the field joins give the same normal
// at the same point of it, within what rounding allows (see the header).
void checkContinuity(const NormalField& field, const MeshView& mesh, const Options& options) {
    const auto faceCount = static_cast<std::uint32_t>(mesh.triangles.size());
    std::vector<glm::dvec3> faceNormal(faceCount);
    std::vector<bool> normalsAbove(faceCount);
    for (std::uint32_t f = 0; f < faceCount; ++f) {
        faceNormal[f] = clearFaceNormal(mesh, f);
        bool above = faceNormal[f] != glm::dvec3(0.0);
        for (int k = 0; k < 3; ++k) above = above && glm::dot(glm::dvec3(field.vertexNormal(f, k)), faceNormal[f]) >= 1e-3;
        normalsAbove[f] = above;
    }

    struct HalfEdge {
        std::uint32_t lo, hi, face;
        int corner;  // the half-edge runs from this corner to the next
    };
    std::vector<HalfEdge> halfEdges;
    for (std::uint32_t f = 0; f < faceCount; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
            if (a != b) halfEdges.push_back({std::min(a, b), std::max(a, b), f, k});
        }
    std::sort(halfEdges.begin(), halfEdges.end(), [](const HalfEdge& x, const HalfEdge& y) {
        return std::tie(x.lo, x.hi, x.face, x.corner) < std::tie(y.lo, y.hi, y.face, y.corner);
    });

    const double crease = double(options.creaseAngleDegrees) * std::numbers::pi / 180.0;
    constexpr double u = 0x1p-24;  // float's unit roundoff
    // The same build again, for its records, which give each blend's condition number: made for
    // the first edge to check (most inputs have none).
    std::unique_ptr<detail::FieldStorage> storage;
    for (std::size_t i = 0, j; i < halfEdges.size(); i = j) {
        for (j = i + 1; j < halfEdges.size() && halfEdges[j].lo == halfEdges[i].lo && halfEdges[j].hi == halfEdges[i].hi;)
            ++j;
        if (j - i != 2) continue;  // a boundary or a non-manifold edge
        const HalfEdge& e1 = halfEdges[i];
        const HalfEdge& e2 = halfEdges[i + 1];
        const std::uint32_t f1 = e1.face, f2 = e2.face;
        // Corners at the edge's two ends: s at vertex mesh.triangles[f1][e1.corner], e at the other.
        const int s1 = e1.corner, end1 = (e1.corner + 1) % 3, s2 = (e2.corner + 1) % 3, end2 = e2.corner;
        if (f1 == f2 || mesh.triangles[f1][s1] != mesh.triangles[f2][s2]) continue;  // not opposite directions
        if (!normalsAbove[f1] || !normalsAbove[f2]) continue;
        const glm::dvec3 &n1 = faceNormal[f1], &n2 = faceNormal[f2];
        const double dihedral = std::atan2(glm::length(glm::cross(n1, n2)), glm::dot(n1, n2));
        if (!(dihedral <= crease - 1e-6)) continue;  // a hard edge, or too close to the threshold to tell
        if (field.vertexNormal(f1, s1) != field.vertexNormal(f2, s2) ||
            field.vertexNormal(f1, end1) != field.vertexNormal(f2, end2))
            continue;  // not joined at an end: Flat, or a fan split because its normals cancel
        if (!storage) {
            storage = detail::buildFieldStorage(mesh, options);
            for (std::uint32_t f = 0; f < faceCount; ++f)
                for (int k = 0; k < 3; ++k)
                    if (const glm::vec3 n = field.vertexNormal(f, k); n != storage->vertexNormal(f, k))
                        broken("a second build gives other vertex normals", f, {}, n);
        }
        for (int step = 1; step < 8; ++step) {
            const float t = float(step) / 8.0f;  // 1 - t is exact too: the same point on both faces
            float w1[3] = {0.0f, 0.0f, 0.0f}, w2[3] = {0.0f, 0.0f, 0.0f};
            w1[s1] = w2[s2] = 1.0f - t;
            w1[end1] = w2[end2] = t;
            const double d1[3] = {w1[0], w1[1], w1[2]}, d2[3] = {w2[0], w2[1], w2[2]};
            const Blend b1 = blendOf(*storage, f1, d1), b2 = blendOf(*storage, f2, d2);
            // Where a blend points below its face, or nearly along it, the field may lift it
            // (normal_field.hpp): the documented exception.
            const double l1 = glm::length(b1.value), l2 = glm::length(b2.value);
            if (!(glm::dot(b1.value, n1) > 1e-3 * l1) || !(glm::dot(b2.value, n2) > 1e-3 * l2)) continue;
            const glm::vec3 a = field.evaluateNormal(f1, {w1[1], w1[2]});
            const glm::vec3 b = field.evaluateNormal(f2, {w2[1], w2[2]});
            const double cond = b1.terms / l1 + b2.terms / l2;
            const double angle = radiansBetween(a, b);
            if (angle > 32.0 * u * cond + 8.0 * u) {
                std::fprintf(stderr, "fuzz_build_field: faces %u and %u differ by %g rad at t = %g of their edge "
                             "(condition %g): (%g, %g, %g) and (%g, %g, %g)\n", f1, f2, angle, double(t), cond,
                             double(a.x), double(a.y), double(a.z), double(b.x), double(b.y), double(b.z));
                std::abort();
            }
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Bytes in(data, size);
    Options options;
    options.method = static_cast<Method>(in.take<std::uint8_t>() % 6);              // 5: invalid
    options.weighting = static_cast<VertexWeighting>(in.take<std::uint8_t>() % 4);  // 3: invalid
    const auto flags = in.take<std::uint8_t>();
    const auto crease = in.take<std::uint8_t>();
    const std::size_t vertexCount = in.take<std::uint8_t>() % 65;
    const std::size_t triangleCount = in.take<std::uint8_t>() % 129;
    const int exponent = int(in.take<std::uint8_t>() % 64) - 32 - 7;  // int8 * 2^-39 ... 2^24: tiny to large
    options.creaseAngleDegrees = (flags & kRawCrease) ? in.take<float>() : 180.0f * float(crease) / 255.0f;
    if (flags & (kJoinAll | kJoinNone))
        options.seams = (flags & kJoinNone) ? ((flags & kJoinAll) ? static_cast<SeamJoining>(3) : SeamJoining::None)
                                            : SeamJoining::SamePositions;

    std::vector<glm::vec3> positions(vertexCount), normals;
    for (glm::vec3& p : positions)
        for (int a = 0; a < 3; ++a) p[a] = coordinate(in, flags, exponent);
    std::vector<glm::uvec3> triangles(triangleCount);
    for (glm::uvec3& t : triangles)
        for (int k = 0; k < 3; ++k)
            t[k] = (flags & kRawIndices) ? in.take<std::uint32_t>()
                                         : std::uint32_t(in.take<std::uint8_t>() % (vertexCount + 1));
    if (flags & kNormals) {
        normals.resize(vertexCount);
        for (glm::vec3& n : normals)
            for (int a = 0; a < 3; ++a) n[a] = coordinate(in, flags, 0);
    }

    NormalField field;
    try {
        field = NormalField::build({positions, triangles, normals}, options);
    } catch (const Error&) {
        return 0;
    }
    if (field.faceCount() != triangleCount) broken("faceCount differs from the triangle count", 0, {}, {});
    if (triangleCount == 0) return 0;

    std::vector<Hit> hits;
    while (!in.empty() && hits.size() < 64) {
        const std::uint32_t face = in.take<std::uint8_t>() % triangleCount;
        float u = float(in.take<std::uint8_t>()) / 255.0f, v = float(in.take<std::uint8_t>()) / 255.0f;
        if (u + v > 1.0f) u = 1.0f - u, v = 1.0f - v;  // into the closed triangle, edges included
        const auto nudge = in.take<std::uint8_t>();     // up to 1e-6 outside is promised too
        if (nudge & 1) u -= 1e-6f;
        if (nudge & 2) v += 1e-6f;
        hits.push_back({face, {u, v}});
    }
    for (std::uint32_t f = 0; f < triangleCount; ++f)
        for (glm::vec2 corner : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(1.0f / 3.0f)})
            hits.push_back({f, corner});

    std::vector<glm::vec3> batch(hits.size());
    field.evaluateNormals(hits, batch);
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const Hit& h = hits[i];
        const glm::vec3 n = field.evaluateNormal(h.face, h.barycentric);
        if (!suite::isUnit(n)) broken("evaluateNormal is not a finite unit vector", h.face, h.barycentric, n);
        if (std::memcmp(&n, &batch[i], sizeof n) != 0)
            broken("evaluateNormals differs from evaluateNormal", h.face, h.barycentric, batch[i]);
    }
    for (std::uint32_t f = 0; f < triangleCount; ++f)
        for (int k = 0; k < 3; ++k)
            if (const glm::vec3 n = field.vertexNormal(f, k); !suite::isUnit(n))
                broken("vertexNormal is not a finite unit vector", f, {}, n);

    // On faces with a normal of their own (clearly not degenerate, so that the library's test
    // and this one agree): the result lies on the counter-clockwise side; at a corner whose vertex
    // normal is above the face it is that vertex normal; the shadow-ray origin is never below it.
    const glm::vec2 corners[3] = {{0, 0}, {1, 0}, {0, 1}};
    for (const Hit& h : hits) {
        const glm::uvec3 t = triangles[h.face];
        const glm::dvec3 p0(positions[t[0]]), p1(positions[t[1]]), p2(positions[t[2]]);
        const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0);
        const double longest = std::max({glm::dot(p1 - p0, p1 - p0), glm::dot(p2 - p1, p2 - p1), glm::dot(p0 - p2, p0 - p2)});
        if (!(glm::length(cross) > 1e-6 * longest) || !std::isfinite(longest)) continue;
        const glm::dvec3 ng = glm::normalize(cross);
        const glm::vec3 n = field.evaluateNormal(h.face, h.barycentric);
        if (glm::dot(glm::dvec3(n), ng) < -1e-4) broken("evaluateNormal points below the face", h.face, h.barycentric, n);
        for (int k = 0; k < 3; ++k) {
            if (h.barycentric != corners[k]) continue;
            const glm::dvec3 vertex(field.vertexNormal(h.face, k));
            if (glm::dot(vertex, ng) > 1e-2 && glm::length(glm::dvec3(n) - vertex) > 1e-5)
                broken("evaluateNormal at a corner is not its vertex normal", h.face, h.barycentric, n);
        }
        const glm::vec3 origin =
            field.shadowRayOrigin(h.face, h.barycentric, positions[t[0]], positions[t[1]], positions[t[2]]);
        const double w[3] = {1.0 - double(h.barycentric.x) - double(h.barycentric.y), h.barycentric.x, h.barycentric.y};
        const glm::dvec3 p = w[0] * p0 + w[1] * p1 + w[2] * p2;
        const double scale = std::max({glm::length(p0), glm::length(p1), glm::length(p2)});
        // Each lift is along its vertex normal: above the face where the three normals are.
        if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.z))
            broken("shadowRayOrigin is not finite", h.face, h.barycentric, origin);
        bool normalsAbove = true;
        for (int k = 0; k < 3; ++k) normalsAbove = normalsAbove && glm::dot(glm::dvec3(field.vertexNormal(h.face, k)), ng) >= 0.0;
        if (normalsAbove && glm::dot(glm::dvec3(origin) - p, ng) < -1e-5 * scale)
            broken("shadowRayOrigin is below the face", h.face, h.barycentric, origin);
    }

    // Continuity over the edges of the topology the field sees: with seams joined, the caller's
    // triangles with the seams' copies renamed (the same faces and corners), which also makes the
    // second build's vertex normals a check that joining is idempotent.
    const bool join = options.seams == SeamJoining::SamePositions ||
                      (options.seams == SeamJoining::SameNormals && !normals.empty());
    detail::Buffer<glm::uvec3> joined;
    if (join) joined = detail::joinSeams(positions, triangles, normals);
    if (joined.empty()) joined.assign(triangles.begin(), triangles.end());
    checkContinuity(field, MeshView{positions, joined, normals}, options);
    return 0;
}
