// `marchlab speedup [SCENE] --out DIR`: the paper's Table 1 (GPU kernel time per resolution and
// thread block against the serial and parallel CPU marcher, with branch efficiency and
// occupancy from Nsight Compute where it is installed) and the FP32 work analysis.
#pragma once

#include "experiments/cli/command.h"

#include <CLI/CLI.hpp>

void add_speedup_command(CLI::App& app, const Invocation& inv);
