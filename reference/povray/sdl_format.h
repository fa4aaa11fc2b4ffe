// How the POV-Ray writer (sdl_writer.h) spells numbers, vectors and colours, and the names it
// declares, so that its parts (csg_writer.h, isosurface_writer.h, material_writer.h) agree.
#pragma once

#include <glm/glm.hpp>

#include <cstddef>
#include <string>

namespace reference::povray {

// "%.17g": enough digits that POV-Ray reads back the same double; 0 for -0.
std::string num(double x);
// "<x, y, z>", each through num().
std::string vec(glm::dvec3 v);
// "rgb <r, g, b>".
std::string rgb(glm::dvec3 c);

// The declared texture of scene material i, "ML_Material<i>".
std::string material_name(int i);
// The declared object of top-level surface i, "ML_Surface<i>", which the trace() loop traces.
std::string surface_name(size_t i);

} // namespace reference::povray
