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
// tessellated renderer (Blender) is held to the mask, different-surface and in-bound limits;
// its depths, normals and colours follow its meshes, so the other limits are not applied.
// The depth, normal and in-bound limits judge only a pair with common hits on the same
// surface (Comparison::measured), and a pair with no common hits at all is judged by nothing
// but a limit it fails (the mask's, where only one renderer hits): it never passes. The limit
// on the depth error less the ray's rounding judges only the pairs given the marcher's ray
// rounding (Comparison::ray_measured: the marcher and an exact reference).
struct Thresholds {
    std::optional<double> max_mask_percent;    // pixels where only one renderer hits, %
    std::optional<double> max_id_percent;      // pixels where both hit different surfaces, %
    std::optional<double> max_dz_p99_relative; // p99 |dZ| / scene extent
    std::optional<double> max_dz_ulps_p99;     // p99 |dZ - shift| in float spacings (dz_ulps)
    std::optional<double> max_normal_p99_deg;
    std::optional<double> min_psnr_db;
    std::optional<double> min_within_bound_percent; // same-surface hits within the bound, %

    // The floors for exact references (--floors), which the test suite holds the marcher to
    // on the canonical scenes (tests/CMakeLists.txt, validate_canonical_scenes_precise; README
    // "Validation against exact ray tracing"): mask disagreement <= 0.1 %, different-surface
    // hits <= 0.1 %, p99 |dZ| <= 1e-4 of the extent, p99 normal error <= 0.5 degrees. No
    // ulps limit: what a marcher should reach there is a research question, not a floor.
    static Thresholds floors();
    // Each limit set here, else `other`'s.
    Thresholds or_else(const Thresholds& other) const;

    bool any() const;
    // "mask disagreement <= 0.1 %, ..., p99 normal error <= 0.5°"; "none". A zero maximum
    // reads "no mask disagreement", a 100 % minimum "all same-surface hits within ...".
    std::string text() const;
    // The limits set here that judge the pair, by their to_json() names; none: "not judged",
    // neither passed nor failed.
    std::vector<std::string> judging(const Comparison& c) const;
    // Human-readable reasons the comparison fails; empty when it passes (or is not judged).
    std::vector<std::string> failures(const Comparison& c) const;
    nlohmann::json to_json() const;
};

// Two renderers of one scene compared (a before b in the run's renderer list).
struct PairResult {
    std::string a, b;
    Comparison cmp;
    std::vector<std::string> judged_by; // Thresholds::judging
    bool judged = false;                // by any limit
    std::vector<std::string> failures;
    // "not judged", "not judged (no common hits)", "pass" or "fail".
    std::string verdict() const;
};

// a and b compared, judged by `limits`.
PairResult judge_pair(std::string a, std::string b, const Comparison& c, const Thresholds& limits);

// Over several pairs: "fail" when one fails, "not judged" when no threshold applies to any
// ("not judged (no common hits)" when none has any), "pass" when every pair is judged and
// passes, and "pass (2 of 3 pairs judged)" between.
std::string verdict_of(const std::vector<PairResult>& pairs);

struct SceneResult {
    std::string scene; // path of the scene file
    std::string name;  // file stem, used for image names
    // Why the scene was not rendered (--skip-unsupported: a reference refuses it, in its
    // words); empty when it was. Such a scene has no pairs and no images.
    std::string skipped;
    int width = 0, height = 0;
    double extent = 1.0;              // scene_extent()
    std::vector<std::string> methods; // per renderer, in the run's order (references.h)
    std::string isosurfaces;          // the surfaces POV-Ray renders as isosurfaces, if any
    std::vector<double> seconds;      // per renderer, in the run's order
    double mean_steps = 0.0;          // the marcher: SDF evaluations per ray while marching
    std::vector<PairResult> pairs;
    bool failed() const;
    // verdict_of its pairs; "not judged: <skipped>" for a scene not rendered.
    std::string verdict() const;
};

struct Run {
    std::string command, build, host;
    std::vector<std::string> renderers; // the marcher first, then the references
    nlohmann::json parameters;
    Thresholds given;    // on the command line
    bool floors = false; // --floors: Thresholds::floors() where none was given
    std::vector<SceneResult> scenes;

    // The limits the run applies: those given, and the floors where none was given.
    Thresholds applied() const;
    // Per applied limit, by its to_json() name: "given" or "floors".
    nlohmann::json sources() const;
    // The applied limits that judged at least one pair, with their sources: "mask
    // disagreement <= 0.1 % (floors), p99 |dZ| / extent <= 1e-12 (given)"; "none".
    std::string thresholds_text() const;
    // One line on the given limits that judged no pair, and why: "--max-dz-p99 does not apply
    // to pairs with Blender (meshes); --min-within-bound does"; empty when every given limit
    // judged a pair.
    std::string unapplied_text() const;
    // Over every scene's pairs: "fail", "not judged" (none judged), "pass", or "pass (2 of 3
    // pairs judged; 1 of 4 scenes not judged)".
    std::string verdict() const;
};

// Writes dir/summary.md and dir/summary.json (atomically). Images, named by write_report's
// conventions, are the caller's: <scene>_sheet.png and <scene>_mask_<reference>.png.
void write_report(const Run& run, const std::string& dir);

} // namespace validate
