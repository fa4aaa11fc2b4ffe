// A top-level surface as exact POV-Ray objects, `#declare ML_Surface<i> = ...`, for
// sdl_writer.h (which writes as isosurfaces what has no exact form, isosurface_writer.h).
//
// Leaves: sphere, box, capped cylinder (`cylinder`), infinite cylinder (`quadric` x^2 + z^2 -
// r^2), plane (`plane { n, offset }`, whose inside dot(p, n) <= offset is the scene's solid),
// triangular prism and pyramid (intersections of their face planes), each with its material's
// declared texture (material_writer.h). CSG natively (difference is first minus the rest, as in
// the scene format; a one-operand node is that operand, as `object`); transforms as `scale s
// rotate <x, y, z> translate t`, whose matrices are the scene's (POV-Ray rotates about x, then
// y, then z, as the scene does; sdl_writer.h on handedness). Smooth blends are written as hard
// ones: the caller sends only subtrees without k > 0 blends, perturbed spheres or function
// surfaces here (needs_function, isosurface_writer.h: those become isosurfaces).
#pragma once

#include "scenes/scene_desc.h"

#include <cstddef>
#include <ostream>

namespace reference::povray {

// Writes s.surfaces[i]. Throws Unsupported, naming the node, for a leaf with no exact object
// (perturbed or Perlin sphere, Mandelbulb, function surface: "<path>: function has no analytic
// POV-Ray form") or a material with no texture.
void write_exact_surface(const scene::Scene& s, size_t i, std::ostream& out);

} // namespace reference::povray
