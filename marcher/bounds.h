// Bounding spheres of scene nodes, for the Bound instruction (program.h).
//
// A node's ball B = (c, r) must satisfy: wherever the node's compiled distance is <= delta for
// some delta >= 0, the point lies within r + delta of c. Exact primitives satisfy it with any
// ball that contains the solid. So do the displaced spheres (far from their shell they return
// the distance to a ball of radius radius + reach) and the Mandelbulb (outside the ball of
// radius r_set + 1/2 it returns the distance to the set's ball), and function surfaces (outside
// their declared ball, at least the distance to it: eval.h's Op::Function). Hard CSG keeps it: a
// union's value is <= delta only where a child's is, an intersection's or difference's only where
// the first child's is. A smooth union of n children (a fold of n - 1 blends) lies at most (n - 1)
// k/4 below their min, so their balls grow by that; smooth intersection and difference lie above
// their hard versions.
#pragma once

#include "marcher/node_transform.h"
#include "marcher/ray_clip.h"

#include <optional>

namespace marcher {

struct Ball {
    glm::vec3 c{0.0f};
    float r = 0.0f;
};

// The smallest ball containing both.
Ball enclose(const Ball& a, const Ball& b);

// The node's ball in world space (parent: the frame above the node), or none where the node
// is unbounded (a plane or an infinite cylinder that no intersection or difference confines).
std::optional<Ball> bounding_ball(const scene::Node& n, const Xf& parent);

// The ray-clipping regions of the scene's surfaces (ray_clip.h). Leaves it empty (no
// clipping) where the program would exceed kMaxRegions or kMaxRegionStack.
void build_regions(const scene::Scene& scene, RayRegions& out);

// Relative cost of evaluating the node once, in units of a sphere leaf (a Bound costs about
// one). Subtrees cheaper than kBoundWorthCost are not worth guarding.
int cost(const scene::Node& n);
inline constexpr int kBoundWorthCost = 3;

} // namespace marcher
