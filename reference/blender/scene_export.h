// Writes a scene::Scene as the file that reference/blender/build_scene.py builds in Blender:
// JSON ("marchlab-blender-scene", version 1) in marchlab's own right-handed, y-up world; the
// script makes the one change of axes to Blender's z-up world, (x, y, z) -> (x, -z, y).
//
// What it holds: the image settings; the camera frame (origin, u, v, w) and vertical fov; the
// background; every material resolved to the shading model's constants (flat colour, normals,
// or Phong with the ambient term ka la A premultiplied); the lights (unit direction toward the
// light, radiance colour x intensity); and the surfaces as CSG trees whose leaves are meshes
// with their world matrix (row-major 4x4, local -> world), material index and node path.
//
// Tessellation, stated here because it is the one error Blender adds:
//   sphere             UV sphere, `sphere_segments` x `sphere_rings`, vertices on the sphere
//                      (the mesh is inscribed: it lies inside the true surface)
//   capped cylinder    inscribed prism with `cylinder_segments` sides, exact flat caps
//   infinite cylinder  the same, cut `far` beyond the camera's foot on the axis, both ways
//   plane              a slab 2 `far` wide around the camera's foot on the plane, `far` deep
// Cylinder sides are cut into bands at most `band_length` long and a plane's slab top into a
// grid of `plane_cells`^2 squares: Cycles intersects rays with triangles in float, and the
// depth on a triangle hundreds of units long is off by up to 1e-2 (measured); on these it
// is not.
//   box, prism,        exact polyhedra
//   pyramid
// CSG is Blender's Boolean modifier (exact solver); difference is the first child minus the
// others, as in the scene format. Refused (Unsupported, naming the node): smooth blends with
// k > 0, displaced spheres, the Mandelbulb, function surfaces and cloud materials.
//
// Each surface's `deviation` is an upper bound on how far its mesh lies from the true surface:
// the largest distance between a face's plane and the curved surface its vertices lie on,
// computed face band by face band, times the scale. A ray meeting the surface at incidence
// cos(theta) to its normal then meets the mesh within deviation / |cos(theta)| of the true hit.
#pragma once

#include "scenes/scene_desc.h"

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <vector>

namespace reference::blender {

// A scene (or part of one) that Blender cannot be given; the message names the node.
class Unsupported : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Tessellation {
    int sphere_segments = 256; // around the sphere's axis
    int sphere_rings = 128;    // pole to pole
    int cylinder_segments = 256;
    double band_length = 1.0; // cylinders' sides are cut into bands at most this long
    int plane_cells = 200;    // a plane's slab top is a grid of this many squares a side
};

struct ExportOptions {
    Tessellation tessellation;
    double far = 1000.0; // how far planes and infinite cylinders reach from the camera
};

struct Export {
    nlohmann::json scene;
    std::vector<double> deviation; // per top-level surface, world units
};

// Throws Unsupported.
Export export_scene(const scene::Scene& s, const ExportOptions& opt = {});

// The largest distance from a UV sphere mesh (radius 1, vertices on the sphere) to the sphere,
// and from an inscribed regular polygon with n sides to its unit circle.
double uv_sphere_deviation(int segments, int rings);
double polygon_deviation(int sides);

} // namespace reference::blender
