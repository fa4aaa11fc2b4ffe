// `marchlab sdfcheck`: every distance function of marcher/ against the true distance to its
// surface (experiments/sdfcheck), and function surfaces (the README's examples, or with
// --scene FILE those of scene files only), one line per function and a markdown report; fails
// when a function documented exact or bound over-estimates the distance, or a function
// surface's bound is below its sampled gradient or its ball cuts it.
#pragma once

#include "experiments/cli/command.h"

#include <CLI/CLI.hpp>

void add_sdfcheck_command(CLI::App& app, const Invocation& inv);
