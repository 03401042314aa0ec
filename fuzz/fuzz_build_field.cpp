// libFuzzer target: NormalField::build on a mesh decoded from arbitrary bytes (any counts, raw or
// small-integer coordinates with NaN, huge and tiny values, any indices, optional normals, any
// options, valid or not), then evaluation at hits decoded from the rest. build may reject with
// Error; once it accepts, these promises of normal_field.hpp are checked: the face count, finite
// unit results (evaluateNormal, vertexNormal), the batch form bit for bit, the counter-clockwise
// side, corner interpolation where the vertex normal is above its face, and a shadow-ray origin
// never below a face whose vertex normals are above it, on faces within 2^124 of the origin:
// shadowRayOrigin computes in float, and a face whose vertices differ by more than FLT_MAX (3.4e38,
// possible from 1.7e38 on) gets an infinite origin, which its contract does not exclude (a
// finding, not checked here). Continuity across edges is not checked here (tests/api cover it).
//
// Layout: [method] [weighting] [flags] [crease] [vertex count] [triangle count] [scale exponent]
// [crease as a float, if flagged] then the coordinates, the indices, the normals (if flagged), then hits of 4 bytes each
// (face, u, v, nudge). Missing bytes read as 0.

#include "metrics.hpp"

#include <bsnormal/bsnormal.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Bytes in(data, size);
    Options options;
    options.method = static_cast<Method>(in.take<std::uint8_t>() % 5);              // 4: invalid
    options.weighting = static_cast<VertexWeighting>(in.take<std::uint8_t>() % 4);  // 3: invalid
    const auto flags = in.take<std::uint8_t>();
    const auto crease = in.take<std::uint8_t>();
    const std::size_t vertexCount = in.take<std::uint8_t>() % 65;
    const std::size_t triangleCount = in.take<std::uint8_t>() % 129;
    const int exponent = int(in.take<std::uint8_t>() % 64) - 32 - 7;  // int8 * 2^-39 ... 2^24: tiny to large
    options.creaseAngleDegrees = (flags & kRawCrease) ? in.take<float>() : 180.0f * float(crease) / 255.0f;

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
        // Each lift is along its vertex normal: above the face where the three normals are. The
        // origin is computed in float: beyond 2^124 from the origin (FLT_MAX / 16) a difference of
        // two vertices, or a lift, can overflow to infinity (see the header).
        if (scale > 0x1p124) continue;
        bool normalsAbove = true;
        for (int k = 0; k < 3; ++k) normalsAbove = normalsAbove && glm::dot(glm::dvec3(field.vertexNormal(h.face, k)), ng) >= 0.0;
        if (normalsAbove && glm::dot(glm::dvec3(origin) - p, ng) < -1e-5 * scale)
            broken("shadowRayOrigin is below the face", h.face, h.barycentric, origin);
    }
    return 0;
}
