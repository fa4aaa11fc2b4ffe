#include "experiments/sdfcheck/sdfcheck.h"

#include "experiments/sdfcheck/catalogue.h"
#include "experiments/sdfcheck/sampling.h"
#include "experiments/sdfcheck/zero_set_distance.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace sdfcheck {
namespace {

using glm::dvec3;
using glm::vec3;
constexpr double kInf = std::numeric_limits<double>::infinity();

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

const char* to_string(Claim c) {
    switch (c) {
    case Claim::Exact:
        return "exact";
    case Claim::Bound:
        return "bound";
    default:
        return "-";
    }
}
const char* to_string(Verdict v) {
    switch (v) {
    case Verdict::Exact:
        return "exact";
    case Verdict::Bound:
        return "bound";
    default:
        return "violation";
    }
}

// --- Measuring one case ---

Result check(const Case& c, const Options& o) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<vec3> pts =
        sample_shell(c, o, std::max(1, int(std::lround(c.sample_share * o.samples))));
    const size_t n = pts.size();
    std::vector<double> truth(n), value(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        truth[i] = c.truth(dvec3(pts[i]));
        value[i] = double(c.sdf(pts[i]));
    });

    Result r;
    r.name = c.name, r.parameters = c.parameters, r.truth_method = c.truth_method;
    r.documented = c.documented;
    r.truth_error = c.truth_error;
    r.samples = int(n);
    r.max_over_abs = r.max_over_rel = -kInf;
    double sum_out = 0.0, sum_in = 0.0;
    int n_out = 0, n_in = 0;
    std::vector<double> ratios;
    int ratio_over = 0;
    for (size_t i = 0; i < n; ++i) {
        const double s = truth[i], f = value[i];
        if (!std::isfinite(f)) {
            if (r.nonfinite++ == 0) r.nonfinite_point = pts[i], r.nonfinite_value = f;
            continue;
        }
        if (c.false_hit_eps > 0.0 && std::abs(f) < c.false_hit_eps &&
            std::abs(s) > 100.0 * c.false_hit_eps) {
            ++r.false_hits;
            if (std::abs(s) > r.false_hit_distance)
                r.false_hit_distance = std::abs(s), r.false_hit_point = pts[i];
        }
        const double den = std::max(std::abs(s), o.rel_floor);
        (s >= 0.0 ? r.outside : r.inside) += 1;
        const double over = s >= 0.0 ? f - s : s - f;
        r.max_over_abs = std::max(r.max_over_abs, over);
        if (over / den > r.max_over_rel) r.max_over_rel = over / den, r.worst_point = pts[i];
        const double err = std::abs(f - s) / den;
        r.max_err_rel = std::max(r.max_err_rel, err);
        if (err > o.rel_tol && ((s > 0.0 && f < 0.0) || (s < 0.0 && f > 0.0))) ++r.sign_errors;
        if (s >= o.ratio_min) sum_out += f / s, ++n_out;
        if (s <= -o.ratio_min) sum_in += f / s, ++n_in;
        if (std::abs(s) >= o.ratio_min) {
            ratios.push_back(f / s);
            ratio_over += over / den > o.rel_tol;
        }
    }
    if (ratios.empty()) {
        r.ratio_p01 = r.ratio_median = r.ratio_p99 = r.ratio_max = std::nan("");
    } else {
        std::sort(ratios.begin(), ratios.end());
        const auto q = [&](double f) {
            return ratios[std::min(ratios.size() - 1, size_t(f * double(ratios.size())))];
        };
        r.ratio_p01 = q(0.01), r.ratio_median = q(0.5), r.ratio_p99 = q(0.99);
        r.ratio_max = ratios.back();
        r.ratio_over_share = double(ratio_over) / double(ratios.size());
    }
    r.mean_ratio = n_out ? sum_out / n_out : std::nan("");
    r.mean_ratio_inside = n_in ? sum_in / n_in : std::nan("");
    if (r.nonfinite > 0 || r.sign_errors > 0 || r.max_over_rel > o.rel_tol)
        r.verdict = Verdict::Violation;
    else if (r.max_err_rel <= o.rel_tol)
        r.verdict = Verdict::Exact;
    else
        r.verdict = Verdict::Bound;
    switch (c.documented) {
    case Claim::Exact:
        r.documented_ok = r.verdict == Verdict::Exact;
        break;
    case Claim::Bound:
        r.documented_ok = r.verdict != Verdict::Violation;
        break;
    default:
        r.documented_ok = true;
    }
    r.failed = c.documented != Claim::None && r.verdict == Verdict::Violation;
    r.seconds = seconds_since(t0);
    return r;
}

std::vector<Result> run_all(const Options& o) {
    std::vector<Result> out;
    for (const Case& c : primitive_cases(o)) out.push_back(check(c, o));
    const CsgOp ops[] = {CsgOp::Union, CsgOp::Intersection, CsgOp::Difference};
    for (CsgOp op : ops) out.push_back(check(hard_csg_case(op, o), o));

    // The numeric truth's accuracy: the same method on the hard operations, against the exact
    // truth, on a quarter of the sample count.
    double numeric_error = 0.0;
    if (o.truth_self_check) {
        for (CsgOp op : ops) {
            const Case hard = hard_csg_case(op, o);
            const ZeroSetDistance zs(hard.sdf, hard.lo, hard.hi, kZeroSetH);
            const std::vector<vec3> pts = sample_shell(hard, o, std::max(o.samples / 4, 1));
            std::vector<double> err(pts.size());
            tbb::parallel_for(size_t(0), pts.size(), [&](size_t i) {
                err[i] = std::abs(zs(dvec3(pts[i])) - hard.truth(dvec3(pts[i])));
            });
            for (double e : err) numeric_error = std::max(numeric_error, e);
        }
    }
    for (CsgOp op : ops) {
        Case c = smooth_csg_case(op, o);
        c.truth_error = o.truth_self_check ? numeric_error : std::nan("");
        out.push_back(check(c, o));
    }
    for (Case c : {perturbed_sphere_case(o), perlin_sphere_case(o), mandelbulb_case(o)}) {
        c.truth_error = o.truth_self_check ? numeric_error : std::nan("");
        out.push_back(check(c, o));
    }
    if (o.paper_formulas)
        for (const Case& c : paper_cases(o)) out.push_back(check(c, o));
    return out;
}

} // namespace sdfcheck
