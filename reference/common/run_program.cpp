#include "reference/common/run_program.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

namespace reference {
namespace {

// Single quotes keep everything literal; a quote inside becomes '\''.
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

bool executable(const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

} // namespace

ProgramResult run_program(const std::vector<std::string>& argv, int timeout_s,
                          const std::string& workdir) {
    std::string cmd;
    if (!workdir.empty()) cmd.append("cd ").append(quoted(workdir)).append(" && ");
    cmd.append("exec timeout -k 5 ").append(std::to_string(timeout_s));
    for (const auto& a : argv) cmd.append(" ").append(quoted(a));
    cmd += " </dev/null 2>&1";

    ProgramResult r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) {
        r.output = "cannot start a shell for: " + cmd;
        return r;
    }
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.output.append(buf, n);
    const int raw = ::pclose(pipe);
    if (raw != -1 && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
    r.timed_out = r.status == 124 || r.status == 137;
    return r;
}

std::string find_program(const std::string& name) {
    if (name.empty()) return "";
    if (name.find('/') != std::string::npos)
        return executable(name) ? std::filesystem::absolute(name).string() : "";
    const char* path = std::getenv("PATH");
    if (!path) return "";
    const std::string dirs = path;
    for (size_t start = 0; start <= dirs.size();) {
        const size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::string dir = dirs.substr(start, end - start);
        if (!dir.empty() && executable(std::filesystem::path(dir) / name))
            return (std::filesystem::path(dir) / name).string();
        start = end + 1;
    }
    return "";
}

std::string last_line(const std::string& output) {
    size_t end = output.find_last_not_of(" \t\r\n");
    if (end == std::string::npos) return "";
    const size_t begin = output.rfind('\n', end);
    return output.substr(begin == std::string::npos ? 0 : begin + 1,
                         end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

std::string Tool::find() const {
    const std::string exe = find_program(binary_);
    if (!exe.empty()) return exe;
    if (binary_.find('/') != std::string::npos)
        throw ToolError(tool_ + ": " + binary_ + " is not an executable file");
    throw ToolError(tool_ + ": " + (binary_ == tool_ ? "" : binary_ + " ") +
                    "not found on PATH (apt-get install " + tool_ + ")");
}

std::string Tool::run(const std::vector<std::string>& argv, int timeout_s,
                      const std::string& workdir,
                      std::string (*why)(const std::string& output)) const {
    const ProgramResult r = run_program(argv, timeout_s, workdir);
    if (r.timed_out)
        throw ToolError(tool_ + ": timed out after " + std::to_string(timeout_s) + " s");
    if (r.status != 0)
        throw ToolError(tool_ + " exited with status " + std::to_string(r.status) + ": " +
                        why(r.output));
    return r.output;
}

} // namespace reference
