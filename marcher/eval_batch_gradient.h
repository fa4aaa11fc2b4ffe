// The CPU's batched gradient interpreter: evaluate_with_gradient (eval_gradient.h) at up to
// kBatch points at once, through eval_batch.h's interpreter with Dual lanes stored as
// structure-of-arrays (value, then each gradient component, in arrays of their own), so that
// the lane loops vectorise as the float ones do. Each lane runs the same eval_local and
// combine_op on the same Duals as evaluate_with_gradient, and a lane skipped by a Bound gets
// kFarAway with gradient zero as it does: every lane's GradSample equals that of
// evaluate_with_gradient at its point, bit for bit (tests/marcher/gradient_test.cpp). For the
// batched tracer's hit refinement and normals (trace_batch.cpp).
#pragma once

#include "marcher/eval_batch.h"
#include "marcher/eval_gradient.h"

namespace marcher {

// Lane loops as functions with plain restrict arguments, as in eval_batch.h.
template <Op op>
inline void leaf_gradient_lanes(const Program& prog, const Instr& in, int index,
                                const PointBatch& pts, int n, float* __restrict v,
                                float* __restrict gx, float* __restrict gy, float* __restrict gz,
                                int* __restrict tag) {
    for (int i = 0; i < n; ++i) {
        const Dual d =
            eval_primitive_with_gradient<op>(prog, in, glm::vec3(pts.x[i], pts.y[i], pts.z[i]));
        v[i] = d.v, gx[i] = d.g.x, gy[i] = d.g.y, gz[i] = d.g.z;
        tag[i] = index;
    }
}

template <Op op>
inline void combine_gradient_lanes(float k, int n, float* __restrict av, float* __restrict agx,
                                   float* __restrict agy, float* __restrict agz, int* __restrict al,
                                   const float* __restrict bv, const float* __restrict bgx,
                                   const float* __restrict bgy, const float* __restrict bgz,
                                   const int* __restrict bl) {
    for (int i = 0; i < n; ++i) {
        const DualSample a{Dual(av[i], glm::vec3(agx[i], agy[i], agz[i])), al[i]};
        const DualSample b{Dual(bv[i], glm::vec3(bgx[i], bgy[i], bgz[i])), bl[i]};
        const DualSample s = combine_op<op>(k, a, b);
        av[i] = s.d.v, agx[i] = s.d.g.x, agy[i] = s.d.g.y, agz[i] = s.d.g.z;
        al[i] = s.leaf;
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
