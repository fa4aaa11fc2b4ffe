// How a scene is compiled: the accelerations that are built into the Program. They change how
// much work a ray costs, never the distance or the hit it finds. The Program records the
// options it applied (Program::options), and render::Outcome passes them on, so that a result
// can say what it ran.
#pragma once

namespace marcher {

struct CompileOptions {
    // Guard costly operands of hard unions with bounding spheres (Op::Bound, bounds.h). The
    // distances are unchanged; only work is saved.
    bool bounds = true;
    // With bounds: put hard unions of 8 or more operands (the top-level surfaces included)
    // under a bounding-volume hierarchy (Op::BvhUnion, bvh.h), visited nearest first, instead
    // of a fold of Bounds. The same distances and leaves, bit for bit.
    bool bvh = true;
    // Build the ray-clipping regions (Program::regions, ray_clip.h); without them rays are
    // marched from t = 0 to t_max.
    bool clip = true;
};

} // namespace marcher
