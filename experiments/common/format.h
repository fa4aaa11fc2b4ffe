// Small text helpers of the reports and error messages.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace text_file {

// One number through a printf format, as a string: the tables of the reports use it.
inline std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

// The items separated by ", " ("a, b, c") or another separator, for messages that list what
// failed.
inline std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
    std::string list;
    for (const auto& i : items) list += (list.empty() ? "" : sep) + i;
    return list;
}

} // namespace text_file
