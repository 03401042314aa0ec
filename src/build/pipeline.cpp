#include "build/pipeline.hpp"

#include "build/1_validate.hpp"
#include "build/2_topology.hpp"
#include "build/3_face_geometry.hpp"
#include "build/4_fans.hpp"
#include "build/5_vertex_normals.hpp"
#include "build/6_edge_details.hpp"
#include "build/6b_cubic_controls.hpp"
#include "build/7_face_records.hpp"

#include <numbers>
#include <vector>

namespace bsnormal::detail {

std::unique_ptr<FieldStorage> buildFieldStorage(const MeshView& caller, const Options& options) {
    validate(caller, options);
    // Joining seams, every step sees them closed: the same faces and corners, only vertices that
    // a seam split renamed to one of them (same position, same normal), so the field's records
    // are still per the caller's faces and corners.
    const bool join = options.seams == SeamJoining::SamePositions ||
                      (options.seams == SeamJoining::SameNormals && !caller.normals.empty());
    const std::vector<glm::uvec3> joined =
        join ? joinSeams(caller.positions, caller.triangles, caller.normals) : std::vector<glm::uvec3>{};
    const MeshView mesh{caller.positions, joined.empty() ? caller.triangles : std::span<const glm::uvec3>(joined),
                        caller.normals};

    auto storage = std::make_unique<FieldStorage>();
    storage->method = options.method;
    storage->faceCount = static_cast<std::uint32_t>(mesh.triangles.size());

    EdgeTopology topology = buildEdgeTopology(mesh.triangles, mesh.positions.size());
    // Degenerate faces borrow their neighbours' normals, found through the topology.
    FaceGeometry geometry = computeFaceGeometry(mesh.positions, mesh.triangles);
    assignDegenerateNormals(geometry, mesh.triangles, topology);
    if (options.method == Method::Flat) {
        buildFlatRecords(*storage, geometry);
        return storage;
    }

    const double crease = double(options.creaseAngleDegrees) * std::numbers::pi / 180.0;
    Fans fans = findFans(mesh.triangles, topology, geometry, crease);
    // The fold rule regroups the corners of folded fans by the smooth edges between them.
    computeVertexNormals(fans, mesh.positions, mesh.triangles, geometry, options.weighting, mesh.normals, topology,
                         crease);
    // Everything after works on the final fans: the topology is freed before the largest
    // temporaries. The B-spline's edge details keep what they need of it to compute each edge
    // once, not per face.
    const std::vector<std::uint32_t> firstHalfEdge =
        options.method == Method::BSpline ? firstHalfEdgeOfEdges(topology) : std::vector<std::uint32_t>{};
    if (options.method == Method::Cubic) {
        // The cubic's controls and corrections need the faces across each edge.
        const CubicControls controls = computeCubicControls(mesh.positions, mesh.triangles, fans, geometry, topology);
        topology = {};
        buildCubicRecords(*storage, fans, geometry, controls);
        return storage;
    }
    topology = {};
    switch (options.method) {
    case Method::Phong:
        buildPhongRecords(*storage, fans, geometry);
        break;
    case Method::PN:
        buildPNRecords(*storage, mesh.positions, mesh.triangles, fans, geometry);
        break;
    case Method::BSpline: {
        const std::vector<EdgeDetail> details = computeEdgeDetails(mesh.positions, mesh.triangles, fans, geometry,
                                                                   firstHalfEdge, mesh.normals.empty());
        buildBSplineRecords(*storage, fans, geometry, details);
        break;
    }
    case Method::Flat:
    case Method::Cubic:
        break;
    }
    return storage;
}

}  // namespace bsnormal::detail
