// `marchlab regress [--update]`: re-renders every scene in scenes/ at a small size and
// compares each with its golden image in results/golden/ (experiments/regress/golden.h);
// --update rewrites the golden images and their manifest instead.
#pragma once

#include "experiments/cli/command.h"

#include <CLI/CLI.hpp>

void add_regress_command(CLI::App& app, const Invocation& inv);
