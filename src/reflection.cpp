// ensureValidReflection: the closed form of docs/method.md, section 12. In the plane of the
// shading normal n and the geometric normal ng, n' = cos(a) ng + sin(a) x reflects the view wo to
// a direction whose height over the surface is r . ng = wz cos(2a) + wx sin(2a) = A cos(2a - phi)
// (wz = wo . ng, wx = wo . x, A = |(wx, wz)|, phi = atan2(wx, wz)), so the largest a with
// r . ng >= t is (phi + acos(t / A)) / 2: no quartic to solve and no iteration.
#include <bsnormal/reflection.hpp>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>

namespace bsnormal {
namespace {

// Length of a vector whose length can be used to normalize it: finite and positive; else 0.
double usableLength(const glm::dvec3& v) noexcept {
    const double length = glm::length(v);
    return std::isfinite(length) && length > 0.0 ? length : 0.0;
}

}  // namespace

float reflectionThreshold(const glm::vec3& geometricNormal, const glm::vec3& toViewer) noexcept {
    return std::min(kReflectionMargin, 0.9f * glm::dot(geometricNormal, toViewer));
}

glm::vec3 ensureValidReflection(const glm::vec3& shadingNormal, const glm::vec3& geometricNormal,
                                const glm::vec3& toViewer) noexcept {
    // Double inside: the test r . ng >= t and the angles are well conditioned in double for any
    // float input, so the unchanged case and the bent case meet continuously at r . ng = t.
    glm::dvec3 n(shadingNormal), g(geometricNormal), w(toViewer);
    const double ln = usableLength(n), lg = usableLength(g), lw = usableLength(w);
    if (ln == 0.0) return lg == 0.0 ? glm::vec3(0.f, 0.f, 1.f) : glm::vec3(g / lg);
    if (lg == 0.0 || lw == 0.0) return shadingNormal;
    n /= ln, g /= lg, w /= lw;

    const double wz = glm::dot(w, g);
    if (!(wz > 0.0)) return shadingNormal;  // seen from below: no normal reflects above
    const double t = std::min(double(kReflectionMargin), 0.9 * wz);
    const double nz = glm::dot(n, g);
    if (2.0 * glm::dot(n, w) * nz - wz >= t) return shadingNormal;

    // n = +-ng reflects wo to height wz > t, so a normal that needs bending has a tangential part;
    // rounding could still leave it zero, and ng is then the answer (height wz).
    const glm::dvec3 tangential = n - nz * g;
    const double lt = usableLength(tangential);
    if (lt == 0.0) return glm::vec3(g);
    const glm::dvec3 x = tangential / lt;
    const double wx = glm::dot(w, x);
    const double amplitude = std::sqrt(wx * wx + wz * wz);  // >= wz, so t / amplitude <= 0.9
    const double phi = std::atan2(wx, wz);
    // |phi| <= acos(t / A) because wz / A >= t / A, so a >= 0; and a is below n's own angle
    // because n's reflection is too low. The clamp only guards rounding at the two ends.
    const double nAngle = std::atan2(lt, nz);
    const double a = std::clamp(0.5 * (phi + std::acos(std::clamp(t / amplitude, -1.0, 1.0))), 0.0, nAngle);
    return glm::vec3(glm::normalize(std::cos(a) * g + std::sin(a) * x));
}

}  // namespace bsnormal
