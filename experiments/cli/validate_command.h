// `marchlab validate SCENE...`: the marcher against its references (Embree by default; POV-Ray,
// Blender), per pixel, with verdicts only where thresholds (or --floors) judge.
#pragma once

#include "experiments/cli/command.h"

#include <CLI/CLI.hpp>

void add_validate_command(CLI::App& app, const Invocation& inv);
