// The CPU's batched gradient interpreter: evaluate_with_gradient (eval_gradient.h) at up to
// kBatch points at once, through eval_batch.h's interpreter with Dual lanes stored as
// structure-of-arrays (value, then each gradient component, in arrays of their own), so that
// lane loops can vectorise as the float ones do (on the timing scene the sphere leaves and the
// unions do; what GCC vectorises depends on each leaf's Dual code, as in eval_batch.h). Each lane
// runs the same eval_local and combine_op on the same Duals as evaluate_with_gradient, and a lane
// skipped by a Bound gets kFarAway with gradient zero as it does: every lane's GradSample equals
// that of evaluate_with_gradient at its point, bit for bit (tests/marcher/gradient_test.cpp). For
// the batched tracer's hit refinement and normals (trace_batch.cpp).
#pragma once

#include "marcher/eval_batch.h"
#include "marcher/eval_gradient.h"
#include "marcher/simd_gradient.h"

namespace marcher {

// Lane loops as functions with plain restrict arguments, as in eval_batch.h, and, as there,
// the frame change chosen once per instruction, outside the lane loop: a per-lane test of
// translate_only keeps GCC from vectorising the loop.
template <Op op>
inline void leaf_gradient_lanes(const Program& prog, const Instr& in, int index,
                                const PointBatch& pts, int n, float* __restrict v,
                                float* __restrict gx, float* __restrict gy, float* __restrict gz,
                                int* __restrict tag) {
    // Sphere, Box, Plane and the displaced spheres in SIMD lanes where SIMD is on (the same bits)
    if constexpr (op == Op::Sphere || op == Op::Box || op == Op::Plane ||
                  op == Op::PerturbedSphere || op == Op::PerlinSphere)
        if (simd_leaf_gradient(prog, in, index, pts, n, v, gx, gy, gz, tag)) return;
    if (in.translate_only) {
        const glm::vec3 o = in.xf.origin;
        for (int i = 0; i < n; ++i) {
            const glm::vec3 q(pts.x[i] - o.x, pts.y[i] - o.y, pts.z[i] - o.z);
            const Dual d = eval_local<op>(prog, in, dual_variable(q));
            v[i] = d.v, gx[i] = d.g.x, gy[i] = d.g.y, gz[i] = d.g.z;
            tag[i] = index;
        }
    } else {
        for (int i = 0; i < n; ++i) {
            const glm::vec3 q = in.xf.apply(glm::vec3(pts.x[i], pts.y[i], pts.z[i]));
            const Dual d = eval_local<op>(prog, in, dual_variable(q));
            const glm::vec3 g = d.g * in.xf.to_local; // eval_primitive_with_gradient's map
            v[i] = d.v, gx[i] = g.x, gy[i] = g.y, gz[i] = g.z;
            tag[i] = index;
        }
    }
}

// The hard combinators pick one operand per lane, by combine_op's comparisons: written
// component by component they become vector selects, which whole DualSamples do not.
template <Op op>
inline constexpr bool is_hard_choice =
    op == Op::Union || op == Op::Intersection || op == Op::Difference;

template <Op op>
inline void combine_gradient_lanes(float k, int n, float* __restrict av, float* __restrict agx,
                                   float* __restrict agy, float* __restrict agz, int* __restrict al,
                                   const float* __restrict bv, const float* __restrict bgx,
                                   const float* __restrict bgy, const float* __restrict bgz,
                                   const int* __restrict bl) {
    if constexpr (is_hard_choice<op>) {
        // Difference keeps -b where b decides: combine_op's {-b.d, b.leaf}, gradient negated.
        constexpr float s = op == Op::Difference ? -1.0f : 1.0f;
        for (int i = 0; i < n; ++i) {
            // Union: a NaN operand wins, the left one first (as eval.h's combine_op)
            const bool keep_a =
                op == Op::Union ? av[i] <= bv[i] || av[i] != av[i] : av[i] >= s * bv[i];
            av[i] = keep_a ? av[i] : s * bv[i];
            agx[i] = keep_a ? agx[i] : s * bgx[i];
            agy[i] = keep_a ? agy[i] : s * bgy[i];
            agz[i] = keep_a ? agz[i] : s * bgz[i];
            al[i] = keep_a ? al[i] : bl[i];
        }
    } else {
        for (int i = 0; i < n; ++i) {
            const DualSample a{Dual(av[i], glm::vec3(agx[i], agy[i], agz[i])), al[i]};
            const DualSample b{Dual(bv[i], glm::vec3(bgx[i], bgy[i], bgz[i])), bl[i]};
            const DualSample r = combine_op<op>(k, a, b);
            av[i] = r.d.v, agx[i] = r.d.g.x, agy[i] = r.d.g.y, agz[i] = r.d.g.z;
            al[i] = r.leaf;
        }
    }
}

// One stack level of the gradient interpreter.
struct GradientLanes {
    alignas(64) float v[kBatch];
    alignas(64) float gx[kBatch];
    alignas(64) float gy[kBatch];
    alignas(64) float gz[kBatch];
    alignas(64) int leaf[kBatch];

    void set_far(int i) { v[i] = kFarAway, gx[i] = gy[i] = gz[i] = 0.0f, leaf[i] = -1; }
    template <Op op>
    void eval_leaf(const Program& prog, const Instr& in, int index, const PointBatch& pts, int n) {
        leaf_gradient_lanes<op>(prog, in, index, pts, n, v, gx, gy, gz, leaf);
    }
    template <Op op>
    void combine(float k, int n, const GradientLanes& b) {
        combine_gradient_lanes<op>(k, n, v, gx, gy, gz, leaf, b.v, b.gx, b.gy, b.gz, b.leaf);
    }
    // Lane i's union by bvh_union's own traversal (bvh.h), its visits counted.
    void bvh_union_lane(const Program& prog, const Instr& in, glm::vec3 p, int i, int* visits) {
        const DualSample s = bvh_union(
            bvh_ref(in), prog.bvh_nodes, prog.bvh_items, p, DualSample{Dual(kFarAway), -1},
            [&](int b, int e) { return evaluate_range_with_gradient<false>(prog, b, e, p); },
            visits);
        v[i] = s.d.v, gx[i] = s.d.g.x, gy[i] = s.d.g.y, gz[i] = s.d.g.z, leaf[i] = s.leaf;
    }
    void assign(int i, const GradientLanes& from, int j) {
        v[i] = from.v[j], gx[i] = from.gx[j], gy[i] = from.gy[j], gz[i] = from.gz[j];
        leaf[i] = from.leaf[j];
    }
};

// out[i] = evaluate_with_gradient(prog, point i) for i < n <= kBatch.
inline void evaluate_batch_with_gradient(const Program& prog, const PointBatch& pts, int n,
                                         GradSample* out) {
    GradientLanes stack[kMaxStack];
    interpret_batch(prog, pts, n, stack);
    const GradientLanes& r = stack[0];
    for (int i = 0; i < n; ++i) out[i] = {r.v[i], glm::vec3(r.gx[i], r.gy[i], r.gz[i]), r.leaf[i]};
}

} // namespace marcher
