#pragma once
// Small vector tests shared by the build and the loader.

#include <glm/vec3.hpp>

namespace bsnormal::detail {

/// Whether a normal has no direction: its squared length, in double so that a float normal as
/// short as 1e-30 still has one, is zero. build rejects such supplied normals, and loadMesh such
/// file normals (the mesh could not be built with them).
inline bool hasZeroLength(const glm::vec3& n) {
    const double x = n.x, y = n.y, z = n.z;
    return x * x + y * y + z * z == 0.0;
}

}  // namespace bsnormal::detail
