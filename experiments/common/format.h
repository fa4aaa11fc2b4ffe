// One number through a printf format, as a string: the tables of the reports use it.
#pragma once

#include <cstdio>
#include <string>

namespace text_file {

inline std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

} // namespace text_file
