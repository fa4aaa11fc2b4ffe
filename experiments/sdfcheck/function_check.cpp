#include "experiments/sdfcheck/function_check.h"

#include "experiments/sdfcheck/double_expression.h"
#include "experiments/sdfcheck/format.h"
#include "experiments/sdfcheck/sampling.h"
#include "experiments/sdfcheck/zero_set_distance.h"
#include "marcher/compile.h"
#include "marcher/eval.h"
#include "marcher/preset.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <variant>

namespace sdfcheck {
namespace {

using glm::dvec3;
using glm::vec3;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr int kPolished = 8; // sample points polished by compass searches, per point set

void collect(const scene::Node& n, std::vector<const scene::Node*>& out) {
    if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        for (const auto& c : csg->children) collect(c, out);
    } else if (std::holds_alternative<scene::FunctionSurface>(n.shape)) {
        out.push_back(&n);
    }
}

FunctionCase compile_case(const scene::Scene& s, const scene::Node& n) {
    scene::Scene one;
    one.source = s.source;
    one.noise_seed = s.noise_seed;
    one.materials = {scene::Material{"m", scene::FlatMaterial{}}};
    scene::Node leaf;
    leaf.shape = n.shape;
    leaf.material = 0;
    leaf.path = n.path;
    one.surfaces = {leaf};
    marcher::CompileReport report;
    FunctionCase c;
    c.program = marcher::compile(one, {.bounds = false, .clip = false}, &report);
    const marcher::FunctionReport& r = report.functions.at(0);
    c.name = s.source + ": " + n.path;
    c.file = s.source;
    c.path = n.path;
    c.surface = std::get<scene::FunctionSurface>(n.shape);
    c.noise_seed = s.noise_seed;
    c.lipschitz = r.lipschitz;
    c.certified = r.certified;
    c.certificate = r.certificate;
    return c;
}

// --- Slopes of f ---

dvec3 central_gradient(const DoubleExpression& f, dvec3 p, double h) {
    dvec3 g;
    for (int a = 0; a < 3; ++a) {
        dvec3 e(0.0);
        e[a] = h;
        g[a] = (f(p + e) - f(p - e)) / (2.0 * h);
    }
    return g;
}

// The secant slope across p along the central-difference gradient (function_check.h), +inf
// where f is not finite there.
double secant_slope(const DoubleExpression& f, dvec3 p, double h) {
    const dvec3 g = central_gradient(f, p, h);
    const double n = glm::length(g);
    if (!std::isfinite(n)) return kInf;
    if (n == 0.0) return 0.0;
    const dvec3 a = p + h * (g / n), b = p - h * (g / n);
    const double s = std::abs(f(a) - f(b)) / glm::length(a - b);
    return std::isfinite(s) ? s : kInf;
}

struct Point {
    double v = -kInf; // what the search maximises
    dvec3 p{0.0};
};

// A uniform point of the ball of radius r, from the counter-based hash: rejection from the
// cube, attempts j = 0, 1, ...
dvec3 ball_point(std::uint64_t seed, std::uint64_t key, std::uint64_t i, double r,
                 std::uint64_t& j) {
    for (;; ++j) {
        dvec3 q;
        for (int a = 0; a < 3; ++a) q[a] = 2.0 * uniform01(seed, key, i, j, a) - 1.0;
        if (glm::dot(q, q) <= 1.0) return r * q;
        if (j > 1000) return dvec3(0.0); // below 2^-1000 likely: never
    }
}

// Compass search that raises score(p) from `best`: move(p, k, step, q) makes the k-th of six
// moves of length `step` (false where it leaves the domain), the step halves when none helps,
// down to `min_step`.
template <class Score, class Move>
Point compass_max(Point best, double step, double min_step, Score&& score, Move&& move) {
    if (!std::isfinite(best.v)) return best;
    for (; step >= min_step; step *= 0.5) {
        for (int moves = 0; moves < 64; ++moves) {
            Point next = best;
            for (int k = 0; k < 6; ++k) {
                dvec3 q;
                if (!move(best.p, k, step, q)) continue;
                const double v = score(q);
                if (v > next.v) next = {v, q};
            }
            if (!(next.v > best.v)) break;
            best = next;
        }
    }
    return best;
}

// The kPolished highest points of `pts`, each improved by compass_max.
template <class Score, class Move>
Point polish_top(std::vector<Point> pts, double step, double min_step, Score&& score, Move&& move) {
    const size_t k = std::min(pts.size(), size_t(kPolished));
    std::partial_sort(pts.begin(), pts.begin() + k, pts.end(),
                      [](const Point& a, const Point& b) { return a.v > b.v; });
    std::vector<Point> out(k);
    tbb::parallel_for(size_t(0), k,
                      [&](size_t i) { out[i] = compass_max(pts[i], step, min_step, score, move); });
    Point best = out.front();
    for (const Point& p : out)
        if (p.v > best.v) best = p;
    return best;
}

void check_gradient(const FunctionCase& c, const DoubleExpression& f, const Options& o,
                    FunctionResult& r) {
    const double R = c.surface.bound_radius, h = 1e-3 * R, inner = R - h;
    const int n = std::max(o.samples, 1);
    // Random points of the ball, and as many on the zero set (Newton steps from random
    // points; a start whose steps leave the ball or stall is redrawn, at most 8 times).
    std::vector<Point> ball(static_cast<size_t>(n)), zero(static_cast<size_t>(n));
    std::vector<char> on_zero(static_cast<size_t>(n), 0);
    const std::uint64_t kb = name_key(c.name + "|ball"), kz = name_key(c.name + "|zero set");
    tbb::parallel_for(0, n, [&](int i) {
        std::uint64_t j = 0;
        const dvec3 p = ball_point(o.seed, kb, std::uint64_t(i), inner, j);
        ball[size_t(i)] = {secant_slope(f, p, h), p};
        j = 0;
        for (int attempt = 0; attempt < 8; ++attempt, ++j) {
            dvec3 q = ball_point(o.seed, kz, std::uint64_t(i), inner, j);
            bool ok = false;
            for (int it = 0; it < 50; ++it) {
                const double v = f(q);
                if (!std::isfinite(v)) break;
                if (std::abs(v) <= 1e-6 * R) { // near enough: slopes are taken over 2e-3 R
                    ok = true;
                    break;
                }
                const dvec3 g = central_gradient(f, q, h);
                const double gg = glm::dot(g, g);
                if (!(gg > 0.0) || !std::isfinite(gg)) break;
                q -= (v / gg) * g;
                if (glm::length(q) > inner) break;
            }
            if (ok) {
                zero[size_t(i)] = {secant_slope(f, q, h), q};
                on_zero[size_t(i)] = 1;
                return;
            }
        }
    });
    std::vector<Point> all = ball;
    for (int i = 0; i < n; ++i)
        if (on_zero[size_t(i)]) all.push_back(zero[size_t(i)]);
    r.ball_samples = n;
    r.zero_set_samples = int(all.size()) - n;
    const auto move = [inner](dvec3 p, int k, double step, dvec3& q) {
        q = p;
        q[k / 2] += k % 2 ? -step : step;
        return glm::length(q) <= inner;
    };
    const Point best = polish_top(
        all, 1e-2 * R, 1e-6 * R, [&](dvec3 p) { return secant_slope(f, p, h); }, move);
    r.gradient_max = best.v;
    r.gradient_point = best.p;
    r.slack = r.gradient_max > 0.0 ? r.lipschitz / r.gradient_max : kInf;
    r.gradient_failed = !(r.gradient_max <= r.lipschitz * (1.0 + o.gradient_rel_tol));
}

void check_containment(const FunctionCase& c, const DoubleExpression& f, const Options& o,
                       FunctionResult& r) {
    const double R = c.surface.bound_radius;
    const int n = std::max(o.samples, 1);
    // The search minimises f, so it maximises -f; NaN counts as the worst (it fails, as NaN,
    // not as a cut: only f <= 0 cuts).
    const auto score = [&](dvec3 p) {
        const double v = f(p);
        return std::isnan(v) ? kInf : -v;
    };
    std::vector<Point> pts(static_cast<size_t>(n));
    const std::uint64_t key = name_key(c.name + "|sphere");
    tbb::parallel_for(0, n, [&](int i) {
        const double z = 1.0 - 2.0 * uniform01(o.seed, key, std::uint64_t(i), 0, 0);
        const double phi = 2.0 * kPi * uniform01(o.seed, key, std::uint64_t(i), 0, 1);
        const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
        const dvec3 p = R * dvec3(rho * std::cos(phi), rho * std::sin(phi), z);
        pts[size_t(i)] = {score(p), p};
    });
    // Moves along the sphere: a step along one of two tangents, back onto the sphere.
    const auto move = [R](dvec3 p, int k, double step, dvec3& q) {
        if (k >= 4) return false;
        const dvec3 u = p / glm::length(p);
        const dvec3 a = std::abs(u.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
        const dvec3 t1 = glm::normalize(glm::cross(u, a)), t2 = glm::cross(u, t1);
        q = p + (k % 2 ? -step : step) * (k / 2 ? t2 : t1);
        q *= R / glm::length(q);
        return true;
    };
    const Point best = polish_top(pts, 5e-2 * R, 1e-6 * R, score, move);
    r.sphere_samples = n;
    r.sphere_point = best.p;
    r.sphere_min = f(best.p);
    r.sphere_nan = std::isnan(r.sphere_min);
    r.clipped = r.sphere_min <= 0.0;
}

void check_distance(const FunctionCase& c, std::shared_ptr<const DoubleExpression> f,
                    const Options& o, FunctionResult& r) {
    const double R = c.surface.bound_radius, L = c.lipschitz;
    const double h = R / std::max(o.function_grid, 1);
    // The surface the marcher draws: the boundary of {f <= 0} clipped to the ball.
    const auto drawn = [f, R](dvec3 p) { return std::max(glm::length(p) - R, (*f)(p)); };
    Case d;
    d.name = "function " + c.name;
    d.parameters = "sdf = \"" + c.surface.sdf + "\"" + fmt(", R = %g, L = %g ", R, L) +
                   (c.certified ? "(certified)" : "(declared)");
    d.truth_method = fmt("numeric distance to the zero set of max(|p| - R, f), f in double "
                         "(ZeroSetDistance, grid h = R / %d); shell points by "
                         "|max(|p| - R, f)| / max(L, 1)",
                         o.function_grid);
    d.documented = Claim::Bound;
    const auto prog = c.program;
    d.sdf = [prog](vec3 p) { return marcher::evaluate(*prog, p).d; };
    d.lo = dvec3(-(R + o.shell)), d.hi = dvec3(R + o.shell);
    d.truth_error = std::nan("");
    d.sample_share = o.function_value_share;
    d.false_hit_eps = double(marcher::precise_preset().march.eps);
    // The seeds need only cover the zero set, which lies in the ball.
    auto zs = std::make_shared<ZeroSetDistance>([drawn](vec3 p) { return to_float(drawn(p)); },
                                                dvec3(-R), dvec3(R), h);
    if (zs->seed_count() == 0) {
        r.distance.name = d.name, r.distance.parameters = d.parameters;
        r.distance.truth_method = d.truth_method;
        r.distance.documented = Claim::Bound;
        r.reasons.push_back(fmt("no zero set in the ball (f > 0 at every point of the grid, "
                                "h = %g): the surface is empty",
                                h));
        return;
    }
    d.truth = [zs](dvec3 p) { return (*zs)(p); };
    d.shell_distance = [drawn, L](dvec3 p) { return drawn(p) / std::max(L, 1.0); };
    try {
        r.distance = check(d, o);
    } catch (const std::runtime_error& e) {
        // No shell point in 100000 tries (a declared L far below the gradient shrinks the
        // proxy's shell), or a query the zero-set search could not refine.
        r.distance.name = d.name, r.distance.parameters = d.parameters;
        r.distance.truth_method = d.truth_method;
        r.distance.documented = Claim::Bound;
        r.reasons.push_back(std::string("the value could not be checked: ") + e.what());
    }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

std::vector<FunctionCase> function_cases(const scene::Scene& s) {
    std::vector<const scene::Node*> nodes;
    for (const auto& n : s.surfaces) collect(n, nodes);
    std::vector<FunctionCase> out;
    for (const scene::Node* n : nodes) out.push_back(compile_case(s, *n));
    return out;
}

FunctionResult check_function(const FunctionCase& c, const Options& o) {
    const auto t0 = std::chrono::steady_clock::now();
    FunctionResult r;
    r.name = c.name, r.sdf = c.surface.sdf;
    r.radius = c.surface.bound_radius;
    r.lipschitz = c.lipschitz;
    r.certified = c.certified, r.certificate = c.certificate;
    const auto f = std::make_shared<const DoubleExpression>(c.surface.expression, c.noise_seed);
    check_gradient(c, *f, o, r);
    check_containment(c, *f, o, r);
    check_distance(c, f, o, r);
    const char* from = c.certified ? "certified" : "declared";
    if (r.gradient_failed && !std::isfinite(r.gradient_max))
        r.reasons.insert(r.reasons.begin(),
                         "bound below the sampled gradient: holes (f is not finite near p = " +
                             fmt3(r.gradient_point) +
                             fmt(", where no L = %.6g, %s, can hold)", r.lipschitz, from));
    else if (r.gradient_failed)
        r.reasons.insert(r.reasons.begin(),
                         "bound below the sampled gradient: holes (sampled max |grad f| " +
                             fmt("%.6g at p = ", r.gradient_max) + fmt3(r.gradient_point) +
                             fmt(" > L = %.6g, %s)", r.lipschitz, from));
    if (r.sphere_nan)
        r.reasons.push_back("f is NaN at " + fmt3(r.sphere_point) +
                            fmt(" on the ball's sphere |p| = R = %g", r.radius));
    if (r.clipped)
        r.reasons.push_back(
            "the ball cuts the surface (clipped): " + fmt("f = %.6g <= 0 at p = ", r.sphere_min) +
            fmt3(r.sphere_point) + fmt(" on |p| = R = %g", r.radius));
    if (!std::isfinite(r.lipschitz))
        r.reasons.push_back(fmt("L = %g, %s, is not finite: f / L says nothing of the distance",
                                r.lipschitz, from));
    else if (!std::isfinite(r.slack))
        r.reasons.push_back(fmt("the slack L / sampled max |grad f| = %g / %g is not finite: f "
                                "is flat where sampled, so L bounds nothing that was measured",
                                r.lipschitz, r.gradient_max));
    const Result& v = r.distance;
    if (v.nonfinite > 0)
        r.reasons.push_back(fmt("value %s at ", std::isnan(v.nonfinite_value) ? "NaN" : "inf") +
                            fmt3(v.nonfinite_point) +
                            fmt(" (the marcher's value is not finite at %d of %d samples)",
                                v.nonfinite, v.samples));
    if (v.false_hits > 0)
        r.reasons.push_back(
            fmt("value below the hit threshold (eps = %g) at distance %.3g from the surface: "
                "false hits (at p = ",
                double(marcher::precise_preset().march.eps), v.false_hit_distance) +
            fmt3(v.false_hit_point) + fmt(", %d of %d samples)", v.false_hits, v.samples));
    if (v.sign_errors > 0 || v.max_over_rel > o.rel_tol)
        r.reasons.push_back(
            "over-estimates the distance to the surface: holes (max over-estimate " +
            fmt("%.3g, %.3g relative, at p = ", r.distance.max_over_abs, r.distance.max_over_rel) +
            fmt3(r.distance.worst_point) + fmt(", %d sign errors)", r.distance.sign_errors));
    r.failed = !r.reasons.empty();
    r.seconds = seconds_since(t0);
    return r;
}

} // namespace sdfcheck
