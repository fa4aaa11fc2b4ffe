// Writes a scene::Scene as a POV-Ray 3.7 scene file (SDL), for the POV-Ray reference.
//
// Coordinates. POV-Ray calls its world left-handed, but that is only a naming of its default
// camera (x right, y up, z into the screen) and of the visual sense of `rotate`: the matrices
// behind `rotate`, `scale` and `translate` are the ordinary ones (rotate <a,0,0> maps y to
// y cos a + z sin a, ...). So the file keeps marchlab's right-handed, y-up coordinates
// unchanged, every position, normal and rotation angle verbatim, and the camera is given as
// explicit vectors, from the scene's camera frame (u right, v up, w backward, reference/common/
// view.h):
//
//   location  lookfrom
//   direction -w
//   right     2 tan(vfov/2) (width/height) u     (vfov is vertical; POV's `angle` is not used)
//   up        2 tan(vfov/2) v
//
// POV-Ray's perspective ray through screen point (x, y) in [-1/2, 1/2]^2 is direction +
// x right + y up, which is then marchlab's ray exactly: no mirror, no handedness flip.
// tests/reference/render_povray_test.cpp checks this on an off-centre sphere against Embree.
//
// Geometry is exact: sphere, box, capped cylinder (`cylinder`), infinite cylinder (`quadric`
// x^2 + z^2 - r^2), plane (`plane { n, offset }`, whose inside dot(p, n) <= offset is the
// scene's solid), triangular prism and pyramid (intersections of their face planes); CSG
// natively (difference is first minus the rest, as in the scene format); transforms as
// `scale s rotate <x, y, z> translate t` (POV-Ray rotates about x, then y, then z, as the
// scene does). Smooth blends with k > 0, displaced spheres, the Mandelbulb, cloud materials
// and the normals material have no POV-Ray equivalent here and are refused (Unsupported,
// naming the node path).
//
// Shading. Per material: pigment kd; finish { diffuse 1, ambient ka la A / kd (A the scene's
// ambient colour, so that POV-Ray's pigment x ambient gives ka la A), phong = mean of ks,
// phong_size shininess }. Lights are parallel lights of colour `color intensity`.
// POV-Ray's diffuse (pigment x light x N.L) and phong (light x (R.E)^s) terms then match
// reference/common/view.cpp, with two approximations: a non-grey ks becomes its mean, and a kd
// channel of 0 becomes 1e-6 (so that ambient can still be expressed). The scene has no
// shadows: every object is `no_shadow` (not the lights `shadowless`, which in POV-Ray 3.7
// also loses their highlights). Flat materials are
// `finish { ambient 1 diffuse 0 }` under ambient_light 1. The sky background is a sky_sphere
// gradient along y, exactly lerp(horizon, zenith, (dir.y + 1) / 2); gamma is 1 throughout.
//
// Depth. After the scene the file computes every pixel-centre ray of marchlab's camera in
// POV-Ray's double-precision SDL (the same formula as reference/common/view.cpp) and writes
// what POV-Ray's trace() finds into a text file, one line per pixel, rows top to bottom:
//
//   <surface id> <t> <nx> <ny> <nz>     a hit: distance along the unit ray, outward normal
//   -1                                  a miss
//
// Each top-level surface is its own declared object and is traced separately; the nearest hit
// wins (ties to the earlier surface), which is both the scene's union and its id AOV.
#pragma once

#include "scenes/scene_desc.h"

#include <ostream>
#include <stdexcept>
#include <string>

namespace reference::povray {

// A scene (or part of one) that this exporter cannot express; the message names the node.
class Unsupported : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct SdlOptions {
    // File the trace() loop writes, relative to POV-Ray's working directory (which its I/O
    // security permits); empty: no loop, the scene alone.
    std::string trace_file = "trace.txt";
};

// Writes the whole scene (camera and image size from `s`). Throws Unsupported.
void write_sdl(const scene::Scene& s, std::ostream& out, const SdlOptions& opt = {});
std::string to_sdl(const scene::Scene& s, const SdlOptions& opt = {});

} // namespace reference::povray
