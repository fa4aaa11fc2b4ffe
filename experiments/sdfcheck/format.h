// printf-style formatting into std::string for sdfcheck's case descriptions and report (a
// variadic sibling of text_file::fmt in experiments/common/format.h, which takes one number).
#pragma once

#include <glm/glm.hpp>

#include <cstdio>
#include <string>

namespace sdfcheck {

template <class... T>
std::string fmt(const char* f, T... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, f, args...);
    return buf;
}

// A point as "(x, y, z)" with %g.
inline std::string fmt3(glm::dvec3 v) {
    return fmt("(%g, %g, %g)", v.x, v.y, v.z);
}

} // namespace sdfcheck
