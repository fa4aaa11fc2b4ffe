// Runs an external program (Nsight Compute, the plot script) under a time limit and captures
// its combined output. The arguments are quoted for the shell, so paths with spaces are safe.
#pragma once

#include <string>
#include <vector>

namespace speedup {

struct ProcessResult {
    int status = -1;        // exit status; 124 when the time limit ended it, -1 if it did not exit
    bool timed_out = false; // status 124 from timeout(1)
    std::string output;     // stdout and stderr together
};

// `timeout -k 5 LIMIT argv...` (coreutils), so a hung child is killed, not waited for.
ProcessResult run_process(const std::vector<std::string>& argv, int timeout_s);

// The absolute path of `name` on PATH, or "" if it is not there (or not executable).
std::string find_on_path(const std::string& name);

} // namespace speedup
