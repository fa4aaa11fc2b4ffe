// The CPU's batched SDF interpreter: the same postfix program evaluated at up to kBatch
// points at once, structure-of-arrays. The opcode switch runs once per instruction per batch
// instead of once per point. Every lane computes exactly what evaluate() computes for its point.
// The interpreter is generic over a stack level's lanes: floats here, Dual numbers stored as
// structure-of-arrays in eval_batch_gradient.h.
//
// What GCC 12 vectorises here (-O3 -march=native, -fopt-info-vec on trace_batch.cpp): the lane
// loops of every combinator and of the Bound test, and those of six leaves (sphere, box,
// triangular prism, capped cylinder, infinite cylinder, plane). The pyramid, the perturbed
// sphere and the Mandelbulb stay scalar (GCC's reasons: "more than one data ref" in a vec3
// copy, "no vectype" for a point load, "control flow in loop"), as do the Perlin sphere's
// translated loop (a call left out of line) and the partial-skip fix-up in evaluate_batch.
#pragma once

#include "marcher/eval.h"

namespace marcher {

inline constexpr int kBatch = 64;

struct PointBatch {
    float x[kBatch], y[kBatch], z[kBatch];
};

// Lane loops of one instruction, as functions with plain arguments: lambda captures are
// references that the compiler must assume alias the outputs, which blocks vectorisation.
// The frame change is chosen once per instruction, outside the lane loop, so each loop stays
// branch-free and vectorises.
template <Op op>
inline void leaf_lanes(const Program& prog, const Instr& in, int index, const PointBatch& pts,
                       int n, float* __restrict out, int* __restrict tag) {
    if (in.translate_only) {
        const glm::vec3 o = in.xf.origin;
        for (int i = 0; i < n; ++i) {
            const glm::vec3 p(pts.x[i] - o.x, pts.y[i] - o.y, pts.z[i] - o.z);
            out[i] = eval_local<op>(prog, in, p);
            tag[i] = index;
        }
    } else {
        for (int i = 0; i < n; ++i) {
            const glm::vec3 p = in.xf.apply(glm::vec3(pts.x[i], pts.y[i], pts.z[i]));
            out[i] = eval_local<op>(prog, in, p);
            tag[i] = index;
        }
    }
}

// Per-lane Bound decisions; returns how many lanes skip.
inline int bound_lanes(const Instr& in, const PointBatch& pts, int n,
                       const float* __restrict so_far, bool* __restrict skip) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
        const float b = bound_distance(in, glm::vec3(pts.x[i], pts.y[i], pts.z[i]));
        skip[i] = bound_skips(b, so_far[i]);
        count += skip[i];
    }
    return count;
}

template <Op op>
inline void combine_lanes(float k, int n, float* __restrict ad, int* __restrict al,
                          const float* __restrict bd, const int* __restrict bl) {
    for (int i = 0; i < n; ++i) {
        const Sample s = combine_op<op>(k, Sample{ad[i], al[i]}, Sample{bd[i], bl[i]});
        ad[i] = s.d;
        al[i] = s.leaf;
    }
}

// One stack level of the float interpreter: each lane's distance and leaf.
struct DistanceLanes {
    alignas(64) float v[kBatch];
    alignas(64) int leaf[kBatch];

    void set_far(int i) { v[i] = kFarAway, leaf[i] = -1; }
    template <Op op>
    void eval_leaf(const Program& prog, const Instr& in, int index, const PointBatch& pts, int n) {
        leaf_lanes<op>(prog, in, index, pts, n, v, leaf);
    }
    template <Op op>
    void combine(float k, int n, const DistanceLanes& b) {
        combine_lanes<op>(k, n, v, leaf, b.v, b.leaf);
    }
    // A BvhUnion, lane by lane: each lane's traversal takes its own path.
    void bvh_union_lanes(const Program& prog, const Instr& in, const PointBatch& pts, int n) {
        for (int i = 0; i < n; ++i) {
            const glm::vec3 p(pts.x[i], pts.y[i], pts.z[i]);
            const Sample s = bvh_union(
                bvh_ref(in), prog.bvh_nodes, prog.bvh_items, p, Sample{kFarAway, -1},
                [&](int b, int e) { return evaluate_range<false>(prog, b, e, p, nullptr); });
            v[i] = s.d, leaf[i] = s.leaf;
        }
    }
};

// The batched interpreter, generic over a stack level's lanes (DistanceLanes here,
// eval_batch_gradient.h's GradientLanes): stack[0] holds the result of lane i < n <= kBatch.
// Lanes gives `v` and `leaf` arrays, set_far(i), eval_leaf<op> and combine<op>.
//
// A BvhUnion is evaluated lane by lane (bvh_union_lanes): its traversal is each point's own.
// A Bound skips its subtree when every lane may skip it. When only some may, the subtree is
// evaluated for all and those lanes' results are replaced by the skip value afterwards, so
// each lane still gets exactly what evaluate() gives its point.
template <class Lanes>
inline void interpret_batch(const Program& prog, const PointBatch& pts, int n,
                            Lanes (&stack)[kMaxStack]) {
    if (prog.count == 0) {
        for (int i = 0; i < n; ++i) stack[0].set_far(i);
        return;
    }
    struct Pending { // a partly skipped subtree: its last instruction and the lanes that skip
        int last;
        bool skip[kBatch];
    };
    Pending pending[kMaxStack];
    int np = 0;
    int sp = 0;
    for (int c = 0; c < prog.count; ++c) {
        const Instr& in = prog.code[c];
        if (in.op == Op::Bound) {
            Pending& pd = pending[np];
            const int skipping = bound_lanes(in, pts, n, stack[sp - 1].v, pd.skip);
            if (skipping == n) {
                for (int i = 0; i < n; ++i) stack[sp].set_far(i);
                ++sp;
                c += in.skip;
            } else if (skipping > 0) {
                pd.last = c + in.skip;
                ++np;
            }
            continue;
        }
        if (in.op == Op::BvhUnion) {
            stack[sp++].bvh_union_lanes(prog, in, pts, n);
            c += in.skip;
        } else if (is_leaf(in.op)) {
            dispatch(in.op, [&]<Op op>() {
                if constexpr (is_leaf(op)) stack[sp].template eval_leaf<op>(prog, in, c, pts, n);
            });
            ++sp;
        } else {
            --sp;
            dispatch(in.op, [&]<Op op>() {
                if constexpr (is_combinator(op))
                    stack[sp - 1].template combine<op>(in.param.x, n, stack[sp]);
            });
        }
        for (; np > 0 && pending[np - 1].last == c; --np)
            for (int i = 0; i < n; ++i)
                if (pending[np - 1].skip[i]) stack[sp - 1].set_far(i);
    }
}

// d[i], leaf[i] = evaluate(prog, point i) for i < n <= kBatch.
inline void evaluate_batch(const Program& prog, const PointBatch& pts, int n, float* d, int* leaf) {
    DistanceLanes stack[kMaxStack];
    interpret_batch(prog, pts, n, stack);
    for (int i = 0; i < n; ++i) d[i] = stack[0].v[i], leaf[i] = stack[0].leaf[i];
}

} // namespace marcher
