// Renders a scene with POV-Ray 3.7 into the same image and AOVs as the marcher and the Embree
// reference: the scene goes through sdl_writer.h into a temporary folder, povray_runner.h runs
// POV-Ray there, and the results come back as
//
//   colour   POV-Ray's own render (16-bit PNG, gamma 1), read with OpenImageIO
//   Z        POV-Ray's analytic hit distance along the unit pixel-centre ray, from its trace()
//            (double precision, written with 14 decimals); 1e10 on a miss
//   normal   the outward normal trace() reports; mask; id (the top-level surface); steps 0
//
// Hits farther than max_distance count as misses (validation: the marcher's t_max), and for one
// sample per pixel such a pixel's colour is the background, as in the other renderers.
#pragma once

#include "image/aov_image.h"
#include "reference/povray/povray_runner.h"
#include "reference/povray/sdl_writer.h"
#include "scenes/scene_desc.h"

#include <limits>
#include <string>

namespace reference::povray {

struct PovrayOptions {
    RunnerOptions runner;
    double max_distance = std::numeric_limits<double>::infinity();
    std::string keep_dir; // non-empty: work there and keep the files (scene.pov, ...)
    SdlOptions::Geometry geometry = SdlOptions::Geometry::Analytic; // sdl_writer.h
};

struct PovrayRenderStats {
    double seconds = 0.0; // the whole run, POV-Ray's start-up and parsing included
    long long rays = 0;
    std::string log; // POV-Ray's output
};

// Fills `out` (width x height of the scene, with or without AOVs). Throws Unsupported (the
// scene) and PovrayError (POV-Ray could not run, failed, or left unreadable results).
PovrayRenderStats render_povray(const scene::Scene& scene, image::AovImage& out,
                                const PovrayOptions& opt = {});

} // namespace reference::povray
