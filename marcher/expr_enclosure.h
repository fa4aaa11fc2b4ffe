// What an SDF expression (scenes/expression.h) can do over a box of points: an interval for
// its value, one for each component of its gradient, and an upper bound on its Lipschitz
// constant there. Interval forward-mode differentiation over the postfix nodes, front to
// back, in double with outward rounding (marcher/interval.h). Host only; the branch and bound
// over the surface's ball that certifies a Lipschitz bound is marcher/expr_lipschitz.h.
//
// The functions enclosed are these, the meanings the compiler gives them:
//   sqrt(a) = sqrt(max(a, 0)), log(a) = log(max(a, FLT_MIN)), asin and acos clamp their
//   argument to [-1, 1]; a / b and pow (a ^ b) as IEEE; mod(a, b) = a - b floor(a / b);
//   fract(a) = a - floor(a); sign -1, 0 or 1; step(e, x) = x < e ? 0 : 1; smoothstep as GLSL
//   (t = clamp((x - e0) / (e1 - e0), 0, 1), t t (3 - 2 t)); mix(a, b, t) = a + (b - a) t;
//   clamp(x, lo, hi) = min(max(x, lo), hi); length(a, b[, c]) = sqrt(a a + b b [+ c c]);
//   noise(a, b, c) = marcher/noise.h's perlin, whatever its table.
// The enclosures are of the real functions, not of their float evaluation in the marcher.
//
// Gradients at kinks. min, max, abs, clamp and length are not differentiable everywhere.
// Where a box straddles a kink, the gradient interval is the hull of the sides' gradients
// (for abs: of g and -g), which encloses Clarke's generalised gradient; by Lebourg's mean
// value theorem the largest norm in that enclosure bounds the Lipschitz constant over the
// (convex) box. Functions that jump (floor, fract, mod, sign, step, and atan2 across the
// negative x axis) have no such bound: where a box's argument interval holds a jump, the
// gradient is unbounded and the node is named as the culprit, with Trouble::Jump.
//
// Two bounds, the smaller kept. Each node carries (a) its gradient box, whose norm
// sqrt(sum_i mag(g_i)^2) bounds |grad f|, and (b) a Lipschitz bound L composed by the
// triangle inequality: L(a + b) <= L(a) + L(b), L(a b) <= |a| L(b) + |b| L(a),
// L(h(a)) <= max |h'| L(a), L(min(a, b)) <= max(L(a), L(b)), and for functions of several
// arguments the spectral norm of their Jacobian. The box norm loses where the gradient's
// direction is unknown (near the centre of length(x, y, z) every component spans [-1, 1],
// a box norm of sqrt 3), L loses on products of sums; each node keeps min(L, box norm).
//
// length. Its gradient is u^T J with u = (a, b, c) / length, a unit vector, and J the
// arguments' Jacobian. Component intervals of u come from monotonicity (a / sqrt(a^2 + R)
// rises with a and, for a of one sign, moves towards 0 as R = b^2 + c^2 grows), and are
// [-1, 1] where the box of arguments holds the origin (Clarke's gradient there is the unit
// ball). Since |u| = 1, |grad length| <= ||J||_2, whose square is bounded by the Perron root
// of the magnitudes of the Gram matrix J J^T (a Collatz-Wielandt bound; diagonal from the
// arguments' L, off-diagonal from interval dot products of their gradients), and each
// component by the norm of J's column (Cauchy-Schwarz). So length(x, y, z) has L = 1 on every
// box, the origin's included. The same expression written sqrt(x*x + y*y + z*z) does not:
// sqrt's derivative 1 / (2 sqrt s) is unbounded where s reaches 0, so a box at the origin
// gets no finite bound and the certification refuses (suggesting length).
//
// noise. Its gradient with respect to its arguments has norm <= kPerlinLipschitz
// (marcher/noise.h; the constant is the certified 3.76 rounded to float, 2.5e-9 below it, so
// kNoiseLipschitz is taken 1 ppm above). Its value: |n| <= sum_c W_c |g_c . r_c| <=
// sum_c W_c |r_c|_1 (two unit entries per gradient) = sum over the axes of
// t + s(t) (1 - 2 t), t the axis's position in the cell and s the fade; s is convex on
// [0, 1/2] with s(1/2) = 1/2, so s(t) <= t there and each term is at most 2 t (1 - t) <= 1/2,
// by symmetry on all of [0, 1]: |noise| <= 3/2 = kNoiseValueBound (noise.h's 1.036 is a grid
// search's maximum, not a bound). Over any box, then, value [-1.5, 1.5] and
// |grad| <= kNoiseLipschitz ||J||_2.
#pragma once

#include "marcher/interval.h"
#include "scenes/expression.h"

#include <array>
#include <cstdint>
#include <vector>

namespace marcher {

inline constexpr double kNoiseValueBound = 1.5;
extern const double kNoiseLipschitz;

struct Box {
    std::array<Interval, 3> axis; // x, y, z
};

enum class Trouble : std::uint8_t {
    None,
    Jump,      // the culprit's argument reaches a point where it jumps
    Unbounded, // its value or derivative has no finite bound over the box (1 / 0, sqrt at 0)
};

struct Enclosure {
    Interval value;
    std::array<Interval, 3> gradient;
    double lipschitz = 0; // over the box, Euclidean; +inf when none is known
    // Where no finite bound came out: the node that made it so (an index into the
    // expression's nodes), and why; -1 and None otherwise.
    int culprit = -1;
    Trouble trouble = Trouble::None;
    bool bounded() const;
};

// Encloses one expression over boxes, reusing its per-node storage between calls.
class ExprEncloser {
public:
    explicit ExprEncloser(const scene::Expression& e);
    // The root's enclosure over the box; a box of zero width encloses one point.
    const Enclosure& enclose(const Box& box);

private:
    const scene::Expression& expr_;
    std::vector<Enclosure> node_;
};

} // namespace marcher
