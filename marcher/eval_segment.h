// The SDF at a point together with bounds on how it can change along the ray ahead: the
// evaluation that segment tracing (tracer.h; Galin et al. 2020, "Segment Tracing Using Local
// Lipschitz Bounds") steps by. Host and device; the CPU's batched tracer calls it lane by lane.
//
// Given the segment [p, p + s dir] of a unit ray (s may be +inf: the rest of the ray), it
// returns d = evaluate(prog, p).d, bit for bit, and two slopes with d + lo x <= d(x) <=
// d + hi x for every x in [0, s]: lines through d that bound the SDF along the segment, from
// below and above. No surface then lies closer than d / -lo (lo < 0), or anywhere on the
// segment (lo >= 0). These are Galin's local Lipschitz bounds restricted to the ray and made
// one-sided, which is what lets a grazing ray step far past d.
//
// Where the lines come from, per node:
// - Convex leaves (sphere, box, prism, cylinders, pyramid, plane: exact or bounding SDFs of
//   convex solids, and convex functions themselves): along a line a convex function lies above
//   its tangent, so lo is the slope at p, read off the forward-mode gradient (dual.h); and below
//   its chord, whose slope is at most the one at p + s dir, the upper line's. That second
//   evaluation matters only where the leaf is carved out of a difference (Instr::carved: -d's
//   lower line is d's upper one negated), so elsewhere, and for s = +inf, hi = 1 (every leaf is
//   1-Lipschitz). At a kink the gradient is one active piece's, whose slope lies between the
//   one-sided derivatives there, so the lines still hold.
// - The displaced spheres and function surfaces are convex only outside their core (radius
//   + twice the displacement's reach, and 1.1 times a function's ball: eval.h, there the value
//   is the distance to a sphere); a segment that misses the core is bounded as above. One that
//   meets a displaced sphere's core gets [-1, 1], its global bound (the compiler divides by
//   it); one that meets a function's gets no bound at all (-inf, +inf): between its ball and
//   1.1 times it the value fades out faster than 1 per unit (eval.h). Local bounds inside the
//   cores (interval gradients of the noise and of the expression over the segment's box) are
//   not done: segment tracing there steps as sphere tracing does.
// - A hard union: each operand's lower line, moved to pass through the union's value d at 0
//   and the operand's own line at s: lo = min over operands of lo_i + (d_i - d) / s, which lies
//   below d_i + lo_i x on [0, s] (d_i >= d). So an operand a long way off no longer drags the
//   union's slope down to its own, which the ray may be approaching head-on. The upper line is
//   the nearest operand's. An intersection (or difference) mirrors it: the lower line is the
//   largest operand's, the upper one the largest of the moved upper lines.
// - The smooth blends grow with each operand (csg.h: the derivatives are convex weights), so
//   blending the operands' lines bounds them: [min lo, max hi], a carved operand negated.
// - A Bound's subtree or a BVH operand is left out only where it cannot be the minimum
//   anywhere on the segment: its ball is farther than max(the union's value so far, 0) + s (a
//   ball's distance is 1-Lipschitz and bounds its subtree's value from below: program.h), so
//   its value stays above d there, and the union's lower slope is at most 0. Where s is
//   infinite nothing is left out.
// Every leaf's slopes are clamped to [-1, 1] (rounding; a gradient that is NaN at a sphere's
// centre becomes [-1, 1]), and a NaN slope anywhere makes segment_step (step_rule.h) take the
// plain step: a step is never shorter than d, which is always safe.
#pragma once

#include "marcher/eval.h"
#include "marcher/eval_gradient.h"
#include "marcher/tracer.h"

namespace marcher {

// A piece of a unit ray: from p, s along dir (s may be +inf).
struct RaySegment {
    glm::vec3 p, dir;
    float s;
};

struct SegmentSample {
    float d;      // evaluate(prog, p).d, bit for bit
    int leaf;     // evaluate(prog, p).leaf
    float lo, hi; // d + lo x <= d(x) <= d + hi x on [0, s]

    // A subtree left out (a Bound's, skipped): no leaf, kFarAway. Rounding may leave an
    // evaluated operand's lo a hair above its hi, so that is not the test.
    MARCH_HD bool left_out() const { return leaf < 0 && d == kFarAway; }
};

MARCH_HD constexpr bool is_convex_leaf(Op op) {
    return op == Op::Sphere || op == Op::Box || op == Op::TriPrism || op == Op::CappedCylinder ||
           op == Op::Pyramid || op == Op::InfiniteCylinder || op == Op::Plane;
}

// The radius of a leaf's non-convex core in its frame; 0 for convex leaves; infinite for the
// Mandelbulb (never segment traced: an estimate, tracer.h).
template <Op op>
MARCH_HD inline float core_radius(const Instr& in) {
    const glm::vec4 a = in.param;
    if constexpr (op == Op::PerturbedSphere)
        return a.x + 2.0f * glm::abs(a.y);
    else if constexpr (op == Op::PerlinSphere)
        return a.x + 2.0f * glm::abs(a.y) * kPerlinBound;
    else if constexpr (op == Op::Function)
        return 1.1f * a.x;
    else if constexpr (op == Op::Mandelbulb)
        return INFINITY;
    return 0.0f;
}

// Whether the local segment from q along u (length s |u|) stays outside the ball of radius r
// about the origin.
MARCH_HD inline bool misses_ball(glm::vec3 q, glm::vec3 u, float s, float r) {
    const float len = glm::length(u);
    const glm::vec3 unit = u / len;
    const float along = glm::clamp(-glm::dot(q, unit), 0.0f, s * len);
    return glm::length(q + along * unit) > r;
}

// One leaf on the segment. The leaf's world distance is scale f(q) with q = to_local (p - t)
// (similarity.h), so its gradient in q dotted with u = to_local dir is d' per unit of t.
template <Op op>
MARCH_HD inline SegmentSample segment_leaf(const Program& prog, const Instr& in, int index,
                                           const RaySegment& seg, const TracerParams& tp) {
    const glm::vec3 q = to_leaf_frame(in, seg.p);
    const glm::vec3 u = in.translate_only ? seg.dir : in.xf.to_local * seg.dir;
    bool convex = is_convex_leaf(op);
    if constexpr (!is_convex_leaf(op))
        convex = !tp.check_segment_core || misses_ball(q, u, seg.s, core_radius<op>(in));
    if (!convex) {
        const float bound = op == Op::Function ? INFINITY : 1.0f;
        return {eval_local<op>(prog, in, q), index, -bound, bound};
    }
    const Dual at_p = eval_local<op>(prog, in, dual_variable(q));
    const float lo = glm::dot(at_p.g, u);
    float hi = 1.0f;
    if (in.carved && seg.s < INFINITY)
        hi = glm::dot(
            eval_local<op>(prog, in, dual_variable(to_leaf_frame(in, seg.p + seg.s * seg.dir))).g,
            u);
    // NaN fails both comparisons: the global bound
    return {at_p.v, index, lo >= -1.0f ? glm::min(lo, 1.0f) : -1.0f,
            hi <= 1.0f ? glm::max(hi, -1.0f) : 1.0f};
}

// How far an operand's ball may be from p and still matter on the segment, given a union's
// value so far: bvh.h's reach for a point, max(a, 0), plus the segment's length.
struct SegmentReach {
    float s;
    bool widen; // TracerParams::check_segment_skip
    MARCH_HD float operator()(const SegmentSample& a) const {
        if (!widen) return glm::max(a.d, 0.0f);
        const float v = glm::max(a.d, 0.0f) + s;
        return v == v ? v : INFINITY; // a NaN value leaves nothing out
    }
};

// An operand's line d_i + slope x moved to pass through d (<= d_i for a union's lower lines,
// >= d_i for an intersection's upper ones) and to meet it at x = s: slope + (d_i - d) / s.
MARCH_HD inline float moved_slope(float slope, float d_i, float d, float s) {
    return s < INFINITY ? slope + (d_i - d) / s : slope;
}

// The lines of a combination of a and b (b already negated where carved) whose value is d.
template <Op op>
MARCH_HD inline void combine_lines(const SegmentSample& a, const SegmentSample& b, float d, float s,
                                   SegmentSample& r) {
    if constexpr (op == Op::Union) {
        if (b.left_out()) { // above d on the whole segment
            r.lo = glm::min(a.lo, 0.0f), r.hi = a.hi;
            return;
        }
        const bool took_a = a.d <= b.d || a.d != a.d; // combine_op's choice
        r.lo = glm::min(moved_slope(a.lo, a.d, d, s), moved_slope(b.lo, b.d, d, s));
        r.hi = took_a ? a.hi : b.hi;
    } else if constexpr (op == Op::Intersection || op == Op::Difference) {
        const bool took_a = a.d >= b.d;
        r.lo = took_a ? a.lo : b.lo;
        r.hi = glm::max(moved_slope(a.hi, a.d, d, s), moved_slope(b.hi, b.d, d, s));
    } else {
        r.lo = glm::min(a.lo, b.lo), r.hi = glm::max(a.hi, b.hi);
    }
}

// Code [begin, end) on the segment, as eval.h's evaluate_range.
template <bool kTop, class Vote = WarpVote>
MARCH_HD inline SegmentSample evaluate_segment_range(const Program& prog, int begin, int end,
                                                     const RaySegment& seg, const TracerParams& tp,
                                                     int* visits = nullptr) {
    const SegmentSample left_out{kFarAway, -1, INFINITY, -INFINITY};
    const SegmentReach reach{seg.s, tp.check_segment_skip};
    SegmentSample stack[kMaxStack];
    DeferredSkips deferred; // Bounds voted per warp, as eval.h's evaluate_range
    int sp = 0;
    for (int i = begin; i < end; ++i) {
        const Instr& in = prog.code[i];
        if (in.op == Op::Bound) {
            if (deferred.group_skips<Vote>(bound_distance(in, seg.p) > reach(stack[sp - 1]), in,
                                           i)) {
                stack[sp++] = left_out;
                i += in.skip;
            }
        } else if (kTop && in.op == Op::BvhUnion) {
            if constexpr (kTop) {
                // the union's lower line, as a hard union's, over every visited operand (each
                // moved to the best value at its visit, which the final one is at most, so
                // they only get lower); those left out stay above the best: slope 0
                float lo = 0.0f, best = INFINITY;
                SegmentSample r = bvh_union(
                    bvh_ref(in), prog.bvh_nodes, prog.bvh_items, seg.p, left_out,
                    [&](int b, int e) {
                        const SegmentSample c =
                            evaluate_segment_range<false, Vote>(prog, b, e, seg, tp);
                        best = glm::min(best, c.d);
                        lo = glm::min(lo, moved_slope(c.lo, c.d, best, seg.s));
                        return c;
                    },
                    deferred.pending() ? nullptr : visits, reach);
                r.lo = lo;
                stack[sp++] = r;
                i += in.skip;
            }
        } else {
            dispatch(in.op, [&]<Op op>() {
                if constexpr (is_leaf(op)) {
                    stack[sp++] = segment_leaf<op>(prog, in, i, seg, tp);
                } else if constexpr (is_combinator(op)) {
                    --sp;
                    const SegmentSample a = stack[sp - 1], b = stack[sp];
                    const Sample c =
                        combine_op<op>(in.param.x, Sample{a.d, a.leaf}, Sample{b.d, b.leaf});
                    constexpr bool carved = op == Op::Difference || op == Op::SmoothDifference;
                    const SegmentSample nb = carved ? SegmentSample{-b.d, b.leaf, -b.hi, -b.lo} : b;
                    SegmentSample r{c.d, c.leaf, 0.0f, 0.0f};
                    combine_lines<op>(a, nb, c.d, seg.s, r);
                    stack[sp - 1] = r;
                }
            });
        }
        deferred.settle(i, stack[sp - 1], left_out);
    }
    return sp > 0 ? stack[0] : SegmentSample{kFarAway, -1, -1.0f, 1.0f};
}

// `visits`, when given, counts the hierarchies' operands evaluated (as evaluate_counting).
MARCH_HD inline SegmentSample evaluate_segment(const Program& prog, const RaySegment& seg,
                                               const TracerParams& tp, int* visits = nullptr) {
    return evaluate_segment_range<true>(prog, 0, prog.count, seg, tp, visits);
}

} // namespace marcher
