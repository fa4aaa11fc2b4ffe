// The truth of surfaces without a closed form (smooth CSG, displaced surfaces): the distance
// to the zero set of the function itself, found numerically. Every point it returns lies on the
// zero set, so it can only over-state the distance; run_all measures its accuracy on the hard
// operations, whose exact truth is known (csg_distance.h).
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace sdfcheck {

// Signed distance from p to the zero set of f (sign of f(p)), for surfaces without a closed
// form. Construction puts seeds on the zero set: f on a grid of spacing h over [lo, hi], each
// grid edge with a sign change bisected, bucketed in a uniform grid. A query:
// 1. takes the seeds within 2h of the nearest one (2h > the seeds' covering radius) and keeps
//    the discrete local minima of the distance among them (one per basin);
// 2. runs a compass search over ray directions from p from each: a direction improves when the
//    point at the current best distance lies across the zero set, and regula falsi on that ray
//    gives a nearer zero;
// 3. looks for a feature thinner than h beside the best basin (a dip of f on the sphere of the
//    best distance, descended until it gets across);
// 4. where the distance is not smooth at the result (a crease, an occlusion boundary: polling
//    stalls in the V-shaped valley), polishes it by nested golden-section searches over a
//    window of directions, zooming to ~1e-8 rad.
// Every distance returned is that of an actual zero of f (float evaluation), so it is never
// below the true distance by more than the float rounding of the points (~1e-7); a missed
// basin or a stall would leave it above. Against box_sphere_csg_distance on hard CSG it agrees
// to ~1e-7 (tests/experiments/sdfcheck_test.cpp; run_all's self-check).
class ZeroSetDistance {
public:
    ZeroSetDistance(std::function<float(glm::vec3)> f, glm::dvec3 lo, glm::dvec3 hi, double h);
    double operator()(glm::dvec3 p) const;
    std::size_t seed_count() const { return seeds_.size(); }

private:
    std::function<float(glm::vec3)> f_;
    double h_, cell_;
    glm::dvec3 lo_;
    glm::ivec3 dims_;
    std::vector<glm::dvec3> seeds_;     // sorted by cell
    std::vector<std::uint32_t> starts_; // seeds of cell i: [starts_[i], starts_[i + 1])
};

} // namespace sdfcheck
