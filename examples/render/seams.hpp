#pragma once
// Rejoining a mesh's split vertices: copies of one vertex at one position whose faces no longer
// share edges.

#include <bsnormal/mesh.hpp>

namespace bsn_render {

/// The mesh with its seams closed: wherever two edges have their ends at bit-identical positions,
/// they are one edge and their ends are merged (vertex normals, if any, are dropped).
///
/// Meshes split a vertex to give its faces separate normals or texture coordinates: the cone's apex
/// and rim, a UV sphere's seam, a file's seams (and, read with their normals, the vertices of an OBJ
/// file with per-face normals). Loop subdivision, which computes its own normals, would treat every
/// such seam as an open boundary. Vertices that only touch at a
/// point, sharing no edge (suzanne's two eye corners), stay apart, as the file has them; merging
/// every identical position would pinch them. Faces and their order are kept; merged vertices take
/// the lowest index among them, kept vertices stay in order.
bsnormal::Mesh rejoinSeams(const bsnormal::Mesh& mesh);

}  // namespace bsn_render
