// The march options shared by every subcommand that runs the marcher (--preset, --eps, ...).
#pragma once

#include "marcher/march.h"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

struct MarchOptions {
    std::string preset = "precise";
    std::optional<float> eps, min_step, t_max, normal_h, omega;
    std::optional<bool> bounds, clip;
    std::optional<int> max_steps;

    // The preset with the given overrides applied.
    marcher::MarchParams params() const;
};

void add_march_options(CLI::App* cmd, MarchOptions& m);
