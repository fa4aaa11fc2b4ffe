// The truth of the polyhedra: the distance to reference/embree's exact triangle mesh of the
// solid, through Embree's closest-point query (rtcPointQuery), the closest point of each
// candidate triangle computed in double (closest_point_on_triangle), so exact up to double
// rounding; the sign is reference::contains.
#pragma once

#include "reference/embree/solid.h"

#include <glm/glm.hpp>

#include <memory>

namespace sdfcheck {

// Closest distance to a triangle mesh (reference::Solid of kind Mesh, world vertices in double)
// through Embree's rtcPointQuery; unsigned. Thread-safe after construction.
class MeshDistance {
public:
    explicit MeshDistance(reference::Solid solid);
    double operator()(glm::dvec3 p) const;
    double brute_force(glm::dvec3 p) const;     // the same over every triangle, for tests
    double signed_distance(glm::dvec3 p) const; // negative inside (reference::contains)

private:
    struct Impl;
    std::shared_ptr<const Impl> impl_;
};

} // namespace sdfcheck
