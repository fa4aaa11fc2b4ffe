#include "experiments/speedup/ncu_profile.h"

#include "reference/common/run_program.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace speedup {
namespace {

constexpr const char* kBranch = "smsp__sass_average_branch_targets_threads_uniform.pct";
constexpr const char* kAchieved = "sm__warps_active.avg.pct_of_peak_sustained_active";
constexpr const char* kTheoretical = "sm__maximum_warps_per_active_cycle_pct";

// One line of ncu's CSV: every field double-quoted, quotes inside doubled.
std::vector<std::string> csv_fields(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                cur += '"', ++i;
            else if (c == '"')
                quoted = false;
            else
                cur += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            out.push_back(cur), cur.clear();
        } else if (c != '\r') {
            cur += c;
        }
    }
    out.push_back(cur);
    return out;
}

// "1,234.5" (ncu groups thousands) -> 1234.5; false if not a number.
bool to_number(std::string s, double& v) {
    s.erase(std::remove(s.begin(), s.end(), ','), s.end());
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return !s.empty() && end && *end == '\0';
}

// The first ncu error line, else the last non-empty line: why a run gave no metrics.
std::string reason(const std::string& output) {
    std::stringstream in(output);
    std::string last;
    for (std::string line; std::getline(in, line);) {
        if (line.find("==ERROR==") != std::string::npos) return line;
        if (!line.empty()) last = line;
    }
    return last.empty() ? "no output" : last;
}

} // namespace

std::string ncu_metric_list() {
    return std::string(kBranch) + "," + kAchieved + "," + kTheoretical;
}

NcuMetrics parse_ncu_csv(const std::string& text) {
    NcuMetrics m;
    std::stringstream in(text);
    int name_col = -1, value_col = -1;
    bool seen[3] = {false, false, false};
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] != '"') continue; // ==PROF== lines, the program's output
        const auto f = csv_fields(line);
        if (name_col < 0) {
            for (size_t i = 0; i < f.size(); ++i) {
                if (f[i] == "Metric Name") name_col = int(i);
                if (f[i] == "Metric Value") value_col = int(i);
            }
            continue;
        }
        if (value_col < 0 || int(f.size()) <= std::max(name_col, value_col)) continue;
        double v = 0.0;
        if (!to_number(f[size_t(value_col)], v)) continue;
        const std::string& name = f[size_t(name_col)];
        if (name == kBranch) m.branch_efficiency = v, seen[0] = true;
        if (name == kAchieved) m.achieved_occupancy = v, seen[1] = true;
        if (name == kTheoretical) m.theoretical_occupancy = v, seen[2] = true;
    }
    m.ok = seen[0] && seen[1] && seen[2];
    if (!m.ok) {
        const char* names[3] = {kBranch, kAchieved, kTheoretical};
        m.error = name_col < 0 ? "no CSV metric table in ncu's output" : "ncu did not report";
        for (int i = 0; i < 3; ++i)
            if (name_col >= 0 && !seen[i]) m.error += std::string(" ") + names[i];
    }
    return m;
}

NcuMetrics profile_render(const std::string& ncu, const std::string& marchlab_binary,
                          const std::vector<std::string>& args, int timeout_s) {
    std::vector<std::string> argv = {ncu,
                                     "--csv",
                                     "--metrics",
                                     ncu_metric_list(),
                                     "--kernel-name",
                                     "regex:render_kernel",
                                     "--launch-count",
                                     "1",
                                     marchlab_binary,
                                     "render"};
    argv.insert(argv.end(), args.begin(), args.end());
    const reference::ProgramResult r = reference::run_program(argv, timeout_s);
    if (r.timed_out) {
        NcuMetrics m;
        m.error = "ncu timed out after " + std::to_string(timeout_s) + " s";
        return m;
    }
    NcuMetrics m = parse_ncu_csv(r.output);
    if (!m.ok && r.status != 0)
        m.error = "ncu exited " + std::to_string(r.status) + ": " + reason(r.output);
    return m;
}

} // namespace speedup
