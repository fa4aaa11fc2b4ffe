#include "experiments/speedup/run_process.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace speedup {
namespace {

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'')
            q.append("'\\''"); // close, an escaped quote, reopen
        else
            q.push_back(c);
    }
    q.push_back('\'');
    return q;
}

} // namespace

ProcessResult run_process(const std::vector<std::string>& argv, int timeout_s) {
    std::string cmd = "timeout -k 5 ";
    cmd.append(std::to_string(timeout_s));
    for (const auto& a : argv) cmd.append(" ").append(shell_quote(a));
    cmd.append(" 2>&1");
    ProcessResult r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) {
        r.output = "cannot start: " + cmd;
        return r;
    }
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.output.append(buf, n);
    const int raw = ::pclose(pipe);
    if (WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
    r.timed_out = r.status == 124 || r.status == 137;
    return r;
}

std::string find_on_path(const std::string& name) {
    const char* path = std::getenv("PATH");
    if (!path) return "";
    std::stringstream dirs(path);
    for (std::string dir; std::getline(dirs, dir, ':');) {
        if (dir.empty()) continue;
        const std::filesystem::path p = std::filesystem::path(dir) / name;
        std::error_code ec;
        if (std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0)
            return p.string();
    }
    return "";
}

} // namespace speedup
