// Hit refinement: after the march accepts a hit (d < eps: within eps of a surface), t is moved
// to the SDF's zero along the ray, to float precision, by safeguarded Newton steps on the
// directional derivative of the exact gradient (eval_gradient.h).
//
// Where the zero may be sought. The march stops outside (d > 0, no minimum step), so the zero
// lies ahead: on a surface met at incidence cos theta = -grad . dir, d / cos theta ahead. The
// search is confined to a window of kRefineWindow max(eps(t), d) / cos theta beyond the hit
// (cos theta taken no smaller than kMinIncidence): as far along the ray as the march's own
// tolerance reaches, where what lies closer to the surface than eps could not be told apart
// from it by the march either. Within it, Newton steps forward from the last point known outside,
// never shorter than the plain sphere-tracing step d (which cannot pass a surface), until one lands
// inside: the sign change brackets the zero. A Newton step longer than d is not certified (a
// thin part of a surface could lie in it, which no finite set of samples can rule out near an
// oblique surface's zero), so where the zero lies more than two safe steps beyond the hit,
// probes at the quarters of the way look for the ray inside before it and search again there;
// what the window can still pass is thinner than a quarter of it. A ray that leaves the window
// still outside (one grazing a surface it never enters, a near miss that the march counts as a
// hit) keeps the march's t, so refinement cannot carry a near miss on to a surface behind. Inside
// the bracket, Newton steps that leave it are replaced by bisection, so the iteration converges,
// quadratically where the surface is smooth.
//
// A hit the march found inside (d <= 0: the paper preset's minimum step) is bracketed by the
// last point before it that was outside. Programs with a distance estimate (the Mandelbulb)
// are not refined: an estimate is flat near its zero (0.5 ln r r / dr is tiny across a thick
// layer of dust), so its zero along the ray moves with where the march stopped; refined, the
// Mandelbulb's hits moved by up to 3e-3 relative (p99 9e-5) and came to depend on ray clipping.
#pragma once

#include "marcher/eval_gradient.h"

namespace marcher {

struct RefinedHit {
    float t;
    GradSample at; // the SDF, its gradient and the leaf at t
    bool refined;  // converged on a zero crossing (else t is the march's)
};

// The window beyond the hit, in units of eps(t) / cos theta: twice the farthest the zero of a
// plane can lie.
inline constexpr float kRefineWindow = 2.0f;
// The smallest incidence cosine the window is sized for: beyond 1 / 4096 (0.014 degrees from
// grazing) the window stops growing, at 8192 eps.
inline constexpr float kMinIncidence = 1.0f / 4096.0f;
// Most gradient evaluations of each phase: Newton reaches a plane's zero in one or two steps
// and a smooth surface's in three or four; bisection, which only kinks of the SDF along the ray
// call for, reaches float precision in about 24.
inline constexpr int kMaxForwardSteps = 8;
inline constexpr int kMaxBracketSteps = 32;

namespace detail {

// The spacing of floats near t, about: a bracket this narrow has converged.
MARCH_HD inline float float_spacing(float t) {
    return glm::max(glm::abs(t), 1e-30f) * 1.2e-7f;
}

// Whether an evaluation is one the ray enters the surface at: d falls along the ray.
MARCH_HD inline bool entering(const GradSample& s, const Ray& ray) {
    return glm::dot(s.grad, ray.dir) < 0.0f;
}

// The normal's gradient. Where the zero lies on a kink of the SDF (an unsigned distance |x|
// near x = 0, as the pyramid's faces are outside it), rounding can give the gradient of the
// wrong side there, or zero; at the surface the ray enters d must fall along the ray, so where
// the gradient at the zero says otherwise, the normal comes from `in`, the last point outside
// where it did, a few float spacings before.
MARCH_HD inline RefinedHit with_entering_normal(RefinedHit r, const GradSample& in,
                                                const Ray& ray) {
    if (!entering(r.at, ray)) r.at.grad = in.grad;
    return r;
}

// Safeguarded Newton in [lo, hi] (outside at lo, inside at hi), from the evaluation s at t, one
// of the two; `best` holds the smaller |d| of the two ends, `in` the last entering evaluation
// outside.
MARCH_HD inline RefinedHit bracketed_zero(const Program& prog, const Ray& ray, float lo, float hi,
                                          float t, GradSample s, GradSample in, RefinedHit best) {
    for (int i = 0; i < kMaxBracketSteps && s.d != 0.0f; ++i) {
        if (hi - lo <= float_spacing(hi)) break;
        const float slope = glm::dot(s.grad, ray.dir);
        const float newton = slope != 0.0f ? t - s.d / slope : lo;
        const float next = newton > lo && newton < hi ? newton : 0.5f * (lo + hi);
        if (next == t) break;
        t = next;
        s = evaluate_with_gradient(prog, ray.origin + t * ray.dir);
        if (s.d > 0.0f) {
            lo = t;
            if (entering(s, ray)) in = s;
        } else {
            hi = t;
        }
        if (glm::abs(s.d) <= glm::abs(best.at.d)) best = {t, s, true};
    }
    return with_entering_normal(best, in, ray);
}

} // namespace detail

namespace detail {

// The gradient a normal is taken from at the march's own hit: there, unless it is zero or does
// not fall along the ray (the hit landed on a kink, d == 0 on an unsigned face), then at the
// last point before it that was outside.
MARCH_HD inline GradSample hit_gradient(const Program& prog, const Ray& ray, const Hit& h,
                                        const GradSample& at) {
    if (entering(at, ray) || !(h.d_out > 0.0f && h.t_out < h.t)) return at;
    GradSample g = evaluate_with_gradient(prog, ray.origin + h.t_out * ray.dir);
    g.d = at.d, g.leaf = at.leaf;
    return g;
}

// Whether a bracket [a, b] found by a forward step holds a second crossing before its zero r:
// probes at its quarters (only where r lies more than two safe steps beyond a, so a hit met
// head-on costs nothing). Returns the first probe inside, or r.
MARCH_HD inline float earlier_crossing(const Program& prog, const Ray& ray, float a, float d_a,
                                       float r) {
    if (!(r - a > 2.0f * d_a)) return r;
    for (int k = 1; k <= 3; ++k) {
        const float m = a + (r - a) * (0.25f * float(k));
        if (evaluate_with_gradient(prog, ray.origin + m * ray.dir).d <= 0.0f) return m;
    }
    return r;
}

} // namespace detail

// h: the march's hit (h.hit true) under mp. Returns the refined t and the evaluation there.
MARCH_HD inline RefinedHit refine_hit(const Program& prog, const MarchParams& mp, const Ray& ray,
                                      const Hit& h) {
    float t = h.t;
    GradSample s = evaluate_with_gradient(prog, ray.origin + t * ray.dir);
    const RefinedHit keep{t, detail::hit_gradient(prog, ray, h, s), s.d == 0.0f};
    if (s.d == 0.0f || !prog.all_bounds) return keep; // estimates are not refined (program.h)
    if (s.d < 0.0f) { // found inside: the bracket is [the last point outside, the hit]
        if (!(h.d_out > 0.0f && h.t_out < t)) return keep;
        const GradSample out = evaluate_with_gradient(prog, ray.origin + h.t_out * ray.dir);
        const RefinedHit best =
            glm::abs(out.d) < -s.d ? RefinedHit{h.t_out, out, true} : RefinedHit{t, s, true};
        return detail::bracketed_zero(prog, ray, h.t_out, t, t, s, out, best);
    }
    if (!detail::entering(s, ray)) return keep; // not approaching the surface here
    // The window: the march's reach along the ray, from eps(t) or, for a hit accepted because
    // its step could not move t (far out, d up to half a float spacing), from d itself.
    const float end = t + kRefineWindow * glm::max(mp.eps_at(t), s.d) /
                              glm::max(-glm::dot(s.grad, ray.dir), kMinIncidence);
    const float t0 = t, d0 = s.d;
    GradSample in = s; // the last entering evaluation outside
    for (int i = 0; i < kMaxForwardSteps; ++i) {
        const float slope = glm::dot(in.grad, ray.dir);
        const float newton = t - s.d / slope; // along the last entering slope
        const float next = glm::min(glm::max(newton, t + s.d), end);
        if (next <= t) // the step rounds to nothing: converged from outside
            return detail::with_entering_normal({t, s, i > 0}, in, ray);
        const GradSample n = evaluate_with_gradient(prog, ray.origin + next * ray.dir);
        if (n.d <= 0.0f) {
            const RefinedHit best =
                glm::abs(s.d) < -n.d ? RefinedHit{t, s, true} : RefinedHit{next, n, true};
            const RefinedHit r = detail::bracketed_zero(prog, ray, t, next, next, n, in, best);
            // A Newton step longer than the safe one could have passed a thin part of the
            // surface; where a probe finds the ray inside before the zero, the zero is sought
            // again from the hit to that probe (bisection first, as the bracket is [t0, m]).
            const float m = detail::earlier_crossing(prog, ray, t0, d0, r.t);
            if (m == r.t) return r;
            const GradSample sm = evaluate_with_gradient(prog, ray.origin + m * ray.dir);
            return detail::bracketed_zero(prog, ray, t0, m, m, sm, keep.at, {m, sm, true});
        }
        t = next, s = n;
        if (detail::entering(s, ray)) in = s;
        if (t >= end) break; // left the window outside: no crossing within the march's reach
    }
    return keep;
}

} // namespace marcher
