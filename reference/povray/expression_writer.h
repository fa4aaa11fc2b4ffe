// A function surface's SDF expression (scenes/expression.h) as the body of a POV-Ray 3.7
// `function(x, y, z) { .. }`, for isosurface_writer.h. Written from the syntax tree and the
// meanings that marcher/expr_code.h gives each op at the edge of its domain (nothing comes from
// marcher/, which it judges), so that POV-Ray evaluates the marcher's function up to rounding:
// the marcher computes in float (its sin and cos within about 1e-7), POV-Ray in double.
//
// Every operator node is parenthesised, numbers are written exactly (sdl_format.h's num of the
// float), and each call maps to POV-Ray's function language (its `log` is base 10, `ln`
// natural; `^` is no operator there, `mod` is C's fmod):
//
//   a ^ b, pow(a, b)      pow(a, b)                  IEEE in both: NaN for a negative base and
//                                                    a non-integer exponent, +-inf for 0 ^ -1
//   a / b                 a / b                      IEEE: +-inf or NaN for a zero divisor
//   sqrt(a)               sqrt(max(a, 0))
//   log(a)                ln(max(a, FLT_MIN))        FLT_MIN = 1.1754943508222875e-38
//   asin(a), acos(a)      asin((-max(-max(a, -1), -1)))  argument clamped to [-1, 1]
//   min(a, b)             (-max(-a, -b))             GLM's choice, NaN included (below)
//   max(a, b)             max(a, b)
//   clamp(v, lo, hi)      (-max(-max(v, lo), -hi))   min(max(v, lo), hi), so lo > hi gives hi
//   sin, cos, tan, atan, atan2(y, x), exp, floor, abs:   the same names (the marcher's tan
//                                                    is its sin / cos: the same to rounding)
//   fract(a)              ML_XFract(a)               a - floor(a)
//   mod(a, b)             ML_XMod(a, b)              a - b floor(a / b), the sign of b
//   sign(a)               ML_XSign(a)                -1, 0 or 1, and 0 for NaN
//   step(e, a)            select(a - e, 0, 1)        0 where a < e, else 1 (1 for NaN)
//   mix(a, b, t)          ML_XMix(a, b, t)           a + (b - a) t
//   smoothstep(e0, e1, a) ML_XSmoothstep(e0, e1, a)  GLSL's, NaN where a = e0 = e1
//   length(a, b[, c])     ML_XLength2/3(..)          sqrt(a a + b b [+ c c])
//
// The ML_X helpers take an operand once that the formula uses twice, so that no text is
// repeated (nested mixes would double it per level); expression_helpers() declares them, once
// before the first function that calls them.
//
// min and max with a NaN operand. GLM, and so the marcher, takes min(a, b) = b < a ? b : a and
// max(a, b) = a < b ? b : a: where a comparison fails, the first operand. POV-Ray 3.7's max
// does the same, but its min gives a <= b ? a : b, the second operand where one is NaN; and so
// min is written -max(-a, -b), which is glm::min exactly (signed zeros included). It matters
// where a NaN is masked: min(length(x, y, z) - 1, pow(x, 0.5)) is the sphere where x < 0.
//
// Refused (Unsupported, naming the node path and the column of the call): noise(x, y, z), the
// scene's Perlin noise, which POV-Ray lacks (its f_noise3d is a different noise).
#pragma once

#include "scenes/expression.h"

#include <string>
#include <string_view>

namespace reference::povray {

// The declarations of the helpers that expression_body's text calls (ML_XFract, ML_XMod,
// ML_XSign, ML_XMix, ML_XHermite, ML_XSmoothstep, ML_XLength2, ML_XLength3), one line each.
std::string_view expression_helpers();

// The expression's SDL, the body of a function of x, y and z. Throws Unsupported
// "<path>: sdf column N: ..." for noise, and for an empty expression.
std::string expression_body(const scene::Expression& e, const std::string& path);

} // namespace reference::povray
