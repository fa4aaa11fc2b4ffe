#include "experiments/cli/option_checks.h"

#include "experiments/cli/did_you_mean.h"
#include "experiments/common/format.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace cli {
namespace {

std::string show(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// v in decimal with every digit a double needs, for CLI11 to convert as this check read it
// (strtod takes hexadecimal, which CLI11's own conversion need not).
std::string exact(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// The whole of `s` as a number that a float holds: finite, within float's range, and not
// below its smallest normal unless zero (the march parameters are floats: 1e-50 would become
// an eps of 0, 1e39 an infinite t_max).
bool parse_number(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    v = std::strtod(s.c_str(), &end);
    const double a = std::abs(v);
    return *end == '\0' && errno == 0 && std::isfinite(v) &&
           a <= double(std::numeric_limits<float>::max()) &&
           (a == 0.0 || a >= double(std::numeric_limits<float>::min()));
}

std::string check_member(const std::string& value, const std::vector<std::string>& allowed) {
    for (const auto& a : allowed)
        if (value == a) return {};
    std::string msg = "expected one of " + text_file::join(allowed) + ", got '" + value + "'";
    const std::string near = closest_match(value, allowed);
    if (!near.empty()) msg += " (did you mean " + near + "?)";
    return msg;
}

} // namespace

CLI::Validator int_range(long long lo, long long hi) {
    const std::string what = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    return CLI::Validator(
        [lo, hi, what](std::string& s) -> std::string {
            char* end = nullptr;
            errno = 0;
            const long long v = std::strtoll(s.c_str(), &end, 10);
            if (s.empty() || *end != '\0' || errno != 0 || v < lo || v > hi)
                return "expected " + what + ", got '" + s + "'";
            s = std::to_string(v); // in decimal: CLI11 would read "010" as octal 8
            return {};
        },
        "from " + std::to_string(lo) + " to " + std::to_string(hi));
}

CLI::Validator number_range(double lo, double hi) {
    const std::string what = "a number from " + show(lo) + " to " + show(hi);
    return CLI::Validator(
        [lo, hi, what](std::string& s) -> std::string {
            double v = 0;
            if (!parse_number(s, v) || v < lo || v > hi)
                return "expected " + what + ", got '" + s + "'";
            s = exact(v);
            return {};
        },
        "from " + show(lo) + " to " + show(hi));
}

CLI::Validator positive_number() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!parse_number(s, v) || !(v > 0))
                return "expected a number > 0 (from 1.2e-38 to 3.4e+38), got '" + s + "'";
            s = exact(v);
            return {};
        },
        "> 0");
}

CLI::Validator non_negative_number() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!parse_number(s, v) || v < 0)
                return "expected a number >= 0 (0, or from 1.2e-38 to 3.4e+38), got '" + s + "'";
            s = exact(v);
            return {};
        },
        ">= 0");
}

CLI::Validator one_of(std::vector<std::string> allowed) {
    const std::string desc = "one of: " + text_file::join(allowed);
    return CLI::Validator(
        [allowed](std::string& s) -> std::string { return check_member(s, allowed); }, desc);
}

CLI::Validator list_of(std::vector<std::string> allowed) {
    const std::string desc = "comma-separated, each one of: " + text_file::join(allowed);
    return CLI::Validator(
        [allowed](std::string& s) -> std::string {
            size_t start = 0;
            while (true) {
                const size_t comma = s.find(',', start);
                const std::string item = s.substr(start, comma - start);
                const std::string err = check_member(item, allowed);
                if (!err.empty()) return err;
                if (comma == std::string::npos) return {};
                start = comma + 1;
            }
        },
        desc);
}

CLI::Validator block_size() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            int x = 0, y = 0;
            char tail = 0;
            if (std::sscanf(s.c_str(), "%dx%d%c", &x, &y, &tail) != 2 || x < 1 || y < 1 ||
                x > 1024 || y > 1024 || x * y > 1024)
                return "expected WxH with 1 to 1024 threads in all, e.g. 8x8, got '" + s + "'";
            return {};
        },
        "WxH");
}

} // namespace cli
