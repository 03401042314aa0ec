#pragma once
// The records a NormalField keeps, per method. Only the chosen method's arrays are filled.

#include <bsnormal/normal_field.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace bsnormal {

namespace detail {

/// Per face of the BSpline method: the three corner normal indices and, per edge k (corner k to
/// corner k+1), the EdgeDetail coefficients in float.
struct BSplineFace {
    glm::uvec3 normalIndex;
    glm::vec3 mid[3];
    glm::vec3 skew[3];
};

/// Per face of the PN method: the three unit mid-edge normals n_01, n_12, n_20.
struct PNFace {
    glm::vec3 mid[3];
};

}  // namespace detail

struct NormalField::Storage {
    Method method = Method::Flat;
    std::uint32_t faceCount = 0;
    std::vector<glm::vec3> faceNormals;    ///< every method: per face, unit (hemisphere of the result)
    std::vector<glm::vec3> vertexNormals;  ///< Phong, BSpline: per fan, unit
    std::vector<glm::uvec3> corners;       ///< Phong, PN: per face, indices into vertexNormals
    std::vector<detail::BSplineFace> bspline;
    std::vector<detail::PNFace> pn;

    std::size_t memoryBytes() const;
};

}  // namespace bsnormal
