// NormalField: build = validate -> face geometry -> topology -> fans -> vertex normals -> edge
// stencils -> face records; evaluate reads one face's records (src/evaluate.hpp).

#include <bsnormal/normal_field.hpp>

#include "creases.hpp"
#include "edge_stencils.hpp"
#include "face_geometry.hpp"
#include "face_records.hpp"
#include "kernels.hpp"
#include "field_storage.hpp"
#include "topology.hpp"
#include "validate.hpp"
#include "vertex_normals.hpp"

#include <algorithm>

#include <glm/geometric.hpp>
#include <cassert>
#include <numbers>

namespace bsnormal {
namespace detail {
namespace {

template <class T>
std::size_t heapBytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

}  // namespace

std::size_t FieldStorage::memoryBytes() const {
    return heapBytes(faceNormals) + heapBytes(vertexNormals) + heapBytes(phong) + heapBytes(pn) + heapBytes(bspline) + heapBytes(clampedFaces) +
           heapBytes(clampedNormals);
}

const glm::vec3& FieldStorage::clampNormal(std::uint32_t face) const {
    const auto at = std::lower_bound(clampedFaces.begin(), clampedFaces.end(), face);
    assert(at != clampedFaces.end() && *at == face);
    return clampedNormals[std::size_t(at - clampedFaces.begin())];
}

}  // namespace detail

NormalField NormalField::build(const MeshView& mesh, const Options& options) {
    detail::validate(mesh, options);

    auto storage = std::make_unique<detail::FieldStorage>();
    storage->method = options.method;
    storage->faceCount = static_cast<std::uint32_t>(mesh.triangles.size());

    detail::EdgeTopology topology = detail::buildEdgeTopology(mesh.triangles, mesh.positions.size());
    detail::FaceGeometry geometry = detail::computeFaceGeometry(mesh.positions, mesh.triangles);
    detail::assignDegenerateNormals(geometry, mesh.triangles, topology);
    if (options.method == Method::Flat) {
        detail::buildFlatRecords(*storage, geometry);
        return NormalField(std::move(storage));
    }

    const double crease = double(options.creaseAngleDegrees) * std::numbers::pi / 180.0;
    detail::Fans fans = detail::findFans(mesh.triangles, topology, geometry, crease);
    // Everything after works on fans: the topology is freed before the largest temporaries. The
    // B-spline's edge details keep what they need of it to compute each edge once, not per face.
    const std::vector<std::uint32_t> firstHalfEdge =
        options.method == Method::BSpline ? detail::firstHalfEdgeOfEdges(topology) : std::vector<std::uint32_t>{};
    topology = {};
    detail::computeVertexNormals(fans, mesh.positions, mesh.triangles, geometry, options.weighting, mesh.normals);
    switch (options.method) {
    case Method::Phong:
        detail::buildPhongRecords(*storage, fans, geometry);
        break;
    case Method::PN:
        detail::buildPNRecords(*storage, mesh.positions, mesh.triangles, fans, geometry);
        break;
    case Method::BSpline: {
        const std::vector<detail::EdgeDetail> details =
            detail::computeEdgeDetails(mesh.positions, mesh.triangles, fans, geometry, firstHalfEdge,
                                       mesh.normals.empty());
        detail::buildBSplineRecords(*storage, fans, geometry, details);
        break;
    }
    case Method::Flat:
        break;
    }
    return NormalField(std::move(storage));
}

void NormalField::evaluateNormals(std::span<const Hit> hits, std::span<glm::vec3> normals) const noexcept {
    if (storage_) detail::Kernels::evaluateMany(*this, hits, normals);
}

glm::vec3 NormalField::vertexNormal(std::uint32_t face, int corner) const noexcept {
    assert(face < faceCount_ && corner >= 0 && corner < 3);
    switch (method_) {
    case Method::Flat:
        return static_cast<const glm::vec3*>(normals_)[face];
    case Method::Phong: {
        const auto& r = static_cast<const detail::PhongFace*>(faces_)[face];
        return glm::vec3(static_cast<const glm::vec4*>(normals_)[r.normal[corner] & detail::kIndexMask]);
    }
    case Method::PN: {
        const auto& n = static_cast<const detail::PNFace*>(faces_)[face].normal[corner];
        return {n[0], n[1], n[2]};
    }
    case Method::BSpline: {
        const auto& n = static_cast<const detail::BSplineFace*>(faces_)[face].normal[corner];
        return {n[0], n[1], n[2]};
    }
    }
    return {0.0f, 0.0f, 1.0f};
}

glm::vec3 NormalField::shadowRayOrigin(std::uint32_t face, glm::vec2 barycentric, const glm::vec3& p0,
                                       const glm::vec3& p1, const glm::vec3& p2) const noexcept {
    const float w[3] = {1.0f - barycentric.x - barycentric.y, barycentric.x, barycentric.y};
    const glm::vec3 corners[3] = {p0, p1, p2};
    const glm::vec3 p = w[0] * p0 + w[1] * p1 + w[2] * p2;
    glm::vec3 offset(0.0f);
    // Each vertex's tangent plane lifts p where p lies below it; the lifts are blended.
    for (int k = 0; k < 3; ++k) {
        const glm::vec3 n = vertexNormal(face, k);
        offset += w[k] * std::max(0.0f, glm::dot(corners[k] - p, n)) * n;
    }
    return p + offset;
}

std::size_t NormalField::faceCount() const noexcept { return faceCount_; }
std::size_t NormalField::memoryBytes() const noexcept { return storage_ ? storage_->memoryBytes() : 0; }
Method NormalField::method() const noexcept { return method_; }

NormalField::NormalField(std::unique_ptr<detail::FieldStorage> storage) noexcept : storage_(std::move(storage)) {
    bind();
}

void NormalField::bind() noexcept {
    const detail::FieldStorage* s = storage_.get();
    method_ = s ? s->method : Method::Flat;
    faceCount_ = s ? s->faceCount : 0;
    normals_ = nullptr;
    if (s) normals_ = s->method == Method::Flat ? static_cast<const void*>(s->faceNormals.data()) : s->vertexNormals.data();
    midScale_ = s ? s->midScale : 0.0f;
    skewScale_ = s ? s->skewScale : 0.0f;
    faces_ = nullptr;
    kernel_ = detail::Kernels::select(s ? s->method : Method::Flat, s != nullptr);
    if (s) {
        if (s->method == Method::Phong) faces_ = s->phong.data();
        if (s->method == Method::PN) faces_ = s->pn.data();
        if (s->method == Method::BSpline) faces_ = s->bspline.data();
    }
}

NormalField::NormalField() noexcept { bind(); }
NormalField::NormalField(const NormalField& other)
    : storage_(other.storage_ ? std::make_unique<detail::FieldStorage>(*other.storage_) : nullptr) {
    bind();
}
NormalField::NormalField(NormalField&& other) noexcept : storage_(std::move(other.storage_)) {
    bind();
    other.bind();
}
NormalField& NormalField::operator=(const NormalField& other) {
    if (this != &other) *this = NormalField(other);
    return *this;
}
NormalField& NormalField::operator=(NormalField&& other) noexcept {
    storage_ = std::move(other.storage_);
    bind();
    other.bind();
    return *this;
}
NormalField::~NormalField() = default;

}  // namespace bsnormal
