// Builds a field through the package's target and checks one normal: the library links, its
// headers are found, glm comes along as its public dependency, and every exported entry point
// (build, evaluation, the loader, the exception type) is reachable from a shared library too.
#include <bsnormal/bsnormal.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
    const std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5f}};
    const std::vector<glm::uvec3> triangles = {{0, 1, 2}, {2, 1, 3}};
    const auto field = bsnormal::NormalField::build({positions, triangles});
    const glm::vec3 n = field.evaluateNormal(0, {0.25f, 0.25f});
    std::printf("normal %g %g %g\n", n.x, n.y, n.z);
    const float length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    try {
        const std::vector<glm::uvec3> bad = {{0, 1, 7}};
        bsnormal::NormalField::build({positions, bad});
        return 1;
    } catch (const bsnormal::Error&) {
    }
    try {
        bsnormal::loadMesh("no-such-file.obj");
        return 1;
    } catch (const bsnormal::Error&) {
    }
    std::vector<glm::vec3> batch(1);
    const bsnormal::Hit hit{0, {0.25f, 0.25f}};
    field.evaluateNormals({&hit, 1}, batch);
    const bool sameBits = batch[0] == n;
    return std::abs(length - 1.0f) < 1e-5f && n.z > 0.5f && sameBits && bsnormal::toString(field.method()) == "BSpline"
               ? 0
               : 1;
}
