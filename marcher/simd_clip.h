// ray_clip.h's ray_interval for a batch of rays at once, one SIMD vector of rays at a time
// (Google Highway, host only, runtime dispatch as simd_eval.h: simd_clip.cpp is compiled once
// per target and the best target this CPU supports runs). The region program is the same for
// every ray, so it is decoded once per vector; its stack holds vectors of intervals, and every
// branch of the scalar code (a > 1e-12 and disc < 0 in within_radius, |d| < 1e-12 per slab
// axis of a Box, |m . dir| < 1e-12 of a HalfSpace) becomes a lane select between both sides,
// each computed for every lane.
//
// Agreement with ray_interval(). The SIMD code does the scalar code's IEEE operations in the
// same order, with no fused multiply-adds (-ffp-contract=off, no MulAdd), glm's min, max and
// abs from simd_ops.h, and sqrt and division correctly rounded on every target: lo and hi are
// bit-identical to ray_interval's for every ray, empty intervals (lo > hi) and the final
// max(lo, 0) included, and so are the uniform early returns (no regions, a combinator short
// of operands, a Hierarchy region without nodes or items: [0, kUnbounded) for every ray).
// tests/marcher/simd_clip_test.cpp checks that on every target this CPU has.
//
// Not vectorised: a Hierarchy region (the fallback for programs past kMaxRegions). Its BVH
// traversal depends on each ray's data, so each lane calls the scalar
// detail::hierarchy_interval and the results are loaded back into the vector.
//
// Where Highway is absent (the minimal build), simd_clip_none.cpp loops ray_interval instead.
// Whether to call this rather than ray_interval is the caller's choice: trace_batch.cpp calls it
// for the rays of its SIMD lanes, which MARCHLAB_SIMD=off (simd_eval.h) turns off along with the
// rest; simd_force_target chooses its target too.
#pragma once

#include "marcher/eval_batch.h"
#include "marcher/ray_clip.h"

namespace marcher {

// Up to kBatch rays, structure-of-arrays: origin o and direction d (unit length, as a Ray's;
// a zero or tiny one is handled as ray_interval handles it).
struct RayLanes {
    float ox[kBatch], oy[kBatch], oz[kBatch];
    float dx[kBatch], dy[kBatch], dz[kBatch];
};

// {lo[i], hi[i]} = ray_interval(regions, eps, ray i, nodes, items) for i < n <= kBatch, bit for
// bit. Lanes of `rays` at n and beyond are not read; lo and hi are written for i < n only.
void simd_ray_intervals(const RayRegions& regions, float eps, const RayLanes& rays, int n,
                        float* lo, float* hi, const BvhNode* nodes = nullptr,
                        const BvhItem* items = nullptr);

} // namespace marcher
