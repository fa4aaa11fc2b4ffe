// Running an expression's postfix code (marcher/expr_code.h) at a local point: one `switch`
// per instruction over a fixed stack, host and device, generic over the number type as the
// SDFs are. float gives the value; Dual (with the point seeded by dual_variable) gives the
// value, bit for bit the float one, and its exact gradient by the chain rule.
//
// expr_apply is the meaning of one op and the one place it is written: the evaluator calls it
// for every instruction, and the constant folder (expr_compile.cpp) calls its float
// instantiation on constant operands, so folded and unfolded code give the same bits.
//
// The evaluator trusts its code: the stack depth and the operand counts are the compiler's to
// check (expr_compile.h), as the SDF interpreter trusts Program::stack_depth.
#pragma once

#include "marcher/dual.h"
#include "marcher/expr_code.h"
#include "marcher/hd.h"
#include "marcher/noise.h"

#include <cfloat>
#include <cmath>

namespace marcher {

// op applied to its operands (the first arity of a, b, c; the others are ignored).
template <Real S>
MARCH_HD inline S expr_apply(ExprOp op, S a, S b, S c, const PerlinTable& noise) {
    switch (op) {
    case ExprOp::Neg:
        return -a;
    case ExprOp::Sqrt:
        return math::sqrt(math::max(a, 0.0f));
    case ExprOp::Abs:
        return math::abs(a);
    case ExprOp::Sin:
        return noise_sin(a);
    case ExprOp::Cos:
        return noise_cos(a);
    case ExprOp::Tan:
        return noise_sin(a) / noise_cos(a);
    case ExprOp::Asin:
        return math::asin(math::clamp(a, -1.0f, 1.0f));
    case ExprOp::Acos:
        return math::acos(math::clamp(a, -1.0f, 1.0f));
    case ExprOp::Atan:
        return math::atan(a);
    case ExprOp::Exp:
        return math::exp(a);
    case ExprOp::Log:
        return math::log(math::max(a, FLT_MIN));
    case ExprOp::Floor:
        return math::floor(a);
    case ExprOp::Fract:
        return math::fract(a);
    case ExprOp::Sign:
        return math::sign(a);
    case ExprOp::Add:
        return a + b;
    case ExprOp::Sub:
        return a - b;
    case ExprOp::Mul:
        return a * b;
    case ExprOp::Div:
        return a / b;
    case ExprOp::Pow:
        return math::pow(a, b);
    case ExprOp::Min:
        return math::min(a, b);
    case ExprOp::Max:
        return math::max(a, b);
    case ExprOp::Atan2:
        return math::atan2(a, b);
    case ExprOp::Mod:
        return math::mod(a, b);
    case ExprOp::Step:
        return math::step(a, b);
    case ExprOp::Length2:
        return math::length(vec2_of<S>(a, b));
    case ExprOp::Clamp:
        return math::clamp(a, b, c);
    case ExprOp::Mix:
        return math::mix(a, b, c);
    case ExprOp::Smoothstep:
        return math::smoothstep(a, b, c);
    case ExprOp::Length3:
        return math::length(vec3_of<S>(a, b, c));
    case ExprOp::Noise: {
        // perlin() converts the lattice cell to int, defined for |p| < 2^31 only: NaN beyond
        // (and for NaN), as the march takes any NaN, rather than undefined behaviour.
        const glm::vec3 v = glm::abs(glm::vec3(math::value(a), math::value(b), math::value(c)));
        constexpr float kLimit = 2147483648.0f; // 2^31
        if (!(v.x < kLimit && v.y < kLimit && v.z < kLimit)) return S(NAN);
        return perlin(noise, vec3_of<S>(a, b, c));
    }
    default: // the leaves, which expr_eval pushes itself
        return a;
    }
}

// The value of `code` (instructions of `pool`) at the local point p; 0 for empty code.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> expr_eval(const ExprInstr* pool, ExprCode code,
                                        const PerlinTable& noise, V3 p) {
    using S = scalar_of<V3>;
    S stack[kMaxExprStack];
    int sp = 0;
    for (int i = code.begin; i < code.begin + code.count; ++i) {
        const ExprInstr in = pool[i];
        switch (in.op) {
        case ExprOp::X:
            stack[sp++] = p.x;
            break;
        case ExprOp::Y:
            stack[sp++] = p.y;
            break;
        case ExprOp::Z:
            stack[sp++] = p.z;
            break;
        case ExprOp::Const:
            stack[sp++] = S(in.value);
            break;
        default: {
            const int n = expr_arity(in.op);
            sp -= n;
            const S a = stack[sp];
            const S b = n > 1 ? stack[sp + 1] : a;
            const S c = n > 2 ? stack[sp + 2] : a;
            stack[sp++] = expr_apply(in.op, a, b, c, noise);
        }
        }
    }
    return sp > 0 ? stack[sp - 1] : S(0.0f);
}

} // namespace marcher
