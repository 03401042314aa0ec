// NormalField, the facade: build() runs the pipeline of src/build/ (build/pipeline.cpp); the
// evaluation reads the records of src/eval/ through the kernel chosen when the field was bound.

#include <bsnormal/error.hpp>
#include <bsnormal/normal_field.hpp>
#include <bsnormal/topology.hpp>

#include "build/pipeline.hpp"
#include "eval/derivatives.hpp"
#include "common/parallel.hpp"
#include "eval/kernels.hpp"
#include "eval/records.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <limits>
#include <string>

namespace bsnormal {

NormalField NormalField::build(const MeshView& mesh, const Options& options) {
    return NormalField(detail::buildFieldStorage(mesh, options));
}

NormalField NormalField::build(const MeshView& mesh, const Topology& topology, const Options& options) {
    static const detail::PreparedTopology empty;
    const detail::PreparedTopology& prepared = topology.prepared_ ? *topology.prepared_ : empty;
    if (mesh.triangles.size() != prepared.triangles.size())
        throw Error("bsnormal: the mesh has " + std::to_string(mesh.triangles.size()) +
                    " triangles but its topology was made for " + std::to_string(prepared.triangles.size()));
    if (mesh.positions.size() != prepared.vertexCount)
        throw Error("bsnormal: the mesh has " + std::to_string(mesh.positions.size()) +
                    " vertices but its topology was made for " + std::to_string(prepared.vertexCount));
    // The same triangles, checked in parallel blocks; the first difference is named.
    const std::size_t different = detail::findFirst(
        detail::resolveThreads(options.threads), (mesh.triangles.size() + 1023) / 1024, [&](std::size_t block) {
            const std::size_t begin = 1024 * block, count = std::min<std::size_t>(1024, mesh.triangles.size() - begin);
            return std::memcmp(mesh.triangles.data() + begin, prepared.triangles.data() + begin,
                               count * sizeof(glm::uvec3)) != 0;
        });
    if (different != (mesh.triangles.size() + 1023) / 1024) {
        std::size_t t = 1024 * different;
        while (mesh.triangles[t] == prepared.triangles[t]) ++t;
        throw Error("bsnormal: triangle " + std::to_string(t) + " of the mesh is not the one its topology was made for");
    }
    // An empty Topology has no edge table at all: its one valid mesh, the empty one, builds alone.
    return NormalField(detail::buildFieldStorage(mesh, options, topology.prepared_ ? &prepared : nullptr));
}

void NormalField::evaluateNormals(std::span<const Hit> hits, std::span<glm::vec3> normals) const noexcept {
    if (storage_) detail::evaluateMany(*storage_, hits, normals);
}

NormalDerivatives NormalField::evaluateNormalDerivatives(std::uint32_t face, glm::vec2 barycentric) const noexcept {
    const glm::vec3 normal = evaluateNormal(face, barycentric);
    if (!storage_) return {normal, glm::vec3(0.0f), glm::vec3(0.0f)};
    return detail::normalDerivatives(*storage_, face, barycentric, normal);
}

void NormalField::evaluateNormalDerivatives(std::span<const Hit> hits, std::span<NormalDerivatives> out) const noexcept {
    assert(hits.size() == out.size());
    for (std::size_t i = 0; i < hits.size(); ++i) out[i] = evaluateNormalDerivatives(hits[i].face, hits[i].barycentric);
}

glm::vec3 NormalField::vertexNormal(std::uint32_t face, int corner) const noexcept {
    assert(storage_ && face < storage_->faceCount && corner >= 0 && corner < 3);
    return storage_->vertexNormal(face, corner);
}

glm::vec3 NormalField::shadowRayOrigin(std::uint32_t face, glm::vec2 barycentric, const glm::vec3& p0,
                                       const glm::vec3& p1, const glm::vec3& p2) const noexcept {
    // In double: differences of float vertices are exact there and cannot overflow, so faces wider
    // than float's range still get a finite origin (the result is clamped into float's range).
    const double w[3] = {1.0 - double(barycentric.x) - double(barycentric.y), barycentric.x, barycentric.y};
    const glm::dvec3 corners[3] = {p0, p1, p2};
    const glm::dvec3 p = w[0] * corners[0] + w[1] * corners[1] + w[2] * corners[2];
    glm::dvec3 offset(0.0);
    // Each vertex's tangent plane lifts p where p lies below it; the lifts are blended.
    for (int k = 0; k < 3; ++k) {
        const glm::dvec3 n(vertexNormal(face, k));
        offset += w[k] * std::max(0.0, glm::dot(corners[k] - p, n)) * n;
    }
    const double largest = std::numeric_limits<float>::max();
    return glm::vec3(glm::clamp(p + offset, glm::dvec3(-largest), glm::dvec3(largest)));
}

std::size_t NormalField::faceCount() const noexcept { return storage_ ? storage_->faceCount : 0; }
std::size_t NormalField::memoryBytes() const noexcept { return storage_ ? storage_->memoryBytes() : 0; }
Method NormalField::method() const noexcept { return storage_ ? storage_->method : Method::Flat; }

NormalField::NormalField(std::unique_ptr<detail::FieldStorage> storage) noexcept : storage_(std::move(storage)) {
    bind();
}

void NormalField::bind() noexcept {
    records_ = storage_ ? storage_->records() : nullptr;
    kernel_ = detail::selectKernel(storage_.get());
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
