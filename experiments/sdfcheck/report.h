// The markdown report of `marchlab sdfcheck` (results/sdfcheck.md): the command, build, host and
// parameters it ran with, one table row per function, its parameters and truth, and the
// definitions of the columns. Function surfaces (function_check.h) add their value rows to
// the same tables, and a table of their own: sampled gradient against L, the ball's sphere.
#pragma once

#include "experiments/sdfcheck/function_check.h"
#include "experiments/sdfcheck/sdfcheck.h"

#include <string>
#include <vector>

namespace sdfcheck {

struct Provenance {
    std::string command, build, host; // build: run_info::build_json().dump()
    Options options;
    double seconds = 0.0;
};
std::string to_markdown(const std::vector<Result>& results,
                        const std::vector<FunctionResult>& functions, const Provenance& p);
inline std::string to_markdown(const std::vector<Result>& results, const Provenance& p) {
    return to_markdown(results, {}, p);
}

} // namespace sdfcheck
