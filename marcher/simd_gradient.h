// Leaves' distances and gradients by forward-mode AD in SIMD lanes (Google Highway, host only):
// eval_batch_gradient.h's leaf loop (a Dual per lane, dual.h) one vector of points at a time,
// for the leaves where the batched refinement of hits spends its time (boxes.json: over half
// of the frame in the Dual box gradient before this). The lane Dual carries a value and three
// partials as four vectors, and every operation is dual.h's, in its order: the value is
// glm's, the gradient the chain rule's, the conventions at kinks (abs, min, max, length at 0)
// dual.h's, so values, gradients and leaves are bit-identical to the scalar Dual code's on
// every target (tests/marcher/simd_gradient_test.cpp); only a NaN's sign and payload may differ,
// as in simd_eval.h. Dispatch follows simd_eval.h's target
// choice and switch (MARCHLAB_SIMD=off keeps the lane loop).
//
// Covered: Sphere, Box, Plane and the displaced spheres (PerturbedSphere: the sines of
// noise.h's noise_sin_quadrant; PerlinSphere: perlin and fbm, the hashes gathered from
// simd_noise.h's table of the program's permutation, hence the Program), in both leaf frames. A
// displaced sphere's noise is computed for a vector only where one of its lanes is within the cut
// of eval.h's eval_local, both sides selected per lane. Others return false, and the caller keeps
// its loop.
#pragma once

#include "marcher/eval_batch.h"

namespace marcher {

// For lanes i < n of prog's instruction `in`: v[i] (the leaf's distance), g[i] (its world-space
// gradient) and tag[i] = index, as eval_batch_gradient.h's leaf_gradient_lanes writes them, and
// nothing at n or beyond (pts is read a whole vector at a time: its kBatch entries). Returns
// false, writing nothing, where the op is not covered or SIMD is off.
bool simd_leaf_gradient(const Program& prog, const Instr& in, int index, const PointBatch& pts,
                        int n, float* v, float* gx, float* gy, float* gz, int* tag);

} // namespace marcher
