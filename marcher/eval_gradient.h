// The scene's signed distance and its exact gradient in one evaluation of the postfix program
// (forward-mode automatic differentiation, marcher/dual.h). For normals and Newton-type hit
// refinement (refine.h): scalar here, host and device; the CPU's batched tracer evaluates the
// same at many points at once (eval_batch_gradient.h), bit for bit.
//
// The interpreter is evaluate()'s (eval.h), instruction for instruction: the same dispatch,
// the same stack, the same eval_local and combine_op, instantiated for Dual. Comparisons of
// Duals compare values, so every branch, every hard min / max and every Bound skip goes the
// way evaluate() goes: d and leaf equal evaluate(prog, p) bit for bit, and grad is the
// gradient of the branch taken (at a kink of a hard combinator, the chosen operand's; a
// skipped subtree is kFarAway with gradient zero, as it is a constant there).
//
// Leaf frames. A leaf computes s * f(q) with q = to_local (p - t), to_local = R^T / s
// (similarity.h), so d_world = s f and grad_world = to_local^T grad_q(s f) = R grad f. The
// Dual leaf is seeded at q itself (the float q that evaluate() computes, so the value is the
// same), differentiated with respect to q, and its gradient is mapped to the world by that
// transpose; a translate_only leaf needs no map. The leaf's own factors (inv_lipschitz, the
// scale) are eval_local's, applied to the Dual.
#pragma once

#include "marcher/dual.h"
#include "marcher/eval.h"

namespace marcher {

struct GradSample {
    float d;        // evaluate(prog, p).d, bit for bit
    glm::vec3 grad; // the gradient of d with respect to p (zero where there are no surfaces)
    int leaf;       // evaluate(prog, p).leaf
};

// A stack entry of the gradient interpreter: combine_op works on it as on Sample.
struct DualSample {
    Dual d;
    int leaf;
};

// One leaf at a world-space point: its distance and the gradient in world space.
template <Op op>
MARCH_HD inline Dual eval_primitive_with_gradient(const Program& prog, const Instr& in,
                                                  glm::vec3 world) {
    const Dual d = eval_local<op>(prog, in, dual_variable(to_leaf_frame(in, world)));
    // v * M is transpose(M) * v.
    return {d.v, in.translate_only ? d.g : d.g * in.xf.to_local};
}

// Code [begin, end) at p, as eval.h's evaluate_range (Bounds voted per warp alike).
template <bool kTop, class Vote = WarpVote>
MARCH_HD inline DualSample evaluate_range_with_gradient(const Program& prog, int begin, int end,
                                                        glm::vec3 p) {
    const DualSample skipped{Dual(kFarAway), -1};
    DualSample stack[kMaxStack];
    DeferredSkips deferred;
    int sp = 0;
    for (int i = begin; i < end; ++i) {
        const Instr& in = prog.code[i];
        if (in.op == Op::Bound) {
            if (deferred.group_skips<Vote>(bound_skips(bound_distance(in, p), stack[sp - 1].d.v),
                                           in, i)) {
                stack[sp++] = skipped;
                i += in.skip;
            }
        } else if (kTop && in.op == Op::BvhUnion) {
            if constexpr (kTop) {
                stack[sp++] = bvh_union(
                    bvh_ref(in), prog.bvh_nodes, prog.bvh_items, p, skipped, [&](int b, int e) {
                        return evaluate_range_with_gradient<false, Vote>(prog, b, e, p);
                    });
                i += in.skip;
            }
        } else {
            dispatch(in.op, [&]<Op op>() {
                if constexpr (is_leaf(op)) {
                    stack[sp++] = DualSample{eval_primitive_with_gradient<op>(prog, in, p), i};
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

MARCH_HD inline GradSample evaluate_with_gradient(const Program& prog, glm::vec3 p) {
    const DualSample r = evaluate_range_with_gradient<true>(prog, 0, prog.count, p);
    return {r.d.v, r.d.g, r.leaf};
}

} // namespace marcher
