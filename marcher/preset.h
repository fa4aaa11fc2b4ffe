// The two named settings of a render: how the scene is compiled and how each ray is marched,
// chosen together because they were measured together (results/validation/, results/perf/).
#pragma once

#include "marcher/compile_options.h"
#include "marcher/march.h"

#include <cfloat>

namespace marcher {

struct Preset {
    CompileOptions compile;
    MarchParams march;
};

// The default: converge onto the surface. eps 1e-5 is ~40 float ulps at t = 2 (well above
// rounding noise) and gives depth errors <= eps / |cos theta|; no minimum step, so hits lie
// outside the surface, not past it; t_max and max_steps bound every ray's work. Relaxed steps
// (omega 1.6, with the overlap fallback), bounding spheres and ray clipping change how fast a
// ray gets there, not where it stops: a hit is still a point outside the surface with d < eps.
inline Preset precise_preset() {
    Preset p;
    p.compile = {.bounds = true, .clip = true};
    p.march.omega = 1.6f;
    return p;
}

// The paper's semantics (and its authors' code): near_zero is machine epsilon, the step is at
// least 0.001, t_max 1000, no practical cap on steps, no relaxation and no bounds. Since d
// rarely drops below machine epsilon, hits come from overshooting into the surface, up to
// 0.001 inside it.
inline Preset paper_preset() {
    Preset p;
    p.compile = {.bounds = false, .clip = false};
    p.march.eps = FLT_EPSILON;
    p.march.min_step = 1e-3f;
    p.march.t_max = 1000.0f;
    p.march.max_steps = 1 << 24;
    p.march.normal_h = 1e-3f;
    return p;
}

} // namespace marcher
