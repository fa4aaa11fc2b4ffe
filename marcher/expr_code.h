// The compiled form of a function surface's SDF expression (scenes/expression.h): postfix
// code for a small stack machine, lowered by marcher/expr_compile.h and run by
// marcher/expr_eval.h on host and device, in float or in Dual numbers (marcher/dual.h).
//
// Plain data, no pointers: the instructions of every function surface of a Program live in
// one array of it, Program::expr, a pool. Each function surface holds an ExprCode, a view
// (begin, count) into that pool, rather than an array of its own: an array per surface would
// charge every leaf of the Program the largest expression's size, while one pool costs only
// what the expressions take, however many surfaces share it.
//
// Capacities. kMaxExprCode = 256 instructions per expression: the language's examples
// (scenes/README.md) take 9 to 41 each, and the parser's depth limit (256 levels) already
// bounds a chain of operators; the pool holds as many expressions as the scene has (up to
// kMaxExprPool instructions, program.h). kMaxExprStack = 32
// entries, as the SDF program's kMaxStack: the evaluator keeps one number per entry in a
// local array (a Dual is 16 bytes, so a 512-byte stack frame a thread on the device), and 32
// is far beyond what written expressions need: a chain of left-associative operators (a sum of
// many terms) needs 2 entries however long it is, and the examples need at most 5; only
// nesting through right operands deepens the stack.
//
// Semantics at the edge of each domain (scenes/README.md leaves them to the compiler). Every
// op computes in float (no double on the device); the values below are what the evaluator and
// the constant folder both compute:
// - a / b and pow(a, b) (also written a ^ b) are IEEE: a division by zero gives +-inf or NaN,
//   pow of a negative base and a non-integer exponent NaN; the march sees those as they are;
// - sqrt(a) = sqrt(max(a, 0)); log(a) = log(max(a, FLT_MIN)), about -87.3 at and below 0;
//   asin and acos clamp their argument to [-1, 1];
// - sin, cos: noise.h's float-only noise_sin and noise_cos (CUDA's sinf has a double slow
//   path), about 1e-7 absolute error for |a| up to 10^4, one formula on CPU and GPU;
//   tan(a) = sin(a) / cos(a) from those;
// - mod(a, b) = a - b floor(a / b) (sign of b, as GLSL); fract(a) = a - floor(a); sign is
//   -1, 0 or 1 (0 for NaN); step(edge, x) = x < edge ? 0 : 1; smoothstep(e0, e1, x) is
//   GLSL's, t = clamp((x - e0) / (e1 - e0), 0, 1), t t (3 - 2 t), NaN where x = e0 = e1;
//   mix(a, b, t) = a + (b - a) t; clamp(x, lo, hi) = min(max(x, lo), hi) with GLM's min and
//   max (so lo > hi gives hi);
// - length(a, b[, c]) rounds as glm::length; noise(x, y, z) is perlin() (noise.h) with the
//   Program's table, and NaN where an argument is NaN or at least 2^31 in magnitude (perlin's
//   lattice index would not fit an int);
// - exp, log, pow, asin, acos, atan, atan2 are the platform's float functions (glibc on the
//   host, CUDA's libdevice on the device), which may differ by an ulp or so between the two.
// Dual gradients follow dual.h's conventions at kinks and domain edges (finite there): a
// clamped-away argument (sqrt, log, asin, acos outside their domain) has gradient zero.
#pragma once

#include "marcher/hd.h"

#include <cstdint>

namespace marcher {

inline constexpr int kMaxExprCode = 256;
inline constexpr int kMaxExprStack = 32;

// Operands are popped in the order they were written: for Sub, a - b with b on top.
enum class ExprOp : std::uint8_t {
    // push one value
    X,
    Y,
    Z,
    Const, // ExprInstr::value
    // unary
    Neg,
    Sqrt,
    Abs,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Exp,
    Log,
    Floor,
    Fract,
    Sign,
    // binary
    Add,
    Sub,
    Mul,
    Div,
    Pow, // a ^ b and pow(a, b)
    Min,
    Max,
    Atan2, // atan2(y, x)
    Mod,
    Step,    // step(edge, x)
    Length2, // length(a, b)
    // ternary
    Clamp,      // clamp(x, lo, hi)
    Mix,        // mix(a, b, t)
    Smoothstep, // smoothstep(e0, e1, x)
    Length3,    // length(a, b, c)
    Noise,      // noise(x, y, z)
    Count_,     // not an op: the number of ops
};

// How many operands an op pops (0 for the four that only push).
MARCH_HD constexpr int expr_arity(ExprOp op) {
    if (op <= ExprOp::Const) return 0;
    if (op <= ExprOp::Sign) return 1;
    if (op <= ExprOp::Length2) return 2;
    return 3;
}

struct ExprInstr {
    ExprOp op = ExprOp::Const;
    float value = 0.0f; // Const only
};

// One expression's code: instructions begin .. begin + count - 1 of its pool, needing
// stack_depth (<= kMaxExprStack) entries.
struct ExprCode {
    std::int32_t begin = 0;
    std::int32_t count = 0;
    std::int32_t stack_depth = 0;
};

} // namespace marcher
