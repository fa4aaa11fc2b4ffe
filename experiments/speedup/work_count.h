// The arithmetic work of a render, for comparing achieved throughput with the FP32 peak
// (issue 6): whole-scene SDF evaluations (the march steps, plus each hit's surface work as the
// march parameters do it: the refinement's and AD normal's gradient evaluations, counted as
// kGradientEvaluationCost evaluations each, or the 6 central-difference probes) times a static
// count of floating-point operations per evaluation of the Program.
//
// Counting convention (textbook flops, as a peak figure counts an FMA as 2): +, -, *, /, sqrt,
// min, max, floor and a comparison that selects a value each count 1; abs and negation count
// 0 (free sign-bit modifiers on GPU and SIMD CPUs); integer hashing and table lookups count 0.
// A library transcendental (acos, atan2, pow, log) counts kTranscendentalFlops. Ops with
// data-dependent early exits (the displaced spheres' far-field bound, the Mandelbulb's outer
// ball and bailout) are counted on their longest path: an upper bound for those ops, exact for
// the analytic primitives and CSG. Ray generation, march bookkeeping (t += max(d, min_step),
// about 9 flops a step) and shading are not counted, so for the analytic scenes the total is a
// lower bound on the arithmetic actually done.
#pragma once

#include "marcher/frame.h"
#include "marcher/march.h"
#include "marcher/program.h"

#include <cstdint>

namespace speedup {

// A gradient evaluation (marcher/eval_gradient.h) in evaluations: an estimate, not a bound.
// Every operation acts on the value and on three tangent components, but by this file's
// convention sums cost 4 times the value's flops, products and quotients about 10 times, and
// a leaf's frame change none (it is done before seeding): a translated sphere's gradient is
// 32 flops against 11, 2.9 times.
inline constexpr int kGradientEvaluationCost = 4;

// One SFU-style operation whose software expansion the count does not try to follow.
inline constexpr int kTranscendentalFlops = 1;

// Floating-point operations of one instruction of the Program (a leaf includes its transform
// into the local frame, 18 flops or 3 for a pure translation, and the rescale of the distance).
int flops_per_instruction(const marcher::Instr& in);

// The sum over the Program's instructions: one whole-scene SDF evaluation.
std::int64_t flops_per_evaluation(const marcher::Program& prog);

// SDF evaluations of a render's colour rays (pixel-centre AOV rays are not traced here).
struct Work {
    std::int64_t rays = 0;
    std::int64_t march_evaluations = 0; // equals RenderStats::steps for scenes without clouds
    std::int64_t hits = 0;
    std::int64_t gradient_evaluations = 0; // refinement and AD normals (marcher/refine.h)
    std::int64_t probe_evaluations = 0;    // of d alone: central-difference normals
    // Whole-scene evaluations, a gradient one counted as kGradientEvaluationCost.
    std::int64_t evaluations() const {
        return march_evaluations + probe_evaluations +
               kGradientEvaluationCost * gradient_evaluations;
    }
};

// Marches every colour ray of the frame that settings give the Program (its camera pose at that
// size, spp and seed: marcher/frame.h) with marcher::march and resolves each hit as
// marcher::trace does (refine_hit, central normals), with the frame's pixel angle as the
// renderer has it (a footprint's threshold grows with it), in parallel, counting evaluations
// and hits. Cloud materials' texture samples are not counted.
Work count_work(const marcher::Program& prog, const marcher::MarchParams& mp,
                const marcher::RenderSettings& settings);

} // namespace speedup
