// The formatting of sdfcheck's case descriptions and report: experiments/common/format.h's fmt,
// and a point as "(x, y, z)".
#pragma once

#include "experiments/common/format.h"

#include <glm/glm.hpp>

#include <string>

namespace sdfcheck {

using text_file::fmt;

// A point as "(x, y, z)" with %g.
inline std::string fmt3(glm::dvec3 v) {
    return fmt("(%g, %g, %g)", v.x, v.y, v.z);
}

} // namespace sdfcheck
