#include "build/pipeline.hpp"

#include "build/1b_locality.hpp"
#include "build/1_validate.hpp"
#include "build/2_topology.hpp"
#include "build/3_face_geometry.hpp"
#include "build/4_fans.hpp"
#include "build/5_vertex_normals.hpp"
#include "build/6_edge_details.hpp"
#include "build/6b_cubic_controls.hpp"
#include "build/7_face_records.hpp"
#include "common/parallel.hpp"

#include <numbers>
#include <span>
#include <vector>

namespace bsnormal::detail {

std::size_t PreparedTopology::memoryBytes() const {
    return triangles.capacity() * sizeof(glm::uvec3) +
           (edges.edgeOfHalfEdge.capacity() + edges.first.capacity() + edges.halfEdges.capacity() +
            firstHalfEdge.capacity() + joinableFans.fanOfCorner.capacity() + joinableFans.vertexOfFan.capacity() +
            (joinableFans.byFan ? joinableFans.byFan->corners.capacity() + joinableFans.byFan->start.capacity() : 0)) *
               sizeof(std::uint32_t);
}

PreparedTopology prepareTopology(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads) {
    validateTriangles(triangles, vertexCount, threads);
    PreparedTopology prepared;
    prepared.triangles.assign(triangles.begin(), triangles.end());
    prepared.vertexCount = vertexCount;
    prepared.edges = buildEdgeTopology(triangles, vertexCount, threads);
    prepared.firstHalfEdge = firstHalfEdgeOfEdges(prepared.edges, threads);
    prepared.joinableFans = findJoinableFans(triangles, prepared.edges, threads);
    return prepared;
}

namespace {

// The build of a validated mesh: `order`, where the mesh is step 1b's renumbered copy (its mesh is
// freed once the cubic's controls are computed, before the records' arrays).
std::unique_ptr<FieldStorage> buildValidated(const MeshView& caller, const Options& options,
                                             const PreparedTopology* given, LocalityOrder* order) {
    const unsigned threads = resolveThreads(options.threads);
    // Joining seams, every step sees them closed: the same faces and corners, only vertices that
    // a seam split renamed to one of them (same position, same normal), so the field's records
    // are still per the caller's faces and corners.
    const bool join = options.seams == SeamJoining::SamePositions ||
                      (options.seams == SeamJoining::SameNormals && !caller.normals.empty());
    const Buffer<glm::uvec3> joined =
        join ? joinSeams(caller.positions, caller.triangles, caller.normals) : Buffer<glm::uvec3>{};
    const MeshView mesh{caller.positions, joined.empty() ? caller.triangles : std::span<const glm::uvec3>(joined),
                        caller.normals};
    // A prepared topology is the caller's triangles'. Where joining renamed vertices (joinSeams
    // returns triangles only then), the edges are others, found from the positions: they are built
    // here (the refit is no faster then, and its field still the fresh build's).
    const PreparedTopology* prepared = joined.empty() ? given : nullptr;

    auto storage = std::make_unique<FieldStorage>();
    storage->method = options.method;
    storage->faceCount = static_cast<std::uint32_t>(mesh.triangles.size());

    // Step 4 reads each edge's half-edges, not each half-edge's edge: Flat, Phong and PN (whose
    // fold rule builds the topology again if it needs it) read that table only to find the
    // neighbours of degenerate faces, so they build it only for a mesh that has one, and free it
    // before step 4's peak.
    const bool topologyAfter = options.method == Method::BSpline || options.method == Method::Cubic;
    FaceGeometry geometry = computeFaceGeometry(mesh.positions, mesh.triangles, threads);
    const bool anyDegenerate =
        findFirst(threads, geometry.area.size(), [&](std::size_t f) { return geometry.degenerate(f); }) <
        geometry.area.size();
    EdgeTopology built;  // step 2's, when no prepared one is given
    // Flat reads no more of it: without a degenerate face it builds none.
    if (!prepared && (options.method != Method::Flat || anyDegenerate))
        built = buildEdgeTopology(mesh.triangles, mesh.positions.size(), threads, topologyAfter || anyDegenerate);
    const EdgeTopology& topology = prepared ? prepared->edges : built;
    // Degenerate faces borrow their neighbours' normals, found through the topology.
    if (anyDegenerate) assignDegenerateNormals(geometry, mesh.triangles, topology, threads);
    if (options.method == Method::Flat) {
        buildFlatRecords(*storage, geometry, threads);
        return storage;
    }
    if (!prepared && !topologyAfter) Buffer<std::uint32_t>().swap(built.edgeOfHalfEdge);
    const double crease = double(options.creaseAngleDegrees) * std::numbers::pi / 180.0;
    // A refit's topology holds the fans across every joinable edge: they are the fans wherever
    // every such edge is smooth.
    Fans fans = findFans(mesh.triangles, topology, geometry, crease, threads, prepared ? &prepared->joinableFans : nullptr);
    // The fold rule regroups the corners of folded fans by the smooth edges between them. Phong
    // and PN read nothing more of the topology: a built one is freed here, before the vertex
    // normals, and built again only for a mesh with a fold.
    if (!prepared && !topologyAfter) built = {};
    computeVertexNormals(fans, mesh.positions, mesh.triangles, geometry, options.weighting, mesh.normals,
                         prepared || topologyAfter ? &topology : nullptr, crease, threads,
                         options.method == Method::BSpline);
    if (options.method != Method::BSpline) fans.byFan.reset();  // only the B-spline's step 6 reads them
    // Everything after works on the final fans: the topology is freed before the largest
    // temporaries. The B-spline's edge details keep what they need of it to compute each edge
    // once, not per face.
    Buffer<std::uint32_t> firstBuilt;
    if (options.method == Method::BSpline && !prepared) firstBuilt = firstHalfEdgeOfEdges(topology, threads);
    const std::span<const std::uint32_t> firstHalfEdge = prepared ? prepared->firstHalfEdge : firstBuilt;
    if (options.method == Method::Cubic) {
        // The cubic's controls and corrections need the faces across each joined and cut edge, and nothing
        // else of the topology: it is freed before their arrays; the faces' areas and the fans'
        // vertices (6b's last) before the records'.
        CubicEdges edges = findCubicEdges(mesh.triangles, fans, geometry, topology, crease, threads);
        built = {};
        const CubicControls controls =
            computeCubicControls(mesh.positions, mesh.triangles, fans, geometry, std::move(edges), threads);
        Buffer<double>().swap(geometry.area);
        Buffer<std::uint32_t>().swap(fans.vertexOfFan);
        if (order) order->releaseMesh();  // the records read neither positions nor triangles
        buildCubicRecords(*storage, fans, geometry, controls, threads);
        return storage;
    }
    built = {};
    // Phong's and PN's records read the face normals alone: the areas (and with them
    // geometry.degenerate) are freed before the records' arrays.
    if (options.method == Method::Phong || options.method == Method::PN) Buffer<double>().swap(geometry.area);
    switch (options.method) {
    case Method::Phong:
        if (order) order->releaseMesh();  // its records read the fans and face normals alone
        buildPhongRecords(*storage, fans, geometry, threads,
                          order ? std::span<const std::uint32_t>(order->callerFace) : std::span<const std::uint32_t>{});
        break;
    case Method::PN:
        buildPNRecords(*storage, mesh.positions, mesh.triangles, fans, geometry, threads);
        break;
    case Method::BSpline: {
        const Buffer<EdgeDetail> details = computeEdgeDetails(mesh.positions, mesh.triangles, fans, geometry,
                                                                   firstHalfEdge, mesh.normals.empty(), threads,
                                                                   std::move(fans.byFan));  // freed once read
        buildBSplineRecords(*storage, fans, geometry, details, threads);
        break;
    }
    case Method::Flat:
    case Method::Cubic:
        break;
    }
    return storage;
}

}  // namespace

std::unique_ptr<FieldStorage> buildFieldStorage(const MeshView& caller, const Options& options,
                                                const PreparedTopology* given) {
    validate(caller, options, given == nullptr);
    // Step 1b: the cubic and Phong on an incoherent mesh build on a renumbered copy. Its edges are
    // others than a prepared topology's: they are built from the copy (such a refit is no faster
    // than a fresh build, and its field still the fresh build's, which reorders the same way).
    const unsigned threads = resolveThreads(options.threads);
    if ((options.method == Method::Cubic || options.method == Method::Phong) && wantsLocalityOrder(caller.triangles, threads)) {
        LocalityOrder order = localityOrder(caller, threads);
        std::unique_ptr<FieldStorage> storage = buildValidated(order.view(), options, nullptr, &order);
        order.releaseMesh();
        restoreCallerOrder(*storage, order.callerFace, threads);
        return storage;
    }
    return buildValidated(caller, options, given, nullptr);
}

}  // namespace bsnormal::detail
