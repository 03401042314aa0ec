#include "build/1_validate.hpp"
#include "common/parallel.hpp"
#include "common/vectors.hpp"

#include <bsnormal/error.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

namespace bsnormal::detail {
namespace {

bool isFinite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string describe(const glm::vec3& v) {
    std::ostringstream s;
    s << '(' << v.x << ", " << v.y << ", " << v.z << ')';
    return s.str();
}

[[noreturn]] void fail(const std::string& what) { throw Error("bsnormal: " + what); }

}  // namespace

void validateTriangleCount(std::size_t count) {
    // Face indices are 32-bit.
    if (count > std::numeric_limits<std::uint32_t>::max())
        fail("the mesh has " + std::to_string(count) + " triangles; at most 4294967295 are supported");
}

void validateTriangles(std::span<const glm::uvec3> triangles, std::size_t vertexCount, unsigned threads) {
    validateTriangleCount(triangles.size());
    const std::size_t t = findFirst(threads, triangles.size(), [&](std::size_t i) {
        const glm::uvec3& tri = triangles[i];
        return tri[0] >= vertexCount || tri[1] >= vertexCount || tri[2] >= vertexCount;
    });
    if (t == triangles.size()) return;
    for (int k = 0; k < 3; ++k)
        if (triangles[t][k] >= vertexCount)
            fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(triangles[t][k]) +
                 ", but the mesh has " + std::to_string(vertexCount) + " vertices");
}

void validate(const MeshView& mesh, const Options& options, bool checkTriangles) {
    if (options.method != Method::Flat && options.method != Method::Phong &&
        options.method != Method::BSpline && options.method != Method::PN && options.method != Method::Cubic)
        fail("Options::method has no valid value (" +
             std::to_string(static_cast<int>(options.method)) + ")");
    if (options.weighting != VertexWeighting::Uniform && options.weighting != VertexWeighting::Area &&
        options.weighting != VertexWeighting::Angle)
        fail("Options::weighting has no valid value (" +
             std::to_string(static_cast<int>(options.weighting)) + ")");
    if (options.seams != SeamJoining::None && options.seams != SeamJoining::SameNormals &&
        options.seams != SeamJoining::SamePositions)
        fail("Options::seams has no valid value (" + std::to_string(static_cast<int>(options.seams)) + ")");
    // Written so that NaN fails too.
    if (!(options.creaseAngleDegrees >= 0.0f && options.creaseAngleDegrees <= 180.0f))
        fail("Options::creaseAngleDegrees must be in [0, 180], got " +
             std::to_string(options.creaseAngleDegrees));

    // Before any triangle is read: every index must be able to name a vertex.
    validateTriangleCount(mesh.triangles.size());
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        fail("normals has " + std::to_string(mesh.normals.size()) + " entries but positions has " +
             std::to_string(mesh.positions.size()) + " (normals must be empty or one per vertex)");

    // The scans run in parallel but report the lowest culprit, as one thread would.
    const unsigned threads = resolveThreads(options.threads);
    const std::span<const glm::vec3> positions = mesh.positions, normals = mesh.normals;
    if (const std::size_t i = findFirst(threads, positions.size(), [&](std::size_t v) { return !isFinite(positions[v]); });
        i < positions.size())
        fail("position of vertex " + std::to_string(i) + " is not finite " + describe(positions[i]));

    if (const std::size_t i = findFirst(threads, normals.size(),
                                        [&](std::size_t v) { return !isFinite(normals[v]) || hasZeroLength(normals[v]); });
        i < normals.size()) {
        const glm::vec3& n = normals[i];
        if (!isFinite(n)) fail("supplied normal of vertex " + std::to_string(i) + " is not finite " + describe(n));
        fail("supplied normal of vertex " + std::to_string(i) + " has zero length");
    }
    if (checkTriangles) validateTriangles(mesh.triangles, mesh.positions.size(), threads);
}

}  // namespace bsnormal::detail
