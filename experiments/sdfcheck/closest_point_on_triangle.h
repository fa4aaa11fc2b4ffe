// The closest point of a triangle, in double: the per-triangle step of MeshDistance, and the
// reference of tests/marcher/sdf_test.cpp's meshes.
#pragma once

#include <glm/glm.hpp>

namespace sdfcheck {

// Closest point of the filled triangle abc to p, in double, by Voronoi regions (Ericson,
// Real-Time Collision Detection, 5.1.5).
glm::dvec3 closest_point_on_triangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c);

} // namespace sdfcheck
