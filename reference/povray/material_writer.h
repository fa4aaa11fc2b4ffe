// The scene's materials as declared POV-Ray textures, `#declare ML_Material<i> = texture {..}`,
// for sdl_writer.h.
//
// Per diffuse material: pigment kd; finish { diffuse 1, ambient ka la A / kd (A the scene's
// ambient colour, so that POV-Ray's pigment x ambient gives ka la A), phong = mean of ks,
// phong_size shininess }. POV-Ray's diffuse (pigment x light x N.L) and phong (light x (R.E)^s)
// terms then match reference/common/view.cpp under sdl_writer.h's parallel lights of colour
// `color intensity`, with two approximations: a non-grey ks becomes its mean, and a kd channel
// of 0 becomes 1e-6 (so that ambient can still be expressed). Flat materials are
// `finish { ambient 1 diffuse 0 }` under ambient_light 1, and so is the normals material,
// (N + 1) / 2, whose pigment averages three `slope` patterns, one per world axis, each through
// a colour map that undoes the pattern's angle scale (1 - angle / pi, measured) to within 4e-5
// (POV-Ray takes slope directions in world space however the object turns, also measured).
// Cloud materials have no equivalent: they are declared as nothing, and refused at the leaves
// that use them.
#pragma once

#include "scenes/scene_desc.h"

#include <ostream>

namespace reference::povray {

// The normals material's colour maps (when a normals material exists), then one declared
// texture per representable material.
void write_materials(const scene::Scene& s, std::ostream& out);

// Throws Unsupported, naming the leaf, where `material` (an index into s.materials) has no
// declared texture.
void require_texture(const scene::Scene& s, const scene::Node& leaf, int material);

} // namespace reference::povray
