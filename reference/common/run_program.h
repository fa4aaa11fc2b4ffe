// Runs an external program (the POV-Ray and Blender references, ncu) under a time limit, in a
// chosen working directory, and captures its combined stdout and stderr.
//
// It lives in reference/, which may not use experiments/; experiments/ (marchlab speedup's ncu
// and plot runs) uses it from here. The child runs as `timeout -k 5 LIMIT argv...`
// (coreutils): a hung program is sent SIGTERM at the limit and SIGKILL 5 s later, never
// waited for forever. Arguments are quoted for the shell, so paths with spaces are safe.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace reference {

// An external program (POV-Ray, Blender) was missing, failed, timed out or left unreadable
// results; the message starts with the program's name.
class ToolError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ProgramResult {
    int status = -1;        // exit status; -1 when it did not exit normally
    bool timed_out = false; // timeout(1) ended it (status 124, or 137 after SIGKILL)
    std::string output;     // stdout and stderr together
};

// Runs argv[0] (a name looked up on PATH, or a path) with the other arguments in `workdir`
// ("" = the current directory).
ProgramResult run_program(const std::vector<std::string>& argv, int timeout_s,
                          const std::string& workdir = "");

// The absolute path of an executable: `name` itself when it contains a '/', else its first
// match on PATH; "" when there is none.
std::string find_program(const std::string& name);

// The last non-empty line of a program's output, without trailing whitespace ("" if none),
// for one-line error messages.
std::string last_line(const std::string& output);

// An external renderer's run, with its errors in one line each (ToolError). `tool` is the
// program's Debian name ("povray"), which starts every message; `binary` what to run (the
// tool's name on PATH, or a path, as tests name stand-ins).
class Tool {
public:
    Tool(std::string tool, std::string binary)
        : tool_(std::move(tool)), binary_(std::move(binary)) {}

    // The executable's path. Throws "<tool>: not found on PATH (apt-get install <tool>)" or
    // "<tool>: <path> is not an executable file".
    std::string find() const;

    // Runs argv (argv[0] from find()) in workdir and returns its output. Throws "<tool>: timed
    // out after N s" or "<tool> exited with status N: <why(output)>".
    std::string run(const std::vector<std::string>& argv, int timeout_s, const std::string& workdir,
                    std::string (*why)(const std::string& output)) const;

private:
    std::string tool_, binary_;
};

} // namespace reference
