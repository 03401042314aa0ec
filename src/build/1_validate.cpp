#include "build/1_validate.hpp"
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

void validate(const MeshView& mesh, const Options& options) {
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

    // Face indices are 32-bit, and every index must be able to name a vertex.
    if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
        fail("the mesh has " + std::to_string(mesh.triangles.size()) +
             " triangles; at most 4294967295 are supported");
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
        fail("normals has " + std::to_string(mesh.normals.size()) + " entries but positions has " +
             std::to_string(mesh.positions.size()) + " (normals must be empty or one per vertex)");

    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (!isFinite(mesh.positions[i]))
            fail("position of vertex " + std::to_string(i) + " is not finite " +
                 describe(mesh.positions[i]));

    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        const glm::vec3& n = mesh.normals[i];
        if (!isFinite(n))
            fail("supplied normal of vertex " + std::to_string(i) + " is not finite " + describe(n));
        if (hasZeroLength(n))
            fail("supplied normal of vertex " + std::to_string(i) + " has zero length");
    }

    const std::size_t vertexCount = mesh.positions.size();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k)
            if (tri[k] >= vertexCount)
                fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(tri[k]) +
                     ", but the mesh has " + std::to_string(vertexCount) + " vertices");
    }
}

}  // namespace bsnormal::detail
