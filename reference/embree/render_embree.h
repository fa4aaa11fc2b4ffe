// Renders a scene with the Embree reference into the same image and AOVs as the marcher:
// the same pixels, sample positions, shading and AOV conventions (Z along the unit
// pixel-centre ray, 1e10 on a miss; normal; mask; id of the top-level surface; steps 0).
#pragma once

#include "image/aov_image.h"
#include "reference/embree/tracer.h"

namespace reference {

struct EmbreeRenderStats {
    double seconds = 0.0;
    long long rays = 0;
};

// Fills `out` (sized width x height, with or without AOVs). Hits farther than max_distance
// count as misses, so that a comparison can stop where the marcher's t_max does. Throws
// UnsupportedScene.
EmbreeRenderStats render_embree(const scene::Scene& scene, image::AovImage& out, int threads = 0,
                                double max_distance = kInf);

} // namespace reference
