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

    const detail::EdgeTopology topology = detail::buildEdgeTopology(mesh.triangles, mesh.positions.size());
    detail::FaceGeometry geometry = detail::computeFaceGeometry(mesh.positions, mesh.triangles);
    detail::assignDegenerateNormals(geometry, mesh.triangles, topology);
    if (options.method == Method::Flat) {
        detail::buildFlatRecords(*storage, geometry);
        return NormalField(std::move(storage));
    }

    const double crease = double(options.creaseAngleDegrees) * std::numbers::pi / 180.0;
    detail::Fans fans = detail::findFans(mesh.triangles, topology, geometry, crease);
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
            detail::computeEdgeDetails(mesh.positions, mesh.triangles, fans, geometry, mesh.normals.empty());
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
