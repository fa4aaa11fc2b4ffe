// Building a BVH union's hierarchy (bvh.h), on the host at compile time.
//
// Method: binned SAH (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
// 2007) over the operands' bounding balls. A node splits its items along the axis where their
// centres spread most, at the boundary of 16 equal bins of that spread that minimises the
// surface area heuristic: sum over the two sides of area(box) x count, against count x
// area(parent) for a leaf (intersection and traversal costs taken equal). Nodes of at most
// kBvhLeafSize items, or whose items' centres coincide, are leaves; a split that would leave a
// side empty falls back to halving by position. Depth stays below kBvhStack, so the traversal's
// stack holds any path; a node that deep becomes a leaf however many items it has.
//
// O(n log n) time, O(n) memory: each level sorts its items into bins in one pass.
#pragma once

#include "marcher/bvh.h"

#include <vector>

namespace marcher {

inline constexpr int kBvhLeafSize = 4;

// Appends the hierarchy of `bounded` (each with a finite ball) to `nodes`, and the items, in
// the order its leaves hold them, to `items`. Returns the root's index in `nodes`, or -1 when
// `bounded` is empty.
int build_bvh(std::vector<BvhItem> bounded, std::vector<BvhNode>& nodes,
              std::vector<BvhItem>& items);

} // namespace marcher
