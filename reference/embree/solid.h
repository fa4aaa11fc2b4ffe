// The leaves of a scene as exact solids in world space, in double precision: polyhedra
// (box, triangular prism, pyramid) as triangle meshes, quadrics (sphere, capped and infinite
// cylinder) and the plane's half-space in closed form. All are convex, so a ray meets each in
// at most one interval. Written from the scene description alone, sharing nothing with the
// marcher's SDFs.
#pragma once

#include "reference/common/similarity.h"
#include "reference/embree/interval.h"
#include "scenes/scene_desc.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace reference {

struct Solid {
    enum class Kind { Mesh, Sphere, CappedCylinder, InfiniteCylinder, HalfSpace } kind = Kind::Mesh;
    SimilarityD xf;
    double radius = 0.0, height = 0.0; // quadrics, local
    glm::dvec3 normal{0.0};            // half-space, local
    double offset = 0.0;
    std::vector<glm::dvec3> vertices;     // mesh, world space
    std::vector<glm::ivec3> triangles;    // mesh
    std::vector<glm::dvec3> face_normals; // mesh: outward unit normal of each triangle, world

    int material = -1; // index into the scene's materials
    int surface = -1;  // top-level surface index
};

// The solid of a primitive shape (not a Csg) under a world transform.
Solid make_solid(const scene::Shape& shape, const SimilarityD& xf);

// Quadrics and half-space: the interval of the whole line o + t d (any t) inside the solid,
// with outward world normals at its ends, or none. `leaf` tags the boundaries.
std::optional<Interval> analytic_interval(const Solid& s, glm::dvec3 o, glm::dvec3 d, int leaf);

// Exact ray parameter where o + t d meets triangle `tri` of a mesh (its plane), in double.
double triangle_t(const Solid& s, int tri, glm::dvec3 o, glm::dvec3 d);

// Whether p is inside (or on) the solid.
bool contains(const Solid& s, glm::dvec3 p);

} // namespace reference
