#include "geometry.hpp"

#include "loop_subdivision.hpp"
#include "scene_mesh.hpp"

#include <glm/common.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <limits>
#include <stdexcept>

namespace bsn_render {
namespace {

/// Uniform scale and move that put the mesh's bounding box into [-1,1]^2 x [0,2], centred in x
/// and y and standing on z = 0: a mesh of unknown units, placed on the floor.
glm::mat4 fitMatrix(const bsnormal::Mesh& mesh) {
    glm::vec3 low(std::numeric_limits<float>::max()), high(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : mesh.positions) {
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    const glm::vec3 size = high - low;
    const float extent = std::max({size.x, size.y, size.z});
    if (!(extent > 0.f)) return glm::mat4(1.f);
    const glm::vec3 centre((low.x + high.x) / 2.f, (low.y + high.y) / 2.f, low.z);
    return glm::scale(glm::mat4(1.f), glm::vec3(2.f / extent)) * glm::translate(glm::mat4(1.f), -centre);
}

/// The mesh with vertices at identical positions merged. Loop subdivision smooths across shared
/// edges only, and a mesh may split a vertex to give its faces separate normals (the cone's apex,
/// an OBJ file's seams): unwelded, every such edge would be subdivided as an open boundary.
bsnormal::Mesh weldIdenticalPositions(const bsnormal::Mesh& mesh) {
    bsnormal::Mesh welded;
    std::map<std::array<float, 3>, std::uint32_t> index;
    std::vector<std::uint32_t> remap(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        const auto [it, inserted] = index.try_emplace({p.x, p.y, p.z}, static_cast<std::uint32_t>(welded.positions.size()));
        if (inserted) welded.positions.push_back(p);
        remap[i] = it->second;
    }
    welded.triangles.reserve(mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles) welded.triangles.emplace_back(remap[t[0]], remap[t[1]], remap[t[2]]);
    return welded;
}

TraceObject prepare(const SceneObject& object, const Scene& scene, const ShadingMethod& method) {
    SceneMesh source = loadSceneMesh(object.mesh);
    // Fitted on the coarse mesh, so that a subdivided mesh (Loop shrinks it a little) stays where
    // the coarse one is and the methods are compared on one placement.
    glm::mat4 toWorld = object.transform;
    if (object.fit) toWorld = toWorld * fitMatrix(source.mesh);

    TraceObject result;
    result.method = method;
    result.material = scene.materials.at(object.material);
    if (method.subdivisions > 0) {
        bsnormal::suite::Subdivided fine =
            bsnormal::suite::loopSubdivide(weldIdenticalPositions(source.mesh), method.subdivisions);
        if (fine.droppedFaces > 0)
            std::fprintf(stderr, "bsn-render: warning: object on line %d: Loop subdivision dropped %zu non-manifold faces\n",
                         object.line, fine.droppedFaces);
        result.mesh = std::move(fine.mesh);
    } else {
        result.mesh = std::move(source.mesh);
    }
    for (glm::vec3& p : result.mesh.positions) p = glm::vec3(toWorld * glm::vec4(p, 1.f));
    // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners so that
    // the field's normals still point outwards.
    if (glm::determinant(glm::mat3(toWorld)) < 0.f)
        for (glm::uvec3& t : result.mesh.triangles) std::swap(t[1], t[2]);

    bsnormal::Options options;
    options.method = method.normals;
    options.creaseAngleDegrees = object.creaseDegrees.value_or(source.creaseDegrees);
    result.field = bsnormal::NormalField::build(result.mesh.viewWithoutNormals(), options);
    return result;
}

}  // namespace

std::vector<TraceObject> prepareObjects(const Scene& scene, const ShadingMethod& runMethod) {
    std::vector<TraceObject> objects;
    objects.reserve(scene.objects.size());
    for (const SceneObject& object : scene.objects) {
        try {
            objects.push_back(prepare(object, scene, object.method.value_or(runMethod)));
            objects.back().ownMethod = object.method.has_value();
        } catch (const std::exception& e) {
            const std::string where = object.line > 0 ? "object on line " + std::to_string(object.line) : "object";
            throw std::runtime_error(where + " (" + object.mesh.name + "): " + e.what());
        }
    }
    return objects;
}

std::size_t triangleCount(const std::vector<TraceObject>& objects) {
    std::size_t n = 0;
    for (const TraceObject& o : objects)
        if (!o.ownMethod) n += o.mesh.triangles.size();
    return n;
}

}  // namespace bsn_render
