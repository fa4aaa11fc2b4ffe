// The truth of hard CSG: the exact distance to the boundary of a box and a sphere combined by
// union, intersection or difference. No tessellation, so no tessellation error: exact up to
// double rounding.
#pragma once

#include <glm/glm.hpp>

namespace sdfcheck {

enum class CsgOp { Union, Intersection, Difference }; // Difference: box minus sphere

// Exact signed distance to the boundary of (axis-aligned box of half extents b, centred at the
// origin) op (sphere of centre c, radius r). The boundary is stratified into 2D patches (the
// kept parts of the six faces and of the sphere), curves (kept parts of the 12 edges, the arcs
// where the sphere cuts the face planes) and points (corners, edge-sphere intersections). The
// closest boundary point is a critical point of the distance on its stratum: the foot point on
// a face plane or the radial point of the sphere; the clamped foot on an edge line; the nearest
// point of a cut circle; or a vertex. All of them are enumerated, those not on the result's
// boundary discarded by exact inside tests, and the nearest kept. Generic configurations only
// (no tangencies).
double box_sphere_csg_distance(glm::dvec3 p, glm::dvec3 b, glm::dvec3 c, double r, CsgOp op);

} // namespace sdfcheck
