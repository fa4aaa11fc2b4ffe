// The closest point of a filled triangle, in double: the per-triangle step of sdfcheck's
// distances to the references' exact meshes (experiments/sdfcheck/mesh_distance.h), and the
// truth of tests/marcher/sdf_test.cpp's polyhedra. Header-only, so that the marcher's tests
// take it without linking a layer above the marcher.
#pragma once

#include <glm/glm.hpp>

namespace reference {

// Closest point of the filled triangle abc to p, by Voronoi regions (Ericson, Real-Time
// Collision Detection, 5.1.5).
inline glm::dvec3 closest_point_on_triangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b,
                                            glm::dvec3 c) {
    using glm::dvec3;
    const dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a; // vertex region a
    const dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b; // vertex region b
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab; // edge ab
    const dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c; // vertex region c
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac; // edge ac
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) // edge bc
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = 1.0 / (va + vb + vc); // face interior
    return a + ab * (vb * denom) + ac * (vc * denom);
}

} // namespace reference
