// NormalField: build = validate -> face geometry -> topology -> fans -> vertex normals -> edge
// stencils -> records; evaluate reads one face's records.

#include <bsnormal/normal_field.hpp>

#include "creases.hpp"
#include "edge_stencils.hpp"
#include "face_geometry.hpp"
#include "field_storage.hpp"
#include "pn_triangles.hpp"
#include "topology.hpp"
#include "validate.hpp"
#include "vertex_normals.hpp"

#include <glm/geometric.hpp>

#include <cassert>
#include <cmath>
#include <numbers>

namespace bsnormal {
namespace {

template <class T>
std::size_t heapBytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

// Unit result on the counter-clockwise side of the face. A blend that points below the face
// plane (only where vertex normals disagree strongly with the face, e.g. supplied normals on a
// flipped face) is projected onto the plane and lifted by 1e-5 of its length, so that rounding
// cannot leave it below; the result is continuous. A blend with no direction gives the face normal.
glm::vec3 finish(glm::vec3 n, const glm::vec3& faceNormal) {
    const float below = glm::dot(n, faceNormal);
    if (below < 0.0f) n += (1e-5f * std::sqrt(glm::dot(n, n)) - below) * faceNormal;
    const float lengthSquared = glm::dot(n, n);
    if (!(lengthSquared > 1e-24f)) return faceNormal;
    return n * (1.0f / std::sqrt(lengthSquared));
}

}  // namespace

std::size_t NormalField::Storage::memoryBytes() const {
    return heapBytes(faceNormals) + heapBytes(vertexNormals) + heapBytes(corners) + heapBytes(bspline) +
           heapBytes(pn);
}

NormalField NormalField::build(const MeshView& mesh, const Options& options) {
    detail::validate(mesh, options);

    auto storage = std::make_unique<Storage>();
    storage->method = options.method;
    storage->faceCount = static_cast<std::uint32_t>(mesh.triangles.size());

    const detail::EdgeTopology topology = detail::buildEdgeTopology(mesh.triangles, mesh.positions.size());
    detail::FaceGeometry geometry = detail::computeFaceGeometry(mesh.positions, mesh.triangles);
    detail::assignDegenerateNormals(geometry, mesh.triangles, topology);
    storage->faceNormals.reserve(mesh.triangles.size());
    for (const glm::dvec3& n : geometry.normal) storage->faceNormals.emplace_back(n);

    if (options.method != Method::Flat) {
        const double crease = double(options.creaseAngleDegrees) * std::numbers::pi / 180.0;
        detail::Fans fans = detail::findFans(mesh.triangles, topology, geometry, crease);
        detail::computeVertexNormals(fans, mesh.positions, mesh.triangles, geometry, options.weighting,
                                     mesh.normals);
        storage->vertexNormals.reserve(fans.count());
        for (const glm::dvec3& n : fans.normal) storage->vertexNormals.emplace_back(n);

        if (options.method == Method::Phong || options.method == Method::PN) {
            storage->corners.resize(mesh.triangles.size());
            for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
                for (int k = 0; k < 3; ++k) storage->corners[f][k] = fans.fanOfCorner[3 * f + k];
        }
        if (options.method == Method::PN) {
            storage->pn.resize(mesh.triangles.size());
            for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
                for (int k = 0; k < 3; ++k) {
                    const glm::dvec3 pi(mesh.positions[mesh.triangles[f][k]]);
                    const glm::dvec3 pj(mesh.positions[mesh.triangles[f][(k + 1) % 3]]);
                    storage->pn[f].mid[k] = glm::vec3(detail::pnMidEdgeNormal(
                        pi, fans.normal[fans.fanOfCorner[3 * f + k]], pj,
                        fans.normal[fans.fanOfCorner[3 * f + (k + 1) % 3]]));
                }
        }
        if (options.method == Method::BSpline) {
            const std::vector<detail::EdgeDetail> details =
                detail::computeEdgeDetails(mesh.positions, mesh.triangles, fans, geometry, mesh.normals.empty());
            storage->bspline.resize(mesh.triangles.size());
            for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
                detail::BSplineFace& record = storage->bspline[f];
                for (int k = 0; k < 3; ++k) {
                    record.normalIndex[k] = fans.fanOfCorner[3 * f + k];
                    record.mid[k] = glm::vec3(details[3 * f + k].mid);
                    record.skew[k] = glm::vec3(details[3 * f + k].skew);
                }
            }
        }
    }

    NormalField field;
    field.storage_ = std::move(storage);
    return field;
}

glm::vec3 NormalField::evaluateNormal(std::uint32_t face, glm::vec2 barycentric) const noexcept {
    assert(storage_ && face < storage_->faceCount);
    const Storage& s = *storage_;
    const glm::vec3& faceNormal = s.faceNormals[face];
    const float b = barycentric.x, c = barycentric.y, a = 1.0f - b - c;
    switch (s.method) {
    case Method::Flat:
        return faceNormal;
    case Method::Phong: {
        const glm::uvec3& i = s.corners[face];
        return finish(a * s.vertexNormals[i[0]] + b * s.vertexNormals[i[1]] + c * s.vertexNormals[i[2]],
                      faceNormal);
    }
    case Method::PN: {
        // Quadratic Bernstein blend; the factor 2 on the mid-edge terms keeps linear precision.
        const glm::uvec3& i = s.corners[face];
        const detail::PNFace& r = s.pn[face];
        const glm::vec3 n = (a * a) * s.vertexNormals[i[0]] + (b * b) * s.vertexNormals[i[1]] +
                            (c * c) * s.vertexNormals[i[2]] +
                            2.0f * ((a * b) * r.mid[0] + (b * c) * r.mid[1] + (c * a) * r.mid[2]);
        return finish(n, faceNormal);
    }
    case Method::BSpline: {
        const detail::BSplineFace& r = s.bspline[face];
        const glm::vec3 n = a * s.vertexNormals[r.normalIndex[0]] + b * s.vertexNormals[r.normalIndex[1]] +
                            c * s.vertexNormals[r.normalIndex[2]] + (a * b) * (r.mid[0] + (b - a) * r.skew[0]) +
                            (b * c) * (r.mid[1] + (c - b) * r.skew[1]) +
                            (c * a) * (r.mid[2] + (a - c) * r.skew[2]);
        return finish(n, faceNormal);
    }
    }
    return faceNormal;
}

std::size_t NormalField::faceCount() const noexcept { return storage_ ? storage_->faceCount : 0; }
std::size_t NormalField::memoryBytes() const noexcept { return storage_ ? storage_->memoryBytes() : 0; }
Method NormalField::method() const noexcept { return storage_ ? storage_->method : Method::Flat; }

NormalField::NormalField() noexcept = default;
NormalField::NormalField(const NormalField& other)
    : storage_(other.storage_ ? std::make_unique<Storage>(*other.storage_) : nullptr) {}
NormalField::NormalField(NormalField&& other) noexcept = default;
NormalField& NormalField::operator=(const NormalField& other) {
    if (this != &other) storage_ = other.storage_ ? std::make_unique<Storage>(*other.storage_) : nullptr;
    return *this;
}
NormalField& NormalField::operator=(NormalField&& other) noexcept = default;
NormalField::~NormalField() = default;

}  // namespace bsnormal
