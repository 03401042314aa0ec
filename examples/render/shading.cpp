#include "shading.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace bsn_render {

glm::vec3 ambientTerm(const Material& material, const glm::vec3& ambientIntensity) {
    return ambientIntensity * (material.ambient * material.color);
}

glm::vec3 mirror(const glm::vec3& s, const glm::vec3& n) { return -s + 2.f * glm::dot(s, n) * n; }

glm::vec3 lightTerm(const Material& material, const glm::vec3& intensity, const glm::vec3& n,
                    const glm::vec3& toLight, const glm::vec3& toViewer, float distance) {
    return lightTerm(material, intensity, n, n, toLight, toViewer, distance);
}

glm::vec3 lightTerm(const Material& material, const glm::vec3& intensity, const glm::vec3& n,
                    const glm::vec3& specularNormal, const glm::vec3& toLight, const glm::vec3& toViewer, float distance) {
    const float ln = glm::dot(toLight, n);
    if (ln <= 0.f) return glm::vec3(0.f);
    const glm::vec3 kd = material.diffuse * material.color;
    const float rv = std::max(0.f, glm::dot(mirror(toLight, specularNormal), toViewer));
    // pow(0, 0) is 1: shininess 0 makes the specular term a constant Ks, as the formula says.
    const float highlight = material.specular * std::pow(rv, material.shininess);
    return intensity * (kd * ln + glm::vec3(highlight)) / distance;
}

glm::vec3 reflectionTerm(const Material& material, const glm::vec3& reflectedIntensity) {
    return material.reflect * reflectedIntensity;
}

float zebraStripe(const glm::vec3& r, int stripes) {
    const float elevation = std::asin(std::clamp(r.z, -1.f, 1.f));  // [-pi/2, pi/2]
    const float band = std::floor((elevation / 3.14159265f + 0.5f) * float(stripes));
    const int index = std::clamp(int(band), 0, stripes - 1);  // r.z = 1 falls on the last band
    return index % 2 == 0 ? 0.9f : 0.1f;
}

glm::vec3 normalColour(const glm::vec3& n) { return 0.5f * (n + 1.f); }

}  // namespace bsn_render
