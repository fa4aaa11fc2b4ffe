// How far the marcher's camera rays are from the references' for the same pixel centres, and
// what that difference alone does to a hit's depth.
//
// The marcher traces float rays (marcher/camera.h: the pose rounded to float when the scene is
// compiled, the direction built and normalised in float); Embree and POV-Ray trace the double
// ray of the same pixel centre (reference/common/view.h). The two differ by a few float ulps,
// and a surface met at grazing incidence turns that into a large depth difference: boxes.json's
// ground plane toward the horizon, hit at t ~ 1e4 at an elevation of a few milliradians, moves
// by t * 6e-8 / tan(elevation), far more than the marcher's root finding errs. Subtracting
// that shift from the measured difference leaves the error of the marcher on its own ray
// (compare.h: dz_ulps, dz_ray_relative).
#pragma once

#include "scenes/scene_desc.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace validate {

// One pixel-centre ray: the marcher's float ray less the references' double ray (computed in
// double, so exact), and the double ray's direction.
struct RayRounding {
    glm::dvec3 delta_origin{0.0}, delta_dir{0.0};
    glm::dvec3 dir{0.0, 0.0, -1.0}; // unit
};

// Per pixel of a width x height image of the scene, row-major with y down (image::AovImage's
// order): the ray the marcher traces for the pixel centre at 1 sample per pixel, taken from
// its own code (the scene compiled, marcher::make_frame, marcher::pixel_ray), against
// reference::View::ray there. The camera pose does not depend on the compile options, so the
// scene is compiled without bounds or clipping. Throws std::invalid_argument for a size below
// 1, marcher::CompileError for a scene the marcher cannot compile.
std::vector<RayRounding> ray_rounding(const scene::Scene& s, int width, int height);

// The first-order change of the depth t of a hit on a surface with normal n when the ray moves
// from the double ray to the marcher's: -(n . delta_origin + t n . delta_dir) / (n . dir),
// the tangent plane's intersection moved (the curvature enters at second order, with the
// square of the few-ulp rounding). n may have any length and either sign. Nothing where n is
// zero or perpendicular to the ray (n . dir = 0: the ray runs along the surface).
std::optional<double> depth_shift(const RayRounding& r, glm::dvec3 n, double t);

// The spacing of floats at |z|: 2^(floor(log2 |z|) - 23) for a normal float, 2^-149 (the
// subnormals' spacing) below, zero included.
double float_spacing(double z);

} // namespace validate
