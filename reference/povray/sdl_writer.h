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
// Geometry, analytic (SdlOptions::Geometry::Analytic, the default): sphere, box, capped
// cylinder (`cylinder`), infinite cylinder (`quadric` x^2 + z^2 - r^2), plane (`plane { n,
// offset }`, whose inside dot(p, n) <= offset is the scene's solid), triangular prism and
// pyramid (intersections of their face planes); CSG natively (difference is first minus the
// rest, as in the scene format); transforms as `scale s rotate <x, y, z> translate t` (POV-Ray
// rotates about x, then y, then z, as the scene does). A top-level surface whose subtree holds
// a smooth blend with k > 0 or a perturbed sphere has no exact form and becomes one
// `isosurface`; Geometry::Isosurface writes every top-level surface so, to check the function
// translation against the exact objects.
//
// Isosurfaces. The function is the scene's SDF, written in SDL from scenes/scene_desc.h's
// closed forms (nothing comes from marcher/, which it judges; the formulas are the marcher's
// exact SDFs, so that smooth blends of them agree with it value for value):
//
//   - one declared function per node, `ML_F<surface>_<k> = function(x, y, z)`, in the node's
//     own frame, children before parents; a parent calls a child as s F(R^T (p - t) / s),
//     the coordinates written as affine forms of x, y, z (world = T Rz Ry Rx S local);
//   - leaves through shared helpers (`ML_Box`, `ML_Extrude`, `ML_Tri`, `ML_Pyr`, ...) declared
//     once: exact box, capped and infinite cylinder, plane, prism and pyramid (Inigo Quilez's
//     folds, as the marcher's), sphere, and the perturbed sphere d = |p| - r + A sin(phase +
//     f x) sin(phase + f y) sin(phase + f z) as the value the marcher gives it (scenes/
//     README.md): d / L with L = 1 + |A f| near the shell, |p| - (r + |A|) beyond 2|A| of
//     it, clamped in between (marcher/sdf_procedural.h's displaced_bound); the zero set is
//     d's, and inside a smooth blend the values are the marcher's;
//   - n-ary nodes as left folds, as the marcher's program evaluates them: min / max(a, -b, ..)
//     for hard CSG, ML_SMin(a, b, k) = min(a, b) - max(k - |a - b|, 0)^2 / (4k) for smooth
//     union, ML_SMax(a, b, k) = -smin(-a, -b) for smooth intersection, and ML_SMax(a, -b, k)
//     for smooth difference (marcher/csg.h's polynomial smooth min).
//
// `threshold 0`. `max_gradient 1`, a true bound: every leaf function is 1-Lipschitz (exact
// SDFs; the perturbed sphere's d / L, since |grad of the sine product| <= f), and min, max,
// the smooth min (its gradient a convex combination of its operands') and similarities keep
// that. (Raw d would need 1 + |A f|; 1 + sqrt(3) |A f| is looser still.) POV-Ray halves the ray
// interval until it is shorter than `accuracy`, 1e-7 of the scene's extent (the diagonal of
// the bounded surfaces' box), which keeps depths to about 1e-7 of it. `contained_by` is a box
// of {f <= 0}, derived from the tree (leaves exact, a smooth union grows its operands by k/4
// since smin >= min - k/4, a smooth intersection or difference stays inside the hard one),
// grown by 1e-3 of the extent. Unbounded solids (planes, infinite cylinders) are clipped by a
// cube around the camera of half side max(1000, 10 x the farthest bounded corner): every hit
// within 1000 of the camera (ten times the precise preset's t_max) is kept. An isosurface has
// one texture, so a subtree whose leaves carry two materials is refused, naming the leaf.
//
// Refused (Unsupported, naming the node path): the Perlin sphere and the Mandelbulb (neither
// an exact object nor an isosurface function here) and cloud materials.
//
// Shading. Per material: pigment kd; finish { diffuse 1, ambient ka la A / kd (A the scene's
// ambient colour, so that POV-Ray's pigment x ambient gives ka la A), phong = mean of ks,
// phong_size shininess }. Lights are parallel lights of colour `color intensity`.
// POV-Ray's diffuse (pigment x light x N.L) and phong (light x (R.E)^s) terms then match
// reference/common/view.cpp, with two approximations: a non-grey ks becomes its mean, and a kd
// channel of 0 becomes 1e-6 (so that ambient can still be expressed). The scene has no
// shadows: every object is `no_shadow` (not the lights `shadowless`, which in POV-Ray 3.7
// also loses their highlights). Flat materials are
// `finish { ambient 1 diffuse 0 }` under ambient_light 1, and so is the normals material,
// (N + 1) / 2, whose pigment averages three `slope` patterns, one per world axis, each through
// a colour map that undoes the pattern's angle scale (1 - angle / pi, measured) to within 4e-5
// (POV-Ray takes slope directions in world space however the object turns, also measured).
// The sky background is a sky_sphere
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
    // Analytic: exact objects, and an isosurface for each top-level surface that has no exact
    // form (smooth blends, perturbed spheres). Isosurface: every top-level surface as an
    // isosurface, which checks the function translation against the exact objects.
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
