#include "experiments/cli/march_options.h"

#include "experiments/cli/option_checks.h"

marcher::Preset MarchOptions::preset_with_overrides() const {
    marcher::Preset p = preset == "paper" ? marcher::paper_preset() : marcher::precise_preset();
    marcher::MarchParams& mp = p.march;
    if (eps) mp.eps = *eps;
    if (min_step) mp.min_step = *min_step;
    if (t_max) mp.t_max = *t_max;
    if (max_steps) mp.max_steps = *max_steps;
    if (normal_h) mp.normal_h = *normal_h;
    if (omega) mp.omega = *omega;
    if (bounds) p.compile.bounds = *bounds;
    if (clip) p.compile.clip = *clip;
    return p;
}

void add_march_options(CLI::App* cmd, MarchOptions& m) {
    cmd->add_option("--preset", m.preset,
                    "Compile options and march parameters: precise (eps 1e-5, min step 0, t_max "
                    "100, 1000 steps, "
                    "normal h 1e-4, omega 1.6, bounds and clipping on) or paper (eps = float "
                    "machine epsilon, "
                    "min step 1e-3, t_max "
                    "1000, no practical step cap, normal h 1e-3, omega 1, no bounds or clipping)")
        ->check(cli::one_of({"precise", "paper"}))
        ->capture_default_str();
    cmd->add_option("--eps", m.eps, "Hit threshold: a hit when d < eps (overrides the preset)")
        ->transform(cli::positive_number());
    cmd->add_option("--min-step", m.min_step, "Smallest step along the ray (overrides the preset)")
        ->transform(cli::non_negative_number());
    cmd->add_option("--t-max", m.t_max, "Largest distance along the ray (overrides the preset)")
        ->transform(cli::positive_number());
    cmd->add_option("--max-steps", m.max_steps,
                    "Most SDF evaluations per ray (overrides the preset)")
        ->transform(cli::int_range(1, 1 << 30));
    cmd->add_option("--normal-h", m.normal_h,
                    "Central-difference step for normals (overrides the preset)")
        ->transform(cli::positive_number());
    cmd->add_option("--omega", m.omega,
                    "Over-relaxation factor in [1, 2): steps of omega d, falling back to plain "
                    "steps where consecutive unbounding spheres stop overlapping (overrides the "
                    "preset; 1 is plain sphere tracing)")
        ->transform(cli::number_range(1.0, 1.99));
    // Callbacks rather than "!" flags: CLI11 would store false when neither is given.
    cmd->add_flag_callback(
        "--bounds", [&m] { m.bounds = true; },
        "Skip costly subtrees where their bounding sphere shows they cannot be "
        "the nearest (overrides the preset)");
    cmd->add_flag_callback(
        "--no-bounds", [&m] { m.bounds = false; },
        "Evaluate every subtree at every point (overrides the preset)");
    cmd->add_flag_callback(
        "--clip", [&m] { m.clip = true; },
        "March each ray only where it meets the surfaces' bounding regions "
        "(overrides the preset)");
    cmd->add_flag_callback(
        "--no-clip", [&m] { m.clip = false; }, "March each ray from t = 0 (overrides the preset)");
}
