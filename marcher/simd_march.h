// The batched tracer's march state in SIMD lanes (Google Highway, host only). trace_batch.cpp
// marches a wavefront of up to kBatch rays; here their state is held as structure-of-arrays
// (MarchLanes) and advanced one vector of rays at a time: the points at which they evaluate the
// SDF next, and march.h's MarchState::step for each with the distance found there, then the
// rays that hit or left retired and the others compacted in order (a compress store), so the
// batch can be refilled at its end. Before this, each lane's MarchState was stepped and copied
// one by one: over half of a plain-sphere-tracing frame (results/perf/README.md).
//
// The same arithmetic as MarchState::step, operation for operation (glm's min and max, no fused
// multiply-adds, simd_ops.h), so the steps, hits and counts are bit-identical to march()'s for
// every lane, on every target (tests/marcher/simd_march_test.cpp). Covered: the point tracers
// (sphere, relaxed, enhanced, auto); segment tracing keeps trace_batch.cpp's lane-by-lane
// loop (its evaluation has no batched form). Dispatch follows simd_eval.h's target choice.
#pragma once

#include "marcher/eval_batch.h"
#include "marcher/pixel.h" // Trace, and march.h

#include <cstdint>

namespace marcher {

// kBatch lanes, processed a whole vector at a time: kBatch is a multiple of every target's
// width, so no access passes it (the lanes past `active` are loaded and masked off).
struct MarchLanes {
    alignas(64) float ox[kBatch], oy[kBatch], oz[kBatch]; // ray origins
    alignas(64) float dx[kBatch], dy[kBatch], dz[kBatch]; // unit directions
    // MarchState's fields, lane by lane
    alignas(64) float t[kBatch], t_stop[kBatch], t_prev[kBatch];
    alignas(64) float d_prev[kBatch], slope[kBatch];
    alignas(64) std::int32_t steps[kBatch], relaxed[kBatch]; // relaxed: 0 or 1
    alignas(64) std::int32_t ray[kBatch]; // the index of the lane's ray in the caller's arrays
    int active = 0;                       // lanes [0, active) are marching

    MarchLanes(); // every lane zeroed (those past `active` are loaded, never used)

    // Appends a ray at the state march() starts it in (s.running(mp) is the caller's test).
    void push(int index, const Ray& r, const MarchState& s) {
        const int a = active++;
        ox[a] = r.origin.x, oy[a] = r.origin.y, oz[a] = r.origin.z;
        dx[a] = r.dir.x, dy[a] = r.dir.y, dz[a] = r.dir.z;
        t[a] = s.t, t_stop[a] = s.t_stop, t_prev[a] = s.t_prev, d_prev[a] = s.d_prev;
        slope[a] = s.slope, steps[a] = s.steps, relaxed[a] = s.relaxed ? 1 : 0, ray[a] = index;
    }
};

// Whether simd_march_step covers the tracer that prog is marched with under mp.
bool simd_march_covers(const Program& prog, const MarchParams& mp);

// The active lanes' points, origin + t dir, into pts (as march() computes them).
void simd_march_points(const MarchLanes& lanes, PointBatch& pts);

// MarchState::step for every active lane with d[i], leaf[i] evaluated at its point (d is read
// a whole vector at a time: kBatch entries must be readable). A lane
// that hits writes hits[ray] = march()'s Hit and out[ray].hit, out[ray].steps; one that stops
// without a hit writes out[ray].steps; both leave, and the others close up in order. Requires
// simd_march_covers(prog, mp).
void simd_march_step(const Program& prog, const MarchParams& mp, MarchLanes& lanes, const float* d,
                     const int* leaf, Trace* out, Hit* hits);

} // namespace marcher
