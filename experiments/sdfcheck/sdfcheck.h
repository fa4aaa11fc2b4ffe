// sdfcheck: every distance function of marcher/sdf.h and marcher/csg.h against the true
// Euclidean distance to the surface it describes, on random points of a shell around that
// surface. This is the safety condition of sphere tracing: a value above the true distance
// (outside) lets a step jump through the surface; inside, |SDF| above the distance to the
// surface does the same when marching out.
//
// Function surfaces (scenes/README.md, "function") are checked as well, by function_check.h:
// their Lipschitz bounds against sampled gradients, their balls against the surface, their
// values against the true distance. `marchlab sdfcheck` runs this catalogue and the
// expression language's examples as function surfaces (catalogue.h); `marchlab sdfcheck
// --scene FILE` runs the function surfaces of those scene files instead, and nothing else.
//
// Truths, all in double at the very float point the SDF is evaluated at (independent of the
// formulas under test):
// - polyhedra (box, triangular prism, pyramid, a lone triangle): Embree's closest-point query
//   (rtcPointQuery) on reference/embree's exact mesh of the solid (make_solid); the callback
//   computes the closest point of each candidate triangle in double (Ericson, Real-Time
//   Collision Detection 5.1.5), so the truth is exact up to double rounding; the sign is
//   reference::contains.
// - quadrics and the plane: closed forms (sphere ||p| - r|; infinite cylinder |rho - r|; capped
//   cylinder: distance to the three segments of its meridian section, since the closest point of
//   a surface of revolution lies in the meridian plane through p; plane: (n.p - o) / |n|).
// - hard CSG of a box and a sphere: the exact distance to the result's boundary by enumerating
//   the critical points of the distance on the boundary's strata (see box_sphere_csg_distance).
//   No tessellation, so no tessellation error: exact up to double rounding.
// - smooth CSG (no closed-form surface): the distance to the zero set of the function itself,
//   found numerically (ZeroSetDistance): seeds on the zero set from a fine grid, refined by a
//   direction search with bisection. Every point it returns lies on the zero set, so it can
//   only over-state the distance; its accuracy is measured by running the same method on the
//   hard operations, whose exact truth is known (Result::truth_error). The same for the
//   procedural leaves as compile() emits them: the displaced spheres divided by their Lipschitz
//   bounds (documented bounds) and the Mandelbulb's estimator times its step factor (an
//   estimate: reported with its SDF/true ratios, never failing).
//
// Errors are relative to max(|true distance|, Options::rel_floor): float32 evaluation at
// coordinates of order 1 rounds by ~1e-7 absolute, which near the surface would otherwise read
// as a large relative error although no marcher threshold (eps ~ 1e-4..1e-3) can see it.
//
// Function surfaces (function_check.h has the details): in the surface's local frame,
// 1. L (declared, or certified for "auto": marcher::compile's CompileReport) against the
//    largest sampled secant slope of f, evaluated in double by double_expression.h (not the
//    marcher's code), over random points of the ball and points on the zero set: a slope
//    above L (beyond Options::gradient_rel_tol, rounding) fails, "bound below the sampled
//    gradient: holes";
// 2. f on the ball's sphere: f <= 0 anywhere fails, "the ball cuts the surface (clipped)";
// 3. the marcher's value (marcher::evaluate on the surface compiled alone) against
//    ZeroSetDistance on the double f, by check() below: a Result row like the others.
//
// The pieces, one file each: sampling.h (the shell points and the counter-based randomness),
// mesh_distance.h (Embree's point queries, with reference/common/closest_point_on_triangle.h),
// csg_distance.h (exact hard CSG), zero_set_distance.h (the numeric zero-set search),
// double_expression.h (expressions in double), function_check.h (function surfaces),
// catalogue.h (the cases), report.h (the markdown report). This header holds what a caller
// needs: a case, its options and result.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sdfcheck {

// What a function's comment in marcher/ claims; None for reference rows that are not marcher
// code (the paper's formulas), which are reported but never fail the check.
enum class Claim { Exact, Bound, None };
enum class Verdict { Exact, Bound, Violation };
const char* to_string(Claim c);
const char* to_string(Verdict v);

struct Options {
    int samples = 10000; // points per function (all of them: ~15 s on 2 cores)
    double shell = 0.25; // points with |true distance| <= shell (objects are ~1 across)
    std::uint64_t seed = 1;
    double rel_tol = 1e-5; // exact: |SDF - true| <= rel_tol * max(|true|, rel_floor) everywhere
    // Denominator floor of the relative errors: float rounding (~1e-7) / 0.05 = 2e-6 < rel_tol.
    double rel_floor = 0.05;
    double ratio_min = 1e-3;      // mean SDF/true ratios use points with |true| >= this
    bool paper_formulas = true;   // also report the paper's triangular-prism formula (errata)
    bool truth_self_check = true; // measure the numeric zero-set truth against the exact one
    // Function surfaces (function_check.h): a sampled slope of f may exceed L by this share
    // before it fails (rounding only: float noise differenced over 2e-3 R), and the spacing of
    // the zero-set truth's seed grid is R / function_grid (0.01 for the unit ball, as
    // kZeroSetH).
    double gradient_rel_tol = 1e-4;
    int function_grid = 100;
    // The share of `samples` that a function surface's value row takes: its numeric truth is
    // the costly part (about 0.3 ms a point for the torus on one core, 10 ms for the gyroid
    // shell, whose sheets meet the unit sphere in creases that ZeroSetDistance polishes: 90 s
    // of a loaded 2-core machine for 10000 points, 18 s for this share).
    double function_value_share = 0.2;
};

struct Result {
    std::string name;         // the function, e.g. "sdBox" or "opSmoothUnion(box, sphere)"
    std::string parameters;   // its arguments, e.g. "b = (0.5, 0.35, 0.25)"
    std::string truth_method; // how the true distance was computed
    Claim documented = Claim::Exact;
    int samples = 0, outside = 0, inside = 0;
    // Over-estimate: SDF - true outside, |SDF| - |true| inside (sign(true) * (SDF - true)).
    double max_over_abs = 0.0, max_over_rel = 0.0;
    glm::dvec3 worst_point{0.0};    // where max_over_rel occurs
    double max_err_rel = 0.0;       // max |SDF - true| / max(|true|, floor): exactness
    double mean_ratio = 0.0;        // mean SDF / true over outside points (|true| >= ratio_min)
    double mean_ratio_inside = 0.0; // the same inside (1 = exact, < 1 = conservative)
    // SDF / true over the points with |true| >= ratio_min, both sides: how far from a bound
    // (ratio <= 1) a function is, for estimates such as the Mandelbulb's.
    double ratio_p01 = 0.0, ratio_median = 0.0, ratio_p99 = 0.0, ratio_max = 0.0;
    // share of those points that over-estimate beyond the tolerance (as max_over_rel)
    double ratio_over_share = 0.0;
    int sign_errors = 0; // points where SDF and true disagree in sign beyond the tolerance
    // Points where the SDF is NaN or +-inf: no bound, so a violation; left out of every
    // statistic above (std::max would drop a NaN silently). The first such point, in sample
    // order, and its value.
    int nonfinite = 0;
    glm::dvec3 nonfinite_point{0.0};
    double nonfinite_value = 0.0;
    // With Case::false_hit_eps > 0: points where |SDF| < that eps (the march stops there)
    // although |true| > 100 eps, and the farthest of them from the surface.
    int false_hits = 0;
    glm::dvec3 false_hit_point{0.0};
    double false_hit_distance = 0.0; // |true| there
    double truth_error = 0.0;        // estimated absolute accuracy of the truth
    double seconds = 0.0;
    Verdict verdict = Verdict::Exact;
    bool documented_ok = true; // verdict consistent with the documented class
    // Whether this row fails `marchlab sdfcheck`: documented exact or bound, yet over-estimates
    // by more than rel_tol relative or has sign errors.
    bool failed = false;
};

// One function to check. sdf is the function under test as the marcher evaluates it (float);
// truth the true signed distance (negative inside) to the surface it claims, in double.
// Samples are uniform in [lo, hi], kept when |shell_distance| <= Options::shell (shell_distance
// defaults to truth; a cheaper proxy whose surface is close to the true one may be given).
struct Case {
    std::string name, parameters, truth_method;
    Claim documented = Claim::Exact;
    std::function<float(glm::vec3)> sdf;
    std::function<double(glm::dvec3)> truth;
    std::function<double(glm::dvec3)> shell_distance;
    glm::dvec3 lo{-1.0}, hi{1.0};
    double truth_error = 1e-12;
    // Points to sample, as a share of Options::samples: below 1 where each truth query is
    // costly (the Mandelbulb's fractal zero set).
    double sample_share = 1.0;
    // The march's hit threshold, when > 0: a value below it far from the surface (|true| >
    // 100 times it) is a false hit, counted in Result::false_hits (not a verdict: it
    // under-estimates; function_check.h fails on it).
    double false_hit_eps = 0.0;
};

// Samples one case and measures it (in parallel; identical for any thread count).
Result check(const Case& c, const Options& o);

// Every primitive of sdf.h and every operator of csg.h (on a box and a sphere), plus, with
// Options::paper_formulas, the paper's prism formula. Smooth rows get truth_error from the
// self-check when Options::truth_self_check is set.
std::vector<Result> run_all(const Options& o);

} // namespace sdfcheck
