// Runs the `povray` program (POV-Ray 3.7) headless on a scene file, under a time limit.
//
// Command: povray +I<scene> +O<image> +FN16 +W<w> +H<h> -D -P File_Gamma=1.0 and, for one
// sample per pixel, -A (antialiasing off: one ray through each pixel centre); for more, POV-Ray's
// own supersampling (+A0.0 +AM1 +R<n>, n x n samples with n = round(sqrt(spp))), whose sample
// positions are not marchlab's. Runs in `workdir`, so that POV-Ray's file I/O security lets the
// scene write its trace file there.
#pragma once

#include "reference/common/run_program.h"

#include <string>

namespace reference::povray {

// POV-Ray could not be run or failed; the message starts with "povray".
using PovrayError = ToolError;

struct RunnerOptions {
    std::string binary = "povray"; // a name on PATH or a path (tests name fakes here)
    int timeout_s = 600;
    int threads = 0; // POV-Ray work threads; 0: its default (one per core)
};

struct RunRequest {
    std::string workdir;
    std::string scene_file; // relative to workdir
    std::string image_file; // 16-bit PNG, relative to workdir
    int width = 0, height = 0, spp = 1;
};

// Runs POV-Ray and returns its output. Throws PovrayError: "povray: not found on PATH
// (apt-get install povray)", "povray: timed out after N s", or "povray exited with status N:
// <its first line naming an error, else its last line>".
std::string run_povray(const RunRequest& req, const RunnerOptions& opt);

} // namespace reference::povray
