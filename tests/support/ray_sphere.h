// Test helper: the closed-form ray-sphere intersection, the independent truth of the marcher's
// sphere hits.
#pragma once

#include <glm/glm.hpp>

#include <cmath>

namespace test {

// First root t >= 0 of |o + t d - c| = r for unit d, in double; -1 where the ray misses.
inline double ray_sphere(glm::dvec3 o, glm::dvec3 d, glm::dvec3 c, double r) {
    const glm::dvec3 oc = o - c;
    const double b = glm::dot(oc, d), q = glm::dot(oc, oc) - r * r;
    const double disc = b * b - q;
    if (disc < 0.0) return -1.0;
    const double t = -b - std::sqrt(disc);
    return t >= 0.0 ? t : -1.0;
}

} // namespace test
