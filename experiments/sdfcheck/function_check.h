// sdfcheck's checks of function surfaces (scenes/README.md, "function"): the zero set of an
// expression f over the local point, which the marcher steps by f / L inside the ball of
// radius R at the local origin (marcher/eval.h, Op::Function). Three claims make that safe,
// and each is checked here, in the surface's local frame (the node's transform is a
// similarity: it scales values and distances alike and changes no ratio):
//
// 1. L bounds |grad f| over the ball (declared in the file, or certified for "auto" by
//    marcher/expr_lipschitz.h; L is taken from marcher::compile's CompileReport, so it is the
//    very number the marcher divides by). Sampled by secant slopes of f in double
//    (double_expression.h, independent of the marcher's code): at each sample point p the
//    gradient g is taken by central differences of step h = 1e-3 R, and the slope reported
//    is |f(p + h u) - f(p - h u)| / (2 h) along u = g / |g|. A secant slope between two points
//    of the (convex) ball never exceeds the Lipschitz constant there, so a sampled slope above
//    L proves L too small, kinks included; the norm of the three axis differences, in
//    contrast, can exceed it near a kink (up to sqrt(3/2) times for a 1-Lipschitz function
//    taking +-h/sqrt 2 at the six points p +- h e_i), and the rounded box has kinks. At a
//    smooth point the slope is |grad f| less O(h^2). Points: Options::samples uniform in the
//    ball of radius R - h (so every difference stays inside it), as many projected onto the
//    zero set by Newton steps on those gradients (where sphere tracing stops), and the 8
//    steepest of them polished by a compass search (steps 1e-2 R down to 1e-6 R). The sampled
//    maximum above L (1 + Options::gradient_rel_tol) fails: "bound below the sampled
//    gradient: holes". The tolerance covers rounding only (double rounding is ~1e-13 at this
//    step; float noise, ~1e-7 absolute over 2 h = 2e-3 R, ~1e-4 for R ~ 1); the differencing
//    error can only lower a secant slope.
// 2. The ball contains the surface: f > 0 on its sphere |p| = R. Options::samples points
//    uniform on the sphere, the 8 lowest polished by a compass search over the sphere; any
//    f <= 0 fails: "the ball cuts the surface (clipped)", naming the point; a NaN f fails as
//    "f is NaN at (point) on the ball's sphere" (not a cut: NaN compares false with 0, and the
//    search takes it for the lowest value). The least f / L
//    found is reported as the margin (with a valid L the surface is at least that far
//    inside the sphere).
// 3. The marcher's value (marcher::evaluate on a Program compiled from the surface alone, in
//    float; marcher/eval.h, Op::Function): with far = |p| - R and q = R p / |p|, f(p) / L in
//    the ball, max(far, f(q) / L (1 - far / (0.1 R))) in the shell 0 < far <= 0.1 R (f(q) / L
//    fades out, to 0 at 0.1 R), far beyond; it never exceeds the true distance to the
//    surface: sdfcheck.h's check() on shell points, documented a bound, against
//    ZeroSetDistance on the double f. The surface the marcher
//    draws is the boundary of {f <= 0} clipped to the ball, the zero set of
//    max(|p| - R, f(p)), so that is the function the truth is found on (it equals the zero
//    set of f where the ball contains the surface). Shell points are kept by
//    |max(|p| - R, f)| / max(L, 1) <= Options::shell, which every point of the true shell
//    passes where L is valid; Options::function_value_share of Options::samples of them, as
//    the numeric truth is the costly part. Its seeds lie on a grid of spacing
//    R / Options::function_grid. Besides an over-estimate ("over-estimates the distance to
//    the surface: holes"), the row fails on a value that is NaN or inf at a sample ("value
//    NaN (or inf) at (point)"; such points are left out of its statistics) and on false
//    hits: |value| below the precise preset's hit threshold eps (marcher/preset.h) where the
//    true distance exceeds 100 eps, for the march stops there as on the surface ("value
//    below the hit threshold (eps) at distance D from the surface: false hits"; a huge
//    declared L does this, its f / L ~ 0 all over the ball). An L or a slack L / sampled
//    maximum that is not finite fails as well.
//
// A surface fails when any of the three does; FunctionResult::reasons says which.
#pragma once

#include "experiments/sdfcheck/sdfcheck.h"
#include "marcher/program.h"
#include "scenes/scene_desc.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sdfcheck {

// One function surface to check, compiled.
struct FunctionCase {
    std::string name; // "<file>: <json path>", how the report and the CLI name it
    std::string file; // the scene file (scene::Scene::source)
    std::string path; // the node's JSON path in it
    scene::FunctionSurface surface;
    std::uint32_t noise_seed = 0; // the scene's, for noise()
    float lipschitz = 0.0f;       // the L the marcher divides f by
    bool certified = false;       // "auto": certified by compile; else declared
    std::string certificate;      // certified: compile's line (bound, sampled, boxes)
    // The surface alone (identity transform), compiled without bounds or clipping: its one
    // leaf is the surface as the marcher evaluates it.
    std::shared_ptr<const marcher::Program> program;
};

struct FunctionResult {
    std::string name, sdf;
    double radius = 0.0, lipschitz = 0.0;
    bool certified = false;
    std::string certificate;
    // 1. gradient
    int ball_samples = 0, zero_set_samples = 0;
    double gradient_max = 0.0; // the largest sampled secant slope (inf where f is not finite)
    glm::dvec3 gradient_point{0.0};
    double slack = 0.0; // L / gradient_max
    bool gradient_failed = false;
    // 2. containment
    int sphere_samples = 0;
    double sphere_min = 0.0; // the least f found on |p| = R
    glm::dvec3 sphere_point{0.0};
    bool clipped = false;    // f <= 0 found on the sphere
    bool sphere_nan = false; // f NaN found there (sphere_point): not a cut, and no surface
    // 3. the marcher's value against the true distance (sdfcheck.h's row)
    Result distance;
    std::vector<std::string> reasons; // why it fails; empty when it passes
    bool failed = false;
    double seconds = 0.0;
};

// Every function surface of a loaded scene, CSG children included, in file order, each
// compiled alone (so "auto" is certified here). Throws marcher::CompileError where "auto"
// cannot be certified, naming the file and node.
std::vector<FunctionCase> function_cases(const scene::Scene& s);

// The three checks of one surface (in parallel; identical for any thread count).
FunctionResult check_function(const FunctionCase& c, const Options& o);

} // namespace sdfcheck
