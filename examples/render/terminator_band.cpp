#include "terminator_band.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace bsn_render {

std::optional<float> raySphere(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& centre, float radius) {
    // |o + t d - c|^2 = r^2 with |d| = 1: t^2 + 2 b t + c = 0, in double (grazing rays).
    const glm::dvec3 oc = glm::dvec3(origin) - glm::dvec3(centre);
    const double b = glm::dot(oc, glm::dvec3(direction)), c = glm::dot(oc, oc) - double(radius) * double(radius);
    const double discriminant = b * b - c;
    if (c < 0.0 || discriminant < 0.0) return std::nullopt;
    const double t = -b - std::sqrt(discriminant);
    if (t < 0.0) return std::nullopt;
    return float(t);
}

std::optional<float> rayTorus(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& centre, float major,
                              float minor) {
    const glm::dvec3 o = glm::dvec3(origin) - glm::dvec3(centre), d(direction);
    auto distance = [&](double t) {
        const glm::dvec3 p = o + t * d;
        return std::hypot(std::hypot(p.x, p.y) - double(major), p.z) - double(minor);
    };
    // Start where the ray enters the torus's bounding sphere (or at the origin inside it).
    const double bound = double(major) + double(minor);
    const double b = glm::dot(o, d), c = glm::dot(o, o) - bound * bound;
    if (c > 0.0 && (b >= 0.0 || b * b - c < 0.0)) return std::nullopt;
    double t = c > 0.0 ? -b - std::sqrt(b * b - c) : 0.0;
    const double end = -b + std::sqrt(std::max(0.0, b * b - c));
    for (int step = 0; step < 4096 && t <= end; ++step) {
        const double dist = distance(t);
        if (dist < 1e-6) return float(t);
        t += dist;
    }
    return std::nullopt;
}

glm::vec3 torusNormal(const glm::vec3& p, const glm::vec3& centre, float major) {
    const glm::dvec3 q = glm::dvec3(p) - glm::dvec3(centre);
    const double radial = std::hypot(q.x, q.y);
    const glm::dvec3 ring = radial > 0.0 ? glm::dvec3(q.x, q.y, 0.0) * (double(major) / radial) : glm::dvec3(double(major), 0.0, 0.0);
    return glm::vec3(glm::normalize(q - ring));
}

BandError bandError(std::span<const glm::vec3> picture, std::span<const glm::vec3> reference,
                    std::span<const std::uint8_t> band) {
    BandError e;
    const std::size_t n = std::min({picture.size(), reference.size(), band.size()});
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!band[i]) continue;
        const glm::vec3 d = glm::abs(glm::clamp(picture[i], 0.f, 1.f) - glm::clamp(reference[i], 0.f, 1.f));
        const double error = (double(d.x) + double(d.y) + double(d.z)) / 3.0;
        sum += error;
        e.largest = std::max(e.largest, error);
        ++e.pixels;
    }
    e.mean = e.pixels ? sum / double(e.pixels) : 0.0;
    return e;
}

}  // namespace bsn_render
