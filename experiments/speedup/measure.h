// The timed runs of the speedup table, through the same render::render_scene entry point the
// render command uses: the CPU marcher with 1 thread (the paper's serial baseline) or all
// threads, and the CUDA kernel alone (CUDA events around the launch) for one thread block.
#pragma once

#include "experiments/speedup/timings.h"
#include "marcher/march.h"
#include "scenes/scene_desc.h"

#include <cstdint>

namespace speedup {

// Seconds of `runs` CPU renders with `threads` threads (0: all); `steps`, if given, receives
// the renderer's SDF evaluation count (RenderStats::steps) of the last run.
Timings time_cpu(const scene::Scene& s, const marcher::MarchParams& mp, int threads, int runs,
                 std::int64_t* steps = nullptr);

// Milliseconds of the render kernel over `runs` renders after one untimed warm-up render (which
// pays for module loading and clock ramp-up). Throws render::Unsupported on CUDA errors.
Timings time_gpu(const scene::Scene& s, const marcher::MarchParams& mp, int block_x, int block_y,
                 int runs);

} // namespace speedup
