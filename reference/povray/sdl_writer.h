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
// Geometry: each top-level surface is one declared object, `ML_Surface<i>`. Exact objects
// (csg_writer.h) by default (SdlOptions::Geometry::Analytic); a surface whose subtree holds a
// smooth blend with k > 0, a perturbed sphere or a function surface has no exact form and becomes
// one `isosurface` of the scene's SDF written as SDL functions (isosurface_writer.h; a function
// surface's expression by expression_writer.h). Geometry::Isosurface writes every top-level
// surface so, to check the function translation against the exact objects.
//
// Refused (Unsupported, naming the node path): the Perlin sphere and the Mandelbulb (neither an
// exact object nor an isosurface function here), function surfaces that call noise (the
// scene's Perlin noise; the message gives its column) or whose lipschitz is still "auto" (the
// caller resolves it to the certified bound first), and cloud materials.
//
// Shading. Materials are declared textures (material_writer.h). Lights are parallel lights of
// colour `color intensity`. The scene has no shadows: every object is `no_shadow` (not the
// lights `shadowless`, which in POV-Ray 3.7 also loses their highlights). The sky background
// is a sky_sphere gradient along y, exactly lerp(horizon, zenith, (dir.y + 1) / 2); gamma is 1
// throughout.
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

#include "reference/povray/unsupported.h"
#include "scenes/scene_desc.h"

#include <ostream>
#include <string>

namespace reference::povray {

struct SdlOptions {
    // Analytic: exact objects, and an isosurface for each top-level surface that has no exact
    // form (smooth blends, perturbed spheres, function surfaces). Isosurface: every top-level
    // surface as an isosurface, which checks the function translation against the exact objects.
    enum class Geometry { Analytic, Isosurface };

    // File the trace() loop writes, relative to POV-Ray's working directory (which its I/O
    // security permits); empty: no loop, the scene alone.
    std::string trace_file = "trace.txt";
    Geometry geometry = Geometry::Analytic;
};

// Writes the whole scene (camera and image size from `s`). Throws Unsupported.
void write_sdl(const scene::Scene& s, std::ostream& out, const SdlOptions& opt = {});
std::string to_sdl(const scene::Scene& s, const SdlOptions& opt = {});

} // namespace reference::povray
