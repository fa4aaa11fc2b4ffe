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

// The default: converge onto the surface, then onto its zero. The march accepts a hit at
// d < eps = 1e-5 (~40 float ulps at t = 2, well above rounding noise); no minimum step, so it
// stops outside the surface, not past it; refinement then moves t to the SDF's zero along the
// ray to float precision (refine.h), and the normal is the exact gradient there (AD). No
// t_max: a ray marches until it leaves the scene's clipping regions (planes and infinite
// cylinders reach any distance); max_steps bounds every ray's work. Relaxed steps (omega 1.6,
// with the overlap fallback; never for estimates such as the Mandelbulb, Program::all_bounds),
// bounding spheres and ray clipping change how fast a ray gets there, not where it stops.
inline Preset precise_preset() {
    Preset p;
    p.compile = {.bounds = true, .clip = true};
    p.march.omega = 1.6f;
    p.march.refine = true;
    p.march.normals = Normals::Ad;
    return p;
}

// The paper's semantics (and its authors' code): near_zero is machine epsilon, the step is at
// least 0.001, t_max 1000, no practical cap on steps, no relaxation and no bounds, normals by
// central differences and no refinement. Since d rarely drops below machine epsilon, hits come
// from overshooting into the surface, up to 0.001 inside it.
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
