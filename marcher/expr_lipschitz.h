// A certified bound on |grad f| for a function surface's expression over its bounding ball:
// what `"lipschitz": "auto"` will give the compiler (issue 16), which divides the surface's
// value by it so that sphere tracing never steps through the surface. Host only; called by
// marcher/compile.h (once per expression and ball in a process) when it lowers the surface.
//
// Branch and bound over boxes. The first box is the ball's bounding cube; each box gets an
// upper bound on the Lipschitz constant of f over it from interval differentiation
// (marcher/expr_enclosure.h), and its centre, when inside the ball, a lower bound: the norm
// of the smallest magnitudes of the gradient enclosure at that single point, which every
// gradient there (Clarke's, at a kink) reaches, so no Lipschitz bound can lie below it. The
// box with the largest upper bound (unbounded ones first, larger before smaller) is split in
// half across its longest side; halves that miss the ball are dropped. It stops when that
// largest upper bound is within `tolerance` of the best lower bound, or when `max_boxes`
// boxes have been evaluated, or when an unbounded box is 1e-9 of the radius wide (a point
// singularity, which more boxes would only narrow down). The certified bound is the largest upper
// bound of the boxes left, which together cover the ball: for two points of the ball the segment
// between them crosses boxes each of which bounds f's slope, so it is a Lipschitz bound over the
// ball.
//
// Refusal. Where the largest upper bound is still infinite when the budget is spent, there
// is no certificate: the refusal names the node that made that box unbounded (its
// token_column, as the loader reports expression errors), why, and where. A jump (floor,
// fract, mod, sign, step, atan2's cut) is a real obstacle: an SDF that jumps has no Lipschitz
// bound. An unbounded derivative may be real (1 / x at 0) or an artefact of the intervals:
// sqrt(x*x + y*y + z*z) has gradient norm 1 but sqrt's derivative is unbounded where its
// argument's interval reaches 0, so no box around the origin gets a bound. The message then
// suggests length(x, y, z), which is bounded everywhere (expr_enclosure.h says how).
//
// Known looseness. Interval gradients forget that terms are active on different sides of a
// kink: Inigo Quilez's rounded box, length(max(q, 0)) + min(max_component(q), 0), has slope 1
// everywhere, but on a box across a face both terms' gradients may be e_x, so it certifies
// about 2 there (sound, twice the truth; the tolerance cannot be met and the budget ends it).
// Noise bounds are those of noise.h's constant, whatever the table.
//
// What is certified is the expression with exact sin and cos; the evaluator computes them by
// noise.h's polynomials, within about 1e-7 of them (marcher/expr_code.h). The marched value
// then differs from the certified function's by that much times the coefficients in front of
// them, far below the hit threshold (1e-5 in the precise preset), so no step that the bound
// allows can cross the surface by more than that difference.
#pragma once

#include "scenes/expression.h"

#include <limits>
#include <optional>
#include <string>

namespace marcher {

struct LipschitzOptions {
    // Stop once the certified bound is at most (1 + tolerance) times the sampled maximum: a
    // bound 5 % above the truth costs sphere tracing at most 5 % more steps.
    double tolerance = 0.05;
    // Boxes evaluated at most, each two passes over the nodes (box and centre). The issue's
    // displaced sphere (with length) meets the tolerance after 31000 boxes, in 0.4 s on one
    // core; the rounded box never does (above) and spends the whole budget.
    int max_boxes = 50000;
};

struct LipschitzRefusal {
    int node = -1;       // index into Expression::nodes
    int column = 0;      // that node's token_column
    std::string message; // "column N: ..."
};

struct LipschitzCertificate {
    // The true max |grad f| over the ball lies in [sampled, bound]; bound is +inf when
    // refused.
    double bound = std::numeric_limits<double>::infinity();
    double sampled = 0;
    int boxes = 0;          // evaluated
    bool converged = false; // bound <= sampled * (1 + tolerance)
    std::optional<LipschitzRefusal> refusal;
};

LipschitzCertificate certify_lipschitz(const scene::Expression& e, float ball_radius,
                                       const LipschitzOptions& options = {});

// One line for the compiler to print: the bound, the sampled maximum and the boxes, or the
// refusal's message.
std::string describe(const LipschitzCertificate& c);

} // namespace marcher
