// Small text helpers of the reports and error messages.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace text_file {

// Numbers through a printf format, as a string (at most 511 characters): the tables of the
// reports and sdfcheck's case descriptions use it.
template <class... T>
std::string fmt(const char* format, T... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, format, args...);
    return buf;
}

// The items separated by ", " ("a, b, c") or another separator, for messages that list what
// failed.
inline std::string join(const std::vector<std::string>& items, const std::string& sep = ", ") {
    std::string list;
    for (size_t i = 0; i < items.size(); ++i) list += (i ? sep : "") + items[i];
    return list;
}

} // namespace text_file
