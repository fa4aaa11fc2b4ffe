// The summary of a validation run over several scenes and every pair of its renderers (the
// marcher and one or more references): summary.md for people and summary.json for scripts,
// each with the command, build, host and parameters.
#pragma once

#include "experiments/validate/compare.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace validate {

// Limits a pair of renders must stay within; unset ones are not checked. A pair with a
// tessellated renderer (Blender) is held to the mask limit and to min_within_bound_percent;
// its depths, normals and colours follow its meshes, so the other limits are not applied.
struct Thresholds {
    std::optional<double> max_mask_percent;    // pixels where only one renderer hits, %
    std::optional<double> max_dz_p99_relative; // p99 |dZ| / scene extent
    std::optional<double> max_normal_p99_deg;
    std::optional<double> min_psnr_db;
    std::optional<double> min_within_bound_percent; // common hits within the tessellation bound

    // Human-readable reasons the comparison fails; empty when it passes.
    std::vector<std::string> failures(const Comparison& c) const;
    nlohmann::json to_json() const;
};

// Two renderers of one scene compared (a before b in the run's renderer list).
struct PairResult {
    std::string a, b;
    Comparison cmp;
    std::vector<std::string> failures;
};

struct SceneResult {
    std::string scene; // path of the scene file
    std::string name;  // file stem, used for image names
    int width = 0, height = 0;
    std::vector<double> seconds; // per renderer, in the run's order
    double mean_steps = 0.0;     // the marcher: SDF evaluations per ray while marching
    std::vector<PairResult> pairs;
    bool failed() const;
};

struct Run {
    std::string command, build, host;
    std::vector<std::string> renderers; // the marcher first, then the references
    nlohmann::json parameters;
    Thresholds thresholds;
    std::vector<SceneResult> scenes;
};

// Writes dir/summary.md and dir/summary.json (atomically). Images, named by write_report's
// conventions, are the caller's: <scene>_sheet.png and <scene>_mask_<reference>.png.
void write_report(const Run& run, const std::string& dir);

} // namespace validate
