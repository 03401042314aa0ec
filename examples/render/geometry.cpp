#include "geometry.hpp"

#include "loop_subdivision.hpp"
#include "seams.hpp"

#include <glm/common.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace bsn_render {
namespace {

/// The rotation that turns the mesh's up axis to +z. A y-up mesh (most OBJ files) turns about x
/// by 90 degrees, which takes its front, +z, to -y: towards the camera of the built-in stage.
glm::mat4 uprightMatrix(UpAxis up) {
    glm::mat4 m(1.f);
    if (up == UpAxis::Y) {  // columns: the images of x, y, z; exact, unlike glm::rotate's cos(90)
        m[1] = glm::vec4(0.f, 0.f, 1.f, 0.f);
        m[2] = glm::vec4(0.f, -1.f, 0.f, 0.f);
    }
    return m;
}

/// Uniform scale and move that put the bounding box of the mesh, turned by `upright`, into
/// [-1,1]^2 x [0,2], centred in x and y and standing on z = 0: a mesh of unknown units, placed on
/// the floor.
glm::mat4 fitMatrix(const bsnormal::Mesh& mesh, const glm::mat4& upright) {
    glm::vec3 low(std::numeric_limits<float>::max()), high(-std::numeric_limits<float>::max());
    for (const glm::vec3& position : mesh.positions) {
        const glm::vec3 p(upright * glm::vec4(position, 1.f));
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    const glm::vec3 size = high - low;
    const float extent = std::max({size.x, size.y, size.z});
    if (!(extent > 0.f)) return glm::mat4(1.f);
    const glm::vec3 centre((low.x + high.x) / 2.f, (low.y + high.y) / 2.f, low.z);
    return glm::scale(glm::mat4(1.f), glm::vec3(2.f / extent)) * glm::translate(glm::mat4(1.f), -centre);
}

TraceObject prepare(const SceneObject& object, const SceneMesh& source, const Scene& scene, const ShadingMethod& method,
                    unsigned threads) {
    // Turned upright, then fitted, then the transforms. Fitted on the coarse mesh, so that a
    // subdivided mesh (Loop shrinks it a little) stays where the coarse one is and the methods are
    // compared on one placement.
    const glm::mat4 upright = uprightMatrix(object.up);
    glm::mat4 toWorld = object.transform;
    if (object.fit) toWorld = toWorld * fitMatrix(source.mesh, upright);
    toWorld = toWorld * upright;

    TraceObject result;
    result.material = scene.materials.at(object.material);
    if (method.subdivisions > 0) {
        // Loop subdivision smooths across shared edges only: seams are closed first, or every
        // split vertex (the cone's apex and rim) would fray into an open boundary. The fine mesh
        // has no normals of its own (a file's are not subdivided): bsnormal computes them.
        bsnormal::suite::Subdivided fine = bsnormal::suite::loopSubdivide(rejoinSeams(source.mesh), method.subdivisions);
        if (fine.droppedFaces > 0)
            std::fprintf(stderr, "bsn-render: warning: %s: Loop subdivision dropped %zu non-manifold faces\n",
                         describe(object).c_str(), fine.droppedFaces);
        result.mesh = std::move(fine.mesh);
    } else {
        result.mesh = source.mesh;  // a copy: the source serves every method of the run
    }
    for (glm::vec3& p : result.mesh.positions) p = glm::vec3(toWorld * glm::vec4(p, 1.f));
    // A file's normals are normals of the object-space surface: they transform with the inverse
    // transpose (a non-uniform scale tilts them), then are normalized again by the build.
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(toWorld)));
    for (glm::vec3& n : result.mesh.normals) n = normalMatrix * n;
    // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners so that
    // the field's normals still point outwards.
    if (glm::determinant(glm::mat3(toWorld)) < 0.f)
        for (glm::uvec3& t : result.mesh.triangles) std::swap(t[1], t[2]);

    bsnormal::Options options;
    options.method = method.normals;
    options.creaseAngleDegrees = object.creaseDegrees.value_or(source.creaseDegrees);
    options.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    result.field = bsnormal::NormalField::build(result.mesh.view(), options);  // normals: the file's, or computed
    result.fieldSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace

std::vector<TraceObject> prepareObjects(const Scene& scene, const std::vector<SceneMesh>& meshes,
                                        const ShadingMethod& runMethod, unsigned threads) {
    if (meshes.size() != scene.objects.size()) throw std::logic_error("prepareObjects: one mesh per object expected");
    std::vector<TraceObject> objects;
    objects.reserve(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneObject& object = scene.objects[i];
        try {
            objects.push_back(prepare(object, meshes[i], scene, object.method.value_or(runMethod), threads));
            objects.back().ownMethod = object.method.has_value();
        } catch (const std::exception& e) {
            throw std::runtime_error(describe(object) + ": " + e.what());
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
