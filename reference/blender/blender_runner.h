// Runs Blender (Debian's blender 3.4) headless on the scene builder, under a time limit:
//
//   blender -b --factory-startup --python-exit-code 2 -P build_scene.py -- scene.json
//           image.exr THREADS
//
// --factory-startup ignores the user's preferences and startup file, so every machine builds
// the same scene; --python-exit-code makes a failing script fail the run. Runs in `workdir`.
#pragma once

#include "reference/common/run_program.h"

#include <string>

namespace reference::blender {

struct RunnerOptions {
    std::string binary = "blender"; // a name on PATH or a path (tests name fakes here)
    int timeout_s = 600;
    int threads = 0; // Cycles threads; 0: Blender's default (one per core)
};

struct RunRequest {
    std::string workdir;
    std::string script;     // relative to workdir
    std::string scene_file; // relative to workdir
    std::string image_file; // multilayer EXR, relative to workdir
};

// Runs Blender and returns its output. Throws ToolError: "blender: not found on PATH
// (apt-get install blender)", "blender: timed out after N s", or "blender exited with status
// N: <the script's marchlab-blender line, else Blender's first error line, else its last>".
std::string run_blender(const RunRequest& req, const RunnerOptions& opt);

} // namespace reference::blender
