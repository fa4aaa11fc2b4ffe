// Hit refinement: after the march accepts a hit (d < eps: within eps of a surface), t is moved
// to the SDF's zero along the ray, to float precision, by safeguarded Newton steps on the
// directional derivative of the exact gradient (eval_gradient.h).
//
// The march stops outside (d > 0, no minimum step), so the zero lies ahead. Going forward from
// an outside point a (d_a > 0) to a Newton estimate b, the ball of radius d_a around a holds no
// surface, nor does the ball of radius |d_b| around b but at its boundary; the gap between
// them, (b - a) - d_a - |d_b|, is what no evaluation has verified. A step whose gap exceeds
// kRefineReach eps(t) is replaced by the plain sphere-tracing step d_a, which cannot pass a
// surface; so the refined point is either the march's own surface or a crossing within
// kRefineReach eps of it along a ray that has come within eps of a surface. On a smooth surface
// met at incidence cos theta the Newton gap is d (1 / cos theta - 1) < 19 eps down to
// cos theta = 0.05, so such hits refine in one or two steps; a ray grazing a surface it never
// enters (a near miss the march counts as a hit) finds no crossing and keeps the march's t.
// Once a sign change brackets the zero, Newton steps that leave the bracket are replaced by
// bisection, so the iteration converges, quadratically where the surface is smooth.
#pragma once

#include "marcher/eval_gradient.h"

namespace marcher {

struct RefinedHit {
    float t;
    GradSample at; // the SDF, its gradient and the leaf at t
    bool refined;  // a zero crossing was bracketed and converged on
};

// The longest unverified gap a forward step may leave, in units of the march's eps(t).
inline constexpr float kRefineReach = 32.0f;

// Most gradient evaluations one refinement spends: a few to bracket, then Newton converges in
// two or three on smooth surfaces; bisection fallbacks need at most ~24 to reach float
// precision, which only kinks of the SDF along the ray ask for.
inline constexpr int kMaxRefineSteps = 32;

namespace detail {

// The spacing of floats near t: the bracket is converged once it is this narrow.
MARCH_HD inline float float_spacing(float t) {
    return glm::max(glm::abs(t), 1e-30f) * 1.2e-7f;
}

} // namespace detail

// h: the march's hit (h.hit true) under mp. Returns the refined t and the evaluation there.
MARCH_HD inline RefinedHit refine_hit(const Program& prog, const MarchParams& mp, const Ray& ray,
                                      const Hit& h) {
    const float reach = kRefineReach * mp.eps_at(h.t);
    float t = h.t;
    GradSample s = evaluate_with_gradient(prog, ray.origin + t * ray.dir);
    // The bracket: lo outside (d > 0), hi inside (d <= 0) once one is found.
    float lo = h.t_out, d_lo = h.d_out;
    bool have_lo = d_lo > 0.0f && lo < t, have_hi = false;
    float hi = t;
    if (s.d > 0.0f)
        lo = t, d_lo = s.d, have_lo = true;
    else
        hi = t, have_hi = true;
    if (!have_lo) return {t, s, s.d == 0.0f}; // inside at the first evaluation: nothing to bracket

    RefinedHit best{t, s, s.d == 0.0f};
    for (int i = 0; i < kMaxRefineSteps && s.d != 0.0f; ++i) {
        const float slope = glm::dot(s.grad, ray.dir);
        const float newton = slope != 0.0f ? t - s.d / slope : INFINITY;
        float next;
        if (have_hi) {
            if (hi - lo <= detail::float_spacing(hi)) break;
            next = newton > lo && newton < hi ? newton : 0.5f * (lo + hi);
        } else {
            // forward from the outside point lo = t: Newton, never shorter than the safe step
            next = newton > t ? glm::max(newton, t + s.d) : t + s.d;
        }
        GradSample n = evaluate_with_gradient(prog, ray.origin + next * ray.dir);
        if (!have_hi && (next - lo) - d_lo - glm::abs(n.d) > reach) {
            // too long a stretch unverified: a surface could hide there; step safely
            next = lo + d_lo;
            n = evaluate_with_gradient(prog, ray.origin + next * ray.dir);
        }
        if (next == t) { // the step rounds to nothing: converged, from outside or in the bracket
            if (!have_hi) best = {t, s, true};
            break;
        }
        t = next, s = n;
        if (s.d > 0.0f) {
            lo = t, d_lo = s.d;
        } else {
            hi = t, have_hi = true;
        }
        if (have_hi && glm::abs(s.d) <= glm::abs(best.at.d)) best = {t, s, true};
        if (!have_hi && i >= 4) break; // no crossing in reach: a grazing ray
    }
    if (have_hi || best.at.d == 0.0f) best.refined = true;
    return best;
}

} // namespace marcher
