// The CPU's explicit-SIMD SDF interpreter (Google Highway, host only; nothing of it reaches
// CUDA). It evaluates the same postfix program as eval.h's evaluate() at the points of a
// PointBatch, one SIMD vector of points at a time (16 lanes on AVX-512, 8 on AVX2, 4 on SSE4,
// 1 on the scalar fallback), the whole program per vector: the stack holds vectors, so an
// instruction is decoded once per vector instead of once per point, and every lane runs
// branch-free code (both sides of a primitive's case split, then a lane select).
//
// Runtime dispatch. simd_eval.cpp is compiled once per Highway target (foreach_target.h: the
// scalar fallback, SSE4, AVX2, AVX3 = AVX-512), without -march=native, and
// HWY_DYNAMIC_DISPATCH calls the best target this CPU supports, so one binary runs its best
// code on any x86-64. simd_target_name() says which target that is; the render summary line
// and every result file's build provenance print it (experiments/common/run_info.cpp).
//
// Coverage. simd_covers() says whether every instruction of a Program has a SIMD version;
// callers decide once per Program (trace_batch.cpp, per call, before marching) and use
// eval_batch.h's evaluate_batch for the others, so a program with an opcode not yet
// vectorised is still evaluated, by the old path, never wrongly. Vectorised: every exact
// primitive (Sphere, Box, TriPrism, CappedCylinder, Pyramid, InfiniteCylinder, Plane), both
// leaf frames (translate_only and the full similarity), the displaced spheres
// (PerturbedSphere; PerlinSphere, its permutation gathered per lane), each computing its noise
// only for vectors with a lane inside the displacement's reach, the Mandelbulb of an integer
// power (sdf_procedural.h's algebraic z^n; its final ln r lane by lane), function surfaces whose
// expressions use only exact ops (their stack machine per vector, the expression once per
// lane at p or at its projection onto the ball), hard and smooth union, intersection and
// difference, and Bound (a vector of lanes skips the subtree when no lane needs it; a partial
// skip evaluates it and replaces the skipping lanes' results, as eval_batch.h does). Not yet:
// the Mandelbulb of a power that is not an integer and functions with exp, log, pow, asin, acos,
// atan or atan2 (glibc's own algorithms: a SIMD version, such as Highway's contrib/math, would
// differ in the last bits, and so move images), and BvhUnion (its packet traversal is
// eval_batch.h's).
//
// Agreement with evaluate(). The SIMD code does the scalar code's IEEE operations in the same
// order, with no fused multiply-adds (the project builds with -ffp-contract=off, and no MulAdd
// is used here), glm's min and max as selects with glm's operand order, and floor, sqrt and
// division correctly rounded on every target: distances and leaves are bit-identical to
// evaluate()'s for every lane (tests/marcher/simd_eval_test.cpp checks that per opcode on every
// target this CPU has, NaN-valued functions included). Two of Highway's operations differ
// from C++'s and are not used for that: Abs clears the sign bit where glm's abs keeps -0
// (gabs is glm's select), and on AVX3 the float != is ordered, false for a NaN (IsNaN tests
// the union's NaN rule). The only bits that may differ are a NaN's payload and sign.
#pragma once

#include "marcher/eval_batch.h"

#include <cstdint>
#include <string>
#include <vector>

namespace marcher {

// Whether the SIMD interpreter evaluates every instruction of prog; when false, the reason
// (the first opcode it lacks) is written to *why, if given.
bool simd_covers(const Program& prog, std::string* why = nullptr);

// d[i], leaf[i] = evaluate(prog, point i) for i < n <= kBatch, bit for bit. Requires
// simd_covers(prog).
void simd_evaluate_batch(const Program& prog, const PointBatch& pts, int n, float* d, int* leaf);

// The Highway target the dispatcher chooses now ("AVX3", "AVX2", "SSE4", "SCALAR" or "EMU128").
const char* simd_target_name();

// The targets compiled into this binary and supported by this CPU, best first.
std::vector<std::string> simd_available_targets();

// Whether trace_batch uses this interpreter at all (where it covers the program). On unless
// the environment variable MARCHLAB_SIMD says "off" (read once, at the first call), which
// keeps the old path for before-and-after measurements in one binary; MARCHLAB_SIMD=NAME
// (a target of simd_available_targets(), e.g. SSE4) forces that target instead. Tests set it
// with set_simd_enabled.
bool simd_enabled();
void set_simd_enabled(bool on);

// What a render of prog evaluates its distances with, for summaries and provenance: the
// target's name ("AVX3"), or why the batched interpreter of eval_batch.h does it
// ("eval_batch (BvhUnion not vectorised)", "eval_batch (MARCHLAB_SIMD=off)").
std::string simd_description(const Program& prog);

// For tests and measurements: restricts dispatch to the named target (one of
// simd_available_targets()); an empty name restores the CPU's best. Returns false (and changes
// nothing) for a name not available. Not thread-safe against concurrent evaluations.
bool simd_force_target(const std::string& name);

} // namespace marcher
