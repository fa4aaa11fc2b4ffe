// CSG combinators on distances (hg_sdf's op* naming).
//
// min and max of exact SDFs are bounds (exact outside a union, not inside it); they keep
// Lipschitz constant 1, and any 1-Lipschitz function never exceeds the true distance to its
// zero set, so sphere tracing stays safe. The smooth variants use the paper's polynomial
// smooth min: h = max(k - |a - b|, 0), smin = min(a, b) - h^2 / (4k). Its gradient is a convex
// combination of the operands' gradients, so it too is 1-Lipschitz: a bound. k = 0 is the hard
// operation; smin <= min and smax >= max for every k >= 0.
#pragma once

#include "marcher/dual.h"
#include "marcher/hd.h"

namespace marcher {

// Templates over float and Dual (marcher/dual.h): for Dual, min and max carry the chosen
// operand's gradient, and the smooth min's derivative, the convex combination of the
// operands' gradients with weights (1 -+ h / k) / 2, falls out of the arithmetic.
template <Real S>
MARCH_HD inline S opUnion(S a, S b) {
    return math::min(a, b);
}
template <Real S>
MARCH_HD inline S opIntersection(S a, S b) {
    return math::max(a, b);
}
// a with b carved out.
template <Real S>
MARCH_HD inline S opDifference(S a, S b) {
    return math::max(a, -b);
}

template <Real S>
MARCH_HD inline S opSmoothUnion(S a, S b, float k) {
    if (!(k > 0.0f)) return math::min(a, b);
    const S h = math::max(k - math::abs(a - b), 0.0f);
    return math::min(a, b) - h * h * 0.25f / k;
}
template <Real S>
MARCH_HD inline S opSmoothIntersection(S a, S b, float k) {
    return -opSmoothUnion(-a, -b, k);
}
template <Real S>
MARCH_HD inline S opSmoothDifference(S a, S b, float k) {
    return opSmoothIntersection(a, -b, k);
}

} // namespace marcher
