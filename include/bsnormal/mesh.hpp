#pragma once
// bsnormal::Mesh: an owning triangle mesh, and bsnormal::loadMesh, which reads one from a file.

#include <bsnormal/export.hpp>
#include <bsnormal/mesh_view.hpp>

#include <glm/vec3.hpp>

#include <filesystem>
#include <vector>

namespace bsnormal {

/// Owns the arrays a MeshView borrows. `normals` is empty or one per position.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;
    std::vector<glm::vec3> normals;

    /// A view of this mesh's arrays; valid while the mesh lives and is not resized.
    MeshView view() const { return {positions, triangles, normals}; }
    /// The same view without the normals, so that a build computes them.
    MeshView viewWithoutNormals() const { return {positions, triangles, {}}; }
};

/// How loadMesh treats the file's vertices.
struct LoadOptions {
    /// Merge vertices whose positions lie within this distance of each other (object units; 0:
    /// only identical positions). Negative, the default: every vertex the file writes is kept,
    /// so coincident but distinct vertices (a seam, the corners of an eye) stay distinct.
    /// A vertex merges into the lowest-numbered kept vertex within the distance (merges do not
    /// chain), which keeps its position. Vertices with different file normals are never merged:
    /// a mesh has one normal per vertex, and a seam with two normals is a hard edge. Must not be
    /// NaN or infinite.
    float weldDistance = -1.0f;
    /// Whether the mesh gets the file's vertex normals. false: they are read and checked like the
    /// rest of the file, then dropped before they shape anything: mesh vertex i is then the file's
    /// vertex i in every format (OBJ corner normals split no vertex), for a build that computes
    /// its normals over the file's own topology.
    bool keepNormals = true;
};

/// Reads a triangle mesh from an OBJ, PLY (ASCII or binary), OFF or STL (ASCII or binary) file,
/// chosen by the file's extension and checked against its content.
///
/// Every accepted face is the face the file wrote: polygons are split into a fan of triangles
/// from their first vertex (exact for convex polygons), nothing else is changed, and no other
/// file is opened (OBJ materials and texture coordinates are ignored). The file's vertex normals
/// are kept when it has them for every vertex. Cost is linear in the file's size.
///
/// Vertices: mesh vertex i is the file's vertex i, with these exceptions. OBJ gives normals to
/// face corners: when every corner has one (and LoadOptions::keepNormals), each distinct
/// (position, normal) pair becomes a
/// vertex, in order of first use, and positions no face uses are dropped (they have no normal);
/// when only some corners have one, the file's normals are dropped. STL has no shared vertices:
/// its corners are merged where their positions are identical. Then LoadOptions::weldDistance.
/// Zero-length normals are errors; STL facet normals are ignored.
///
/// Throws Error naming the file, the line (or byte offset) and what is wrong for anything
/// malformed: bad or non-finite numbers, indices out of range or 0 (OBJ counts from 1; negative
/// OBJ indices count back from the last vertex and are valid), faces with fewer than 3 vertices,
/// truncated lines or records, empty files, binary garbage, content that is not the format the
/// name says, or a file that cannot be read. A file without faces is an error too.
/// docs/robustness.md lists every bad input tried and the message it gets.
BSNORMAL_API Mesh loadMesh(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace bsnormal
