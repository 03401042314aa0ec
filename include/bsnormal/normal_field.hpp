#pragma once
// bsnormal::NormalField: smooth shading normals on a coarse triangle mesh.
//
//   auto field = bsnormal::NormalField::build({positions, triangles});   // once, allocates
//   glm::vec3 n = field.evaluateNormal(hit.primID, {hit.u, hit.v});       // per hit, no allocation
//
// The method and its maths: docs/method.md.

#include <bsnormal/export.hpp>
#include <bsnormal/mesh_view.hpp>
#include <bsnormal/options.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace bsnormal {

namespace detail {
struct FieldStorage;  // what a build made; defined in the library only
}
class Topology;

/// The shading normal at a point of a face and its derivatives with respect to the barycentrics
/// (NormalField::evaluateNormalDerivatives). Object space; the derivatives per unit barycentric.
struct NormalDerivatives {
    glm::vec3 normal;  ///< unit, bit for bit NormalField::evaluateNormal's
    glm::vec3 dndu;    ///< d normal / du at fixed v: along the parametric direction p1 - p0
    glm::vec3 dndv;    ///< d normal / dv at fixed u: along the parametric direction p2 - p0
};

/// An immutable normal field over one mesh. Build once (allocates, may throw), then evaluate from
/// any number of threads (const, noexcept, allocation-free). Copies share nothing mutable.
class BSNORMAL_API NormalField {
public:
    /// Preprocesses `mesh` for `options.method`: validation, vertex normals, per-edge data.
    /// Time and memory are linear in the mesh size; the mesh arrays are not kept.
    ///
    /// Throws Error naming the culprit when a position or supplied normal is NaN or infinite
    /// (vertex index), a supplied normal has zero length (vertex index), a triangle indexes a
    /// vertex out of range (triangle index), `normals` is non-empty but not the size of
    /// `positions`, there are more than 2^32 - 1 triangles, `options` is out of range, or (Phong)
    /// the mesh needs more than 2^31 - 1 vertex normals.
    /// Everything else is valid input and evaluates to finite unit normals; the fallbacks for
    /// degenerate geometry (zero-area triangles, face normals that cancel) are in docs/method.md.
    static NormalField build(const MeshView& mesh, const Options& options = {});

    /// The refit of a deforming mesh: build(mesh, options), bit for bit, for a mesh whose
    /// triangles `topology` was made from (include <bsnormal/topology.hpp>). Skips what depends on
    /// the triangles alone: their validation and edge grouping (except where Options::seams joins
    /// vertices: which it joins depends on the positions, so those edges are grouped again; the
    /// result is still build's). Throws Error when mesh.triangles
    /// differs from the topology's (another count, or the first triangle that differs, named),
    /// when mesh.positions does not have the topology's vertex count, and for every other bad
    /// input that build names.
    static NormalField build(const MeshView& mesh, const Topology& topology, const Options& options = {});

    /// The shading normal at a point of a face.
    ///
    /// `face`: index into MeshView::triangles; precondition face < faceCount() (asserted in debug
    /// builds). `barycentric` = (u, v): the weights of the face's second and third vertex, the
    /// first gets 1 - u - v (Embree's RTCHit u/v, OptiX's optixGetTriangleBarycentrics, pbrt's
    /// b1/b2). Points in the closed triangle, and up to 1e-6 outside it, give a finite unit normal.
    ///
    /// Returns a unit-length object-space vector on the counter-clockwise side of the face, equal
    /// to vertexNormal(face, k) at each corner k, and continuous across every edge the field joins:
    /// one whose two faces give the same vertexNormal at both of its ends (smooth edges, short of
    /// folds: where a vertex normal would point below a face, that face's corner gets its own face
    /// normal at build time and its edges there are not joined; docs/method.md, section 2,
    /// "Folds"). The one exception is Method::BSpline and Method::Cubic where their edge terms
    /// would send the blend below the face: there it is lifted into the face plane, which agrees
    /// with neither neighbour (docs/method.md, sections 7 and 10); Phong's and PN's blends never
    /// need it.
    glm::vec3 evaluateNormal(std::uint32_t face, glm::vec2 barycentric) const noexcept {
        // The build's method, without a switch per hit. The record (records_ + face) and the
        // field's scales or normal table (through storage_) are loaded side by side: the record,
        // the slow load, is one pointer away from this object, as when they were members.
        return kernel_(records_, storage_.get(), face, barycentric);
    }

    /// evaluateNormal for many hits at once: normals[i] = evaluateNormal(hits[i].face,
    /// hits[i].barycentric), bit for bit, without a call per hit. Precondition: the spans have the
    /// same size (asserted in debug builds). Hits in any order; sorted by face is fastest.
    void evaluateNormals(std::span<const Hit> hits, std::span<glm::vec3> normals) const noexcept;

    /// The normal of evaluateNormal and its derivatives with respect to (u, v), for ray
    /// differentials, texture filtering and bump mapping (texture_derivatives.hpp turns them into
    /// derivatives with respect to texture coordinates).
    ///
    /// Same arguments and precondition as evaluateNormal. `normal` is evaluateNormal(face,
    /// barycentric) bit for bit. `dndu` is the derivative of that unit normal with respect to u
    /// holding v fixed (the first corner's weight 1 - u - v takes up the change), i.e. along the
    /// face's parametric direction p1 - p0 of p(u, v) = (1 - u - v) p0 + u p1 + v p2; `dndv` the
    /// same for v, along p2 - p0. Both are derivatives of the normalized normal, so they are
    /// tangential: dot(normal, dndu) = dot(normal, dndv) = 0 up to float rounding. They are the
    /// face's own: across an edge the field is continuous but its derivatives generally jump, and
    /// at points on an edge or corner (folds' detached corners included, which simply belong to
    /// the face's own function) they are those of this face's formula. Zero for Method::Flat.
    /// Where Method::BSpline or Method::Cubic lift a blend into the face plane (see
    /// evaluateNormal), they are the derivatives of the lifted function; on the boundary of that
    /// region (where the function has a kink) the one-sided derivative of the side the evaluation
    /// took; zero where the blend left no direction and the face normal is returned. Finite
    /// wherever the normal is. Computed in float from the same record as the normal (cost beside
    /// evaluateNormal's: docs/generated/results.md); the formulas are in docs/method.md, section 11.
    NormalDerivatives evaluateNormalDerivatives(std::uint32_t face, glm::vec2 barycentric) const noexcept;

    /// evaluateNormalDerivatives for many hits: out[i] = evaluateNormalDerivatives(hits[i].face,
    /// hits[i].barycentric), bit for bit. Precondition: the spans have the same size (asserted in
    /// debug builds).
    void evaluateNormalDerivatives(std::span<const Hit> hits, std::span<NormalDerivatives> out) const noexcept;

    /// The unit vertex normal the field interpolates at `corner` (0, 1, 2) of `face`: the face
    /// normal for Method::Flat. Always at least 1e-3 along the face's normal (for a face with a
    /// normal of its own): where the computed or supplied normal would not be, the face's own
    /// normal (docs/method.md, section 2, "Folds"). Precondition: face < faceCount(), corner < 3.
    glm::vec3 vertexNormal(std::uint32_t face, int corner) const noexcept;

    /// Where a shadow ray from a hit should start so that shading by the smooth normals does not
    /// end in the jagged "shadow terminator" of the flat triangles (Hanika, "Hacking the Shadow
    /// Terminator", Ray Tracing Gems II, 2021): the hit point moved onto the smooth surface that
    /// the field's vertex normals imply, p' = p + sum_i w_i max(0, (P_i - p).n_i) n_i, with p the
    /// point at `barycentric` and w_i its weights. `p0`, `p1`, `p2`: the face's vertex positions,
    /// in the field's object space. The offset is never below the face when the face's three vertex
    /// normals are on its counter-clockwise side (each lift is along one of them), is zero at the vertices
    /// and for Method::Flat, and grows with the curvature the normals imply (of the order of the
    /// sag of the edges). Computed in double, so it is finite for any finite vertices (clamped into
    /// float's range). Offset the origin a little further along the ray as usual.
    glm::vec3 shadowRayOrigin(std::uint32_t face, glm::vec2 barycentric, const glm::vec3& p0, const glm::vec3& p1,
                              const glm::vec3& p2) const noexcept;

    std::size_t faceCount() const noexcept;
    /// Heap bytes held by the field (its records and normal tables), excluding sizeof(*this).
    std::size_t memoryBytes() const noexcept;
    Method method() const noexcept;

    /// An empty field: faceCount() == 0, nothing may be evaluated. A copy owns its own storage;
    /// a moved-from field is empty.
    NormalField() noexcept;
    NormalField(const NormalField& other);
    NormalField(NormalField&& other) noexcept;
    NormalField& operator=(const NormalField& other);
    NormalField& operator=(NormalField&& other) noexcept;
    ~NormalField();

private:
    // Everything below is the library's own: opaque here, so that a user sees the contract only.
    using Kernel = glm::vec3 (*)(const void* records, const detail::FieldStorage* storage, std::uint32_t face,
                                 glm::vec2 barycentric) noexcept;

    explicit NormalField(std::unique_ptr<detail::FieldStorage> storage) noexcept;
    void bind() noexcept;  // sets records_ and kernel_ from storage_

    std::unique_ptr<detail::FieldStorage> storage_;
    const void* records_ = nullptr;  // the method's per-face records, inside storage_
    Kernel kernel_ = nullptr;
};

}  // namespace bsnormal
