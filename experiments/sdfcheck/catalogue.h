// The cases run_all checks: every primitive of marcher/sdf.h, every operator of marcher/csg.h
// on one box and one sphere, the procedural leaves of marcher/sdf_procedural.h as compiled
// (perturbed sphere, Perlin sphere, Mandelbulb), and the paper's prism formula, each with the
// truth that fits it (sdfcheck.h lists which); and the expression language's examples as
// function surfaces (function_check.h).
#pragma once

#include "experiments/sdfcheck/csg_distance.h"
#include "experiments/sdfcheck/function_check.h"
#include "experiments/sdfcheck/sdfcheck.h"

#include <vector>

namespace sdfcheck {

constexpr double kZeroSetH = 0.01; // grid spacing of the zero-set seeds

// sdSphere, sdBox, sdTriPrism, sdCappedCylinder, sdPyramid, sdInfiniteCylinder, sdPlane and
// udTriangle, all documented exact: closed forms or Embree on the exact mesh.
std::vector<Case> primitive_cases(const Options& o);

// opUnion, opIntersection or opDifference of the box and the sphere, documented bounds (exact
// on one side only), against box_sphere_csg_distance.
Case hard_csg_case(CsgOp op, const Options& o);

// The smooth counterpart of hard_csg_case, documented a bound, against ZeroSetDistance on the
// function itself; shell points are taken about the hard operation's surface. truth_error is
// left for run_all's self-check to fill in.
Case smooth_csg_case(CsgOp op, const Options& o);

// The perturbed sphere as the marcher evaluates it (its raw value divided by the Lipschitz
// bound, the bounding sphere far away) against the distance to the raw function's zero set.
Case perturbed_sphere_case(const Options& o);

// The Perlin-displaced sphere as compile() emits it (raw value divided by the Lipschitz bound,
// the bounding sphere far away), against the distance to the raw function's zero set.
Case perlin_sphere_case(const Options& o);

// The Mandelbulb as compile() emits it (the distance estimator times its step factor) against
// the distance to the estimator's own zero set. Documented Claim::None: an estimate, not a
// bound; the row reports how far from a bound it is (Result's ratio quantiles), never failing.
Case mandelbulb_case(const Options& o);

// The paper's triangular-prism formula (2.2.3) with its centre at and off the origin, and
// Inigo Quilez's bound it came from; documented Claim::None (reported, never failing).
std::vector<Case> paper_cases(const Options& o);

// The examples of scenes/README.md's expression language that are distances (torus, rounded
// box, gyroid shell, capsule; the displaced sphere is tests/data/function_scene.json's), their
// text verbatim, with "lipschitz": "auto" over balls that hold them with a margin (radii 1.3,
// 0.8, 1.1, 0.9, as tests/marcher/expr_lipschitz_test.cpp certifies them), each compiled, so
// certified (about 2 s, most of it the rounded box's whole box budget). Named
// "scenes/README.md: torus" and so on. The scene alone (uncompiled, cheap) is
// readme_function_scene().
scene::Scene readme_function_scene();
std::vector<FunctionCase> readme_function_cases();

} // namespace sdfcheck
