// Renders a scene with Blender 3.4 (Cycles on the CPU, denoising off) into the same image and
// AOVs as the marcher and the other references: scene_export.h turns the scene into meshes,
// build_scene.py (built into marchlab, written beside the scene in the work folder) builds and
// renders it in Blender, and blender_runner.h runs Blender under a time limit. Back come
//
//   colour   Cycles' Combined pass (float EXR)
//   Z        the Depth pass, which Blender measures along the camera's view axis, divided by
//            the cosine between the pixel-centre ray and that axis: distance along the unit
//            ray, as everywhere in marchlab; 1e10 on a miss
//   normal   the Normal pass (Cycles' shading normal: interpolated on smooth-shaded faces),
//            back in marchlab's y-up axes; mask and id from the object-index pass; steps 0
//
// One sample per pixel is the pixel centre (to 0.005 px: Cycles' narrowest pixel filter, a
// Gaussian 0.01 px wide);
// with more, Cycles' own sample positions, uniform over the pixel, and the AOVs of its samples.
// Hits farther than max_distance count as misses (and for one sample per pixel their colour is
// the background), as in the POV-Ray reference.
#pragma once

#include "image/aov_image.h"
#include "reference/blender/blender_runner.h"
#include "reference/blender/scene_export.h"
#include "scenes/scene_desc.h"

#include <limits>
#include <string>
#include <vector>

namespace reference::blender {

struct BlenderOptions {
    RunnerOptions runner;
    Tessellation tessellation;
    double max_distance = std::numeric_limits<double>::infinity();
    std::string keep_dir; // non-empty: work there and keep the files (scene.json, script, EXR)
};

struct BlenderRenderStats {
    double seconds = 0.0; // the whole run: Blender's start-up, scene building and Booleans too
    long long rays = 0;
    std::vector<double> deviation; // per surface: its meshes' distance bound (scene_export.h)
    // Per pixel (with AOVs), the depth error that tessellation and Cycles' sampling explain:
    // (deviation + 0.005 t p) / |cos theta| + 1e-6 t, for the hit's surface, its distance t,
    // the angle theta between the ray and Blender's normal, and the pixel's angular size p
    // (0.005 px: how far from the centre Cycles' narrowest filter samples; 1e-6: float
    // rounding). 0 on a miss.
    std::vector<float> depth_bound;
    std::vector<float> tessellation_bound; // its first term alone: deviation / |cos theta|
    std::string log;                       // Blender's output
};

// Fills `out` (width x height of the scene, with or without AOVs). Throws Unsupported (the
// scene) and ToolError (Blender could not run, failed, or left unreadable results).
BlenderRenderStats render_blender(const scene::Scene& scene, image::AovImage& out,
                                  const BlenderOptions& opt = {});

// The script itself (build_scene.py), as built into marchlab.
const char* build_scene_script();

} // namespace reference::blender
