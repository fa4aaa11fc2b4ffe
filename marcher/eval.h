// The SDF interpreter: one switch over the postfix program of marcher/program.h.
//
// The per-instruction work is written once, as eval_primitive<op> and combine_op<op>; the
// scalar interpreter here (host and device) and the batched one in eval_batch.h (CPU) both
// call these, so they produce bit-identical distances. Both are templates over the number
// type (marcher/dual.h), so eval_gradient.h's interpreter runs the same code on Dual numbers
// and gets values bit-identical to these with exact gradients.
#pragma once

#include "marcher/bound_vote.h"
#include "marcher/csg.h"
#include "marcher/expr_eval.h"
#include "marcher/program.h"
#include "marcher/sdf.h"
#include "marcher/sdf_procedural.h"

namespace marcher {

// Distance returned where the scene has no surfaces: far beyond any t_max.
inline constexpr float kFarAway = 1e30f;

struct Sample {
    float d;  // the scene's signed distance bound at the point
    int leaf; // instruction index of the leaf that determines d, or -1
};

// One leaf at a point p already in the leaf's frame: its SDF, as a world distance. p is a
// glm::vec3 (a float distance) or a DualVec3 (the distance and its gradient in p).
template <Op op, Real3 V3>
MARCH_HD inline scalar_of<V3> eval_local(const Program& prog, const Instr& in, V3 p) {
    using S = scalar_of<V3>;
    const glm::vec4 a = in.param;
    S d;
    if constexpr (op == Op::Sphere)
        d = sdSphere(p, a.x);
    else if constexpr (op == Op::Box)
        d = sdBox(p, glm::vec3(a));
    else if constexpr (op == Op::TriPrism)
        d = sdTriPrism(p, a.x, a.y);
    else if constexpr (op == Op::CappedCylinder)
        d = sdCappedCylinder(p, a.x, a.y);
    else if constexpr (op == Op::Pyramid)
        d = sdPyramid(p, a.x, a.y);
    else if constexpr (op == Op::InfiniteCylinder)
        d = sdInfiniteCylinder(p, a.x);
    else if constexpr (op == Op::Plane)
        d = sdPlane(p, glm::vec3(a), a.w);
    else if constexpr (op == Op::PerturbedSphere) {
        const S len = math::length(p);
        const float reach = glm::abs(a.y);
        const S v =
            len - (a.x + reach) > reach ? S(0.0f) : sdPerturbedSphere(p, a.x, a.y, a.z, a.w);
        d = displaced_bound(len, a.x, reach, v, in.inv_lipschitz);
    } else if constexpr (op == Op::PerlinSphere) {
        const S len = math::length(p);
        const float reach = glm::abs(a.y) * kPerlinBound;
        const S v = len - (a.x + reach) > reach
                        ? S(0.0f)
                        : sdPerlinSphere(noise_table(prog), p, a.x, a.y, a.z, int(a.w));
        d = displaced_bound(len, a.x, reach, v, in.inv_lipschitz);
    } else if constexpr (op == Op::Function) {
        // f / L bounds the distance to the zero set S only where L bounds |grad f| on the
        // segment to the nearest surface point: inside the ball (convex, and it holds S).
        // Outside it, with q = R p / |p| the nearest point of the ball: projecting onto a convex
        // set is 1-Lipschitz and fixes S, so dist(p, S) >= dist(q, S) >= f(q) / L, and S is at
        // least |p| - R away. f(q) is what keeps a ray from stopping on the ball itself
        // (|p| - R -> 0 there); beyond 0.1 R, where that cannot happen, |p| - R alone serves and
        // f is not evaluated. In the shell between, f(q) / L fades out linearly, to 0 at 0.1 R:
        // max(far, f(q) / L (1 - far / 0.1 R)) stays below the larger bound (f(q) >= 0 for a
        // ball that holds S) and is continuous, f(p) / L at the ball and far at 0.1 R, so a
        // smooth blend with another surface meets no step there that could make a false
        // surface. Either way the value is >= |p| - R, which keeps Op::Bound's and the ray
        // regions' contract (bounds.h).
        const S len = math::length(p);
        const float r = a.x;
        const S far = len - r;
        if (far > 0.1f * r)
            d = far;
        else if (far > 0.0f)
            d = math::max(
                far, expr_eval(prog.expr, function_code(in), noise_table(prog), p * (r / len)) *
                         in.inv_lipschitz * (1.0f - far * (10.0f / r)));
        else
            d = expr_eval(prog.expr, function_code(in), noise_table(prog), p) * in.inv_lipschitz;
    } else // an estimate, not a bound: stepped by a factor below 1 (compile.cpp)
        d = sdMandelbulb(p, a.x, int(a.y), a.z, in.inv_lipschitz);
    return d * in.xf.scale;
}

// Into the leaf's frame. A pure translation skips the 3x3 product; for R = I, s = 1 that
// product gives the same bits, so both paths agree exactly.
MARCH_HD inline glm::vec3 to_leaf_frame(const Instr& in, glm::vec3 world) {
    return in.translate_only ? world - in.xf.origin : in.xf.apply(world);
}

// One leaf at a world-space point.
template <Op op>
MARCH_HD inline float eval_primitive(const Program& prog, const Instr& in, glm::vec3 world) {
    return eval_local<op>(prog, in, to_leaf_frame(in, world));
}

// A Bound's distance from p to its sphere, and whether the subtree it guards can be skipped
// given the union's value so far (program.h): farther than max(so_far, 0) from the sphere.
MARCH_HD inline float bound_distance(const Instr& in, glm::vec3 p) {
    return glm::length(p - glm::vec3(in.param)) - in.param.w;
}
MARCH_HD inline bool bound_skips(float bound, float so_far) {
    return bound > glm::max(so_far, 0.0f);
}

// Combines a (below) and b (top of stack). The leaf of the operand that decides the value is
// kept, so a difference's cut face reports the subtracted solid. Smp is Sample, or any
// {d, leaf} pair whose d is a Real (eval_gradient.h's DualSample).
template <Op op, class Smp>
MARCH_HD inline Smp combine_op(float k, Smp a, Smp b) {
    if constexpr (op == Op::Union) // a NaN operand wins, the left one first (bvh.h relies on it)
        return a.d <= b.d || math::value(a.d) != math::value(a.d) ? a : b;
    else if constexpr (op == Op::Intersection)
        return a.d >= b.d ? a : b;
    else if constexpr (op == Op::Difference)
        return a.d >= -b.d ? a : Smp{-b.d, b.leaf};
    else if constexpr (op == Op::SmoothUnion)
        return {opSmoothUnion(a.d, b.d, k), a.d <= b.d ? a.leaf : b.leaf};
    else if constexpr (op == Op::SmoothIntersection)
        return {opSmoothIntersection(a.d, b.d, k), a.d >= b.d ? a.leaf : b.leaf};
    else
        return {opSmoothDifference(a.d, b.d, k), a.d >= -b.d ? a.leaf : b.leaf};
}

// Calls f.template operator()<op>() for the instruction's opcode: the one switch that maps
// runtime opcodes to the compile-time ones above.
template <class F>
MARCH_HD inline auto dispatch(Op op, F&& f) {
    switch (op) {
    case Op::Sphere:
        return f.template operator()<Op::Sphere>();
    case Op::Box:
        return f.template operator()<Op::Box>();
    case Op::TriPrism:
        return f.template operator()<Op::TriPrism>();
    case Op::CappedCylinder:
        return f.template operator()<Op::CappedCylinder>();
    case Op::Pyramid:
        return f.template operator()<Op::Pyramid>();
    case Op::InfiniteCylinder:
        return f.template operator()<Op::InfiniteCylinder>();
    case Op::Plane:
        return f.template operator()<Op::Plane>();
    case Op::PerturbedSphere:
        return f.template operator()<Op::PerturbedSphere>();
    case Op::PerlinSphere:
        return f.template operator()<Op::PerlinSphere>();
    case Op::Mandelbulb:
        return f.template operator()<Op::Mandelbulb>();
    case Op::Function:
        return f.template operator()<Op::Function>();
    case Op::Union:
        return f.template operator()<Op::Union>();
    case Op::Intersection:
        return f.template operator()<Op::Intersection>();
    case Op::Difference:
        return f.template operator()<Op::Difference>();
    case Op::SmoothUnion:
        return f.template operator()<Op::SmoothUnion>();
    case Op::SmoothIntersection:
        return f.template operator()<Op::SmoothIntersection>();
    case Op::SmoothDifference:
        return f.template operator()<Op::SmoothDifference>();
    case Op::Bound:
    default:
        return f.template operator()<Op::Bound>();
    }
}

// Code [begin, end) at p, with a stack of its own. kTop: the program's own code, where a
// BvhUnion may stand; its operands' blocks are evaluated with kTop = false (they hold none).
// Bounds skip per warp on the GPU (bound_vote.h); Vote is WarpVote but in its tests.
template <bool kTop, class Vote = WarpVote>
MARCH_HD inline Sample evaluate_range(const Program& prog, int begin, int end, glm::vec3 p,
                                      int* visits) {
    const Sample skipped{kFarAway, -1};
    Sample stack[kMaxStack];
    DeferredSkips deferred;
    int sp = 0;
    for (int i = begin; i < end; ++i) {
        const Instr& in = prog.code[i];
        if (in.op == Op::Bound) {
            if (deferred.group_skips<Vote>(bound_skips(bound_distance(in, p), stack[sp - 1].d), in,
                                           i)) {
                stack[sp++] = skipped;
                i += in.skip;
            }
        } else if (kTop && in.op == Op::BvhUnion) {
            if constexpr (kTop) {
                int* counted = deferred.pending() ? nullptr : visits;
                stack[sp++] = bvh_union(
                    bvh_ref(in), prog.bvh_nodes, prog.bvh_items, p, skipped,
                    [&](int b, int e) {
                        return evaluate_range<false, Vote>(prog, b, e, p, counted);
                    },
                    counted);
                i += in.skip;
            }
        } else {
            dispatch(in.op, [&]<Op op>() {
                if constexpr (is_leaf(op)) {
                    stack[sp++] = Sample{eval_primitive<op>(prog, in, p), i};
                } else if constexpr (is_combinator(op)) {
                    --sp;
                    stack[sp - 1] = combine_op<op>(in.param.x, stack[sp - 1], stack[sp]);
                }
            });
        }
        deferred.settle(i, stack[sp - 1], skipped);
    }
    return sp > 0 ? stack[0] : skipped;
}

MARCH_HD inline Sample evaluate(const Program& prog, glm::vec3 p) {
    return evaluate_range<true>(prog, 0, prog.count, p, nullptr);
}

// evaluate(), and the number of the BvhUnions' operands it evaluated (for the scale study).
inline Sample evaluate_counting(const Program& prog, glm::vec3 p, int& bvh_visits) {
    return evaluate_range<true>(prog, 0, prog.count, p, &bvh_visits);
}

} // namespace marcher
