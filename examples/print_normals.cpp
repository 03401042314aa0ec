// Prints the shading normals that each method gives at a few points of the seed paper's Torus
// (48 x 12), beside the exact normal of the torus there.
//
//   bsn-print-normals [hits]
#include <bsnormal/bsnormal.hpp>

#include "names.hpp"
#include "surfaces.hpp"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

int main(int argc, char** argv) {
    const int hits = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    const bsnormal::suite::Surface torus = bsnormal::suite::torus(48, 12);
    const bsnormal::MeshView mesh = torus.mesh.viewWithoutNormals();

    const bsnormal::Method methods[] = {bsnormal::Method::Flat, bsnormal::Method::Phong, bsnormal::Method::BSpline};
    bsnormal::NormalField fields[3];
    for (int m = 0; m < 3; ++m) fields[m] = bsnormal::NormalField::build(mesh, {methods[m]});

    std::printf("%s: %zu triangles; angle to the exact normal in degrees\n", torus.name.c_str(), mesh.triangles.size());
    for (int i = 0; i < hits; ++i) {
        const auto face = static_cast<std::uint32_t>((i * 7919u) % mesh.triangles.size());
        const glm::vec2 uv(0.2f + 0.1f * float(i % 3), 0.3f);
        const glm::uvec3 t = mesh.triangles[face];
        const glm::dvec3 p = (1.0 - uv.x - uv.y) * glm::dvec3(mesh.positions[t[0]]) +
                             double(uv.x) * glm::dvec3(mesh.positions[t[1]]) + double(uv.y) * glm::dvec3(mesh.positions[t[2]]);
        const glm::dvec3 exact = torus.trueNormal(p);
        std::printf("face %4u  u=%.2f v=%.2f  exact (%+.5f %+.5f %+.5f)\n", face, uv.x, uv.y, exact.x, exact.y, exact.z);
        for (int m = 0; m < 3; ++m) {
            const glm::vec3 n = fields[m].evaluateNormal(face, uv);
            const double angle = std::acos(std::clamp(glm::dot(glm::dvec3(n), exact), -1.0, 1.0)) * 180.0 / std::numbers::pi;
            std::printf("  %-8s (%+.5f %+.5f %+.5f)  %.4f\n", bsnormal::suite::lowerName(methods[m]).c_str(), n.x, n.y, n.z, angle);
        }
    }
    for (int m = 0; m < 3; ++m)
        std::printf("%-8s memoryBytes %zu (%.1f per face)\n", bsnormal::suite::lowerName(methods[m]).c_str(), fields[m].memoryBytes(),
                    double(fields[m].memoryBytes()) / double(fields[m].faceCount()));
}
