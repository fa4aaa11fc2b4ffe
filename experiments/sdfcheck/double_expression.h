// The truth side of sdfcheck's function-surface rows (function_check.h): a scene expression
// (scenes/expression.h) evaluated in double by an interpreter of its own over the syntax tree,
// not by marcher/'s lowered code (marcher/expr_compile.h, expr_eval.h), which is what is
// checked. The tree is postfix, so one pass front to back fills one value per node from its
// operands' values.
//
// Semantics at the edge of each domain: those marcher/expr_code.h documents, computed in
// double instead of float:
// - a / b and pow(a, b) (and a ^ b) are IEEE: +-inf or NaN as they come;
// - sqrt(a) = sqrt(max(a, 0)); log(a) = log(max(a, FLT_MIN)) (the same floor as the marcher's,
//   so log(0) is about -87.3 in both); asin and acos clamp their argument to [-1, 1];
// - sin, cos, tan (= sin / cos), exp, atan, atan2(y, x) are the C library's double functions;
// - min(a, b) = b < a ? b : a and max(a, b) = a < b ? b : a (GLM's choices, so NaN handling
//   matches), clamp(v, lo, hi) = min(max(v, lo), hi) (lo > hi gives hi);
// - mod(a, b) = a - b floor(a / b); fract(a) = a - floor(a); sign is -1, 0 or 1 (0 for NaN);
//   step(edge, a) = a < edge ? 0 : 1; smoothstep(e0, e1, a) is GLSL's t t (3 - 2 t),
//   t = clamp((a - e0) / (e1 - e0), 0, 1) (NaN where a = e0 = e1); mix(a, b, t) = a + (b - a) t;
// - length(a, b[, c]) = sqrt(a a + b b [+ c c]);
// - noise(a, b, c) is marcher/noise.h's perlin() over the permutation of the scene's noise
//   seed, in float: perlin is a template over float and Dual only (the marcher's number
//   types), so the point is rounded to float and the value is float's. Its gradient by
//   differences then carries float rounding over the step (function_check.h's tolerance).
//   Where an argument is not finite or |a| >= 2^31, beyond what perlin is defined for (its
//   lattice index is an int), it is NaN.
#pragma once

#include "marcher/noise.h"
#include "scenes/expression.h"

#include <glm/glm.hpp>

#include <cstdint>

namespace sdfcheck {

// v as a float, beyond the float range +-inf (a plain conversion of a finite double beyond
// it is undefined behaviour, and the sanitizer build says so).
float to_float(double v);

class DoubleExpression {
public:
    DoubleExpression(scene::Expression e, std::uint32_t noise_seed);
    // f at the local point p; 0 for an empty expression.
    double operator()(glm::dvec3 p) const;
    const scene::Expression& expression() const { return e_; }

private:
    scene::Expression e_;
    marcher::PerlinTable noise_;
};

} // namespace sdfcheck
