#include "loop_subdivision.hpp"

// OpenMesh wants its IO header before any mesh header, or its readers and writers are not registered.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include <algorithm>
#include <vector>

namespace bsnormal::suite {

Subdivided loopSubdivide(const Mesh& coarse, int iterations) {
    using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
    TriMesh mesh;
    std::vector<TriMesh::VertexHandle> handles;
    handles.reserve(coarse.positions.size());
    for (const glm::vec3& p : coarse.positions) handles.push_back(mesh.add_vertex(TriMesh::Point(p.x, p.y, p.z)));
    Subdivided result;
    for (const glm::uvec3& t : coarse.triangles)
        if (!mesh.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) ++result.droppedFaces;
    mesh.garbage_collection();

    // LoopT's weight table covers valences below 50 unless told otherwise, and reads past its end
    // for higher ones (a UV sphere's pole): size it for this mesh. Subdivision adds only vertices
    // of valence 6 (4 on a boundary), so the coarse maximum is the maximum.
    std::size_t maxValence = 6;
    for (const auto v : mesh.vertices()) maxValence = std::max<std::size_t>(maxValence, mesh.valence(v));
    OpenMesh::Subdivider::Uniform::LoopT<TriMesh> loop;
    loop.init_weights(maxValence + 1);
    loop.attach(mesh);
    loop(static_cast<std::size_t>(iterations));
    loop.detach();

    result.mesh.positions.reserve(mesh.n_vertices());
    for (const auto v : mesh.vertices()) {
        const TriMesh::Point& p = mesh.point(v);
        result.mesh.positions.emplace_back(p[0], p[1], p[2]);
    }
    result.mesh.triangles.reserve(mesh.n_faces());
    for (const auto f : mesh.faces()) {
        glm::uvec3 t;
        int k = 0;
        for (const auto v : mesh.fv_range(f)) t[k++] = static_cast<std::uint32_t>(v.idx());
        result.mesh.triangles.push_back(t);
    }
    return result;
}

}  // namespace bsnormal::suite
