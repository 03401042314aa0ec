#include "build/5_vertex_normals.hpp"

#include <glm/geometric.hpp>

#include <cmath>

namespace bsnormal::detail {
namespace {

double cornerAngle(std::span<const glm::vec3> positions, const glm::uvec3& tri, int k) {
    const glm::dvec3 p(positions[tri[k]]);
    const glm::dvec3 a = glm::dvec3(positions[tri[(k + 1) % 3]]) - p;
    const glm::dvec3 b = glm::dvec3(positions[tri[(k + 2) % 3]]) - p;
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

}  // namespace

void computeVertexNormals(Fans& fans, std::span<const glm::vec3> positions,
                          std::span<const glm::uvec3> triangles, const FaceGeometry& geometry,
                          VertexWeighting weighting, std::span<const glm::vec3> supplied) {
    if (!supplied.empty()) {
        fans.normal.resize(fans.count());
        for (std::size_t fan = 0; fan < fans.count(); ++fan)
            fans.normal[fan] = glm::normalize(glm::dvec3(supplied[fans.vertexOfFan[fan]]));
        return;
    }

    std::vector<glm::dvec3> sum(fans.count(), glm::dvec3(0.0));
    std::vector<double> weightSum(fans.count(), 0.0);
    for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c) {
        const std::uint32_t f = c / 3;
        if (geometry.degenerate(f)) continue;
        double w = 1.0;
        if (weighting == VertexWeighting::Area) w = geometry.area[f];
        else if (weighting == VertexWeighting::Angle) w = cornerAngle(positions, triangles[f], c % 3);
        sum[fans.fanOfCorner[c]] += w * geometry.normal[f];
        weightSum[fans.fanOfCorner[c]] += w;
    }

    fans.normal.resize(fans.count());
    std::vector<bool> cancelled(fans.count(), false);
    for (std::size_t fan = 0; fan < fans.count(); ++fan) {
        const double length = glm::length(sum[fan]);
        cancelled[fan] = !(length > 1e-6 * weightSum[fan]) || weightSum[fan] == 0.0;
        if (!cancelled[fan]) fans.normal[fan] = sum[fan] / length;
    }

    // Split cancelled fans. The first corner keeps the fan's number, later ones get new fans.
    std::vector<bool> reused(fans.count(), false);
    for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c) {
        const std::uint32_t fan = fans.fanOfCorner[c];
        if (!cancelled[fan]) continue;
        const glm::dvec3& faceNormal = geometry.normal[c / 3];
        if (!reused[fan]) {
            reused[fan] = true;
            fans.normal[fan] = faceNormal;
        } else {
            fans.fanOfCorner[c] = static_cast<std::uint32_t>(fans.vertexOfFan.size());
            fans.vertexOfFan.push_back(fans.vertexOfFan[fan]);
            fans.normal.push_back(faceNormal);
        }
    }
}

}  // namespace bsnormal::detail
