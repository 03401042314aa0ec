// Builds a field through the package's target and checks one normal: the library links, its
// headers are found, glm comes along as its public dependency, and every exported entry point
// (build, evaluation, the loader, the exception type, the reflection bend) is reachable from a
// shared library too.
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
    // A normal tilted 40 degrees away from a viewer 80 degrees from the geometric normal reflects
    // below the surface, so it is bent; the threshold is then positive.
    const glm::vec3 up(0, 0, 1), tilted(0.6427876f, 0, 0.7660444f), viewer(-0.9848078f, 0, 0.1736482f);
    const bool bends = bsnormal::ensureValidReflection(tilted, up, viewer) != tilted &&
                       bsnormal::reflectionThreshold(up, viewer) > 0.f;
    return std::abs(length - 1.0f) < 1e-5f && n.z > 0.5f && sameBits && bends && bsnormal::toString(field.method()) == "Cubic"
               ? 0
               : 1;
}
