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

#include <cstdint>

namespace marcher {

struct RefinedHit {
    float t;
    GradSample at; // the SDF, its gradient and the leaf at t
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
MARCH_HD inline bool entering(const GradSample& s, glm::vec3 dir) {
    return glm::dot(s.grad, dir) < 0.0f;
}

// The normal's gradient. Where the zero lies on a kink of the SDF (an unsigned distance |x|
// near x = 0, as the pyramid's faces are outside it), rounding can give the gradient of the
// wrong side there, or zero; at the surface the ray enters d must fall along the ray, so where
// the gradient at the zero says otherwise, the normal comes from `in`, the last point outside
// where it did, a few float spacings before.
MARCH_HD inline RefinedHit with_entering_normal(RefinedHit r, const GradSample& in, glm::vec3 dir) {
    if (!entering(r.at, dir)) r.at.grad = in.grad;
    return r;
}

} // namespace detail

// The refinement of one hit as a sequence of SDF evaluations that it asks for one at a time:
// query_t() says where along the ray the next one is wanted, take() hands it over, until done().
// Written so, one implementation serves the scalar path (refine_hit below, the CUDA kernel's),
// which evaluates each query as it comes, and the batched tracer (trace_batch.cpp), which
// evaluates the queries of many hits together: both take the same steps and get the same bits.
//
// The stages, in order:
// - at the hit: the evaluation there. Its gradient gives the normal unless it is zero or does
//   not fall along the ray (the hit landed on a kink, d == 0 on an unsigned face); then the
//   normal comes from the last point before it that was outside, the next query.
// - a hit found inside (d < 0, the paper preset's minimum step) is bracketed by that point;
// - forward: Newton steps from the hit, never shorter than d, within the window, until one
//   lands inside (the bracket), one rounds to nothing (converged from outside) or the ray leaves
//   the window outside (a near miss: it keeps the march's t);
// - bracket: safeguarded Newton in [lo, hi], bisection where a step leaves it;
// - probes: a bracket found by a step longer than two safe ones is checked at the quarters of
//   the way from the hit for a crossing before its zero (a thin part the step passed); the
//   first probe found inside is bracketed from the hit, and that zero is the answer.
//
// With refine false only the first stage runs: the march's t with its normal (AD, unrefined).
class HitRefiner {
public:
    HitRefiner() = default; // an unused lane of the batched tracer
    MARCH_HD HitRefiner(const MarchParams& mp, const Ray& ray, const Hit& h, bool refine)
        : dir_(ray.dir), eps_(mp.eps_at(h.t)), t_hit_(h.t), t_out_(h.t_out),
          has_out_(h.d_out > 0.0f && h.t_out < h.t), refine_(refine), q_(h.t), t_(h.t) {}

    MARCH_HD bool done() const { return stage_ == Stage::Done; }
    // Where the next evaluation (evaluate_with_gradient) is wanted. A probe needs only d, but
    // gets the gradient too: the batched tracer evaluates every lane alike, and on the GPU one
    // interpreter's stack is smaller than two.
    MARCH_HD float query_t() const { return q_; }
    MARCH_HD RefinedHit result() const { return result_; }

    MARCH_HD void take(const GradSample& e) {
        switch (stage_) {
        case Stage::AtHit:
            return take_hit(e);
        case Stage::AtOutside:
            return take_outside(e);
        case Stage::Forward:
            return take_forward(e);
        case Stage::Bracket:
            return take_bracket(e);
        case Stage::Probe:
            return take_probe(e);
        case Stage::Done:
            return;
        }
    }

private:
    enum class Stage : unsigned char { AtHit, AtOutside, Forward, Bracket, Probe, Done };

    MARCH_HD void ask(Stage stage, float t) { stage_ = stage, q_ = t; }
    MARCH_HD void finish(const RefinedHit& r) { stage_ = Stage::Done, result_ = r; }

    MARCH_HD void take_hit(const GradSample& e) {
        hit_ = e;
        keep_ = {t_hit_, e};
        const bool normal_from_outside = !detail::entering(e, dir_) && has_out_;
        const bool bracket_inside = refine_ && e.d < 0.0f && has_out_;
        if (normal_from_outside || bracket_inside) return ask(Stage::AtOutside, t_out_);
        after_hit();
    }
    MARCH_HD void take_outside(const GradSample& out) {
        if (!detail::entering(hit_, dir_)) keep_.at.grad = out.grad; // d and leaf stay the hit's
        if (refine_ && hit_.d < 0.0f) { // found inside: the bracket is [t_out, the hit]
            const RefinedHit best =
                glm::abs(out.d) < -hit_.d ? RefinedHit{t_out_, out} : RefinedHit{t_hit_, hit_};
            return bracket(t_out_, t_hit_, hit_, out, best, false);
        }
        after_hit();
    }
    MARCH_HD void after_hit() {
        const GradSample& s = hit_;
        if (!refine_ || s.d <= 0.0f || !detail::entering(s, dir_)) return finish(keep_);
        // The window: the march's reach along the ray, from eps(t) or, for a hit accepted because
        // its step could not move t (far out, d up to half a float spacing), from d itself.
        end_ = t_hit_ + kRefineWindow * glm::max(eps_, s.d) /
                            glm::max(-glm::dot(s.grad, dir_), kMinIncidence);
        s_ = s, in_ = s, step_ = 0;
        forward_next();
    }

    // Forward: the next Newton step along the last entering slope.
    MARCH_HD void forward_next() {
        if (step_ >= kMaxForwardSteps) return finish(keep_);
        const float newton = t_ - s_.d / glm::dot(in_.grad, dir_);
        const float next = glm::min(glm::max(newton, t_ + s_.d), end_);
        if (next <= t_) // the step rounds to nothing: converged from outside
            return finish(detail::with_entering_normal({t_, s_}, in_, dir_));
        ask(Stage::Forward, next);
    }
    MARCH_HD void take_forward(const GradSample& n) {
        if (n.d <= 0.0f) {
            const RefinedHit best = glm::abs(s_.d) < -n.d ? RefinedHit{t_, s_} : RefinedHit{q_, n};
            return bracket(t_, q_, n, in_, best, true);
        }
        t_ = q_, s_ = n;
        if (detail::entering(s_, dir_)) in_ = s_;
        if (t_ >= end_) return finish(keep_); // left the window outside: no crossing in reach
        ++step_;
        forward_next();
    }

    // Bracket: outside at lo, inside at hi, s the evaluation at the end t (hi); `best` holds the
    // smaller |d| of the two ends, `in` the last entering evaluation outside. Then the probes,
    // where the bracket came from a forward step.
    MARCH_HD void bracket(float lo, float hi, const GradSample& s, const GradSample& in,
                          const RefinedHit& best, bool then_probe) {
        lo_ = lo, hi_ = hi, t_ = hi, s_ = s, in_ = in, best_ = best, step_ = 0;
        then_probe_ = then_probe;
        bracket_next();
    }
    MARCH_HD void bracket_next() {
        if (step_ < kMaxBracketSteps && s_.d != 0.0f && hi_ - lo_ > detail::float_spacing(hi_)) {
            const float slope = glm::dot(s_.grad, dir_);
            const float newton = slope != 0.0f ? t_ - s_.d / slope : lo_;
            const float next = newton > lo_ && newton < hi_ ? newton : 0.5f * (lo_ + hi_);
            if (next != t_) return ask(Stage::Bracket, next);
        }
        const RefinedHit r = detail::with_entering_normal(best_, in_, dir_);
        if (then_probe_) return probe_first(r);
        finish(r);
    }
    MARCH_HD void take_bracket(const GradSample& e) {
        t_ = q_, s_ = e;
        if (e.d > 0.0f) {
            lo_ = t_;
            if (detail::entering(e, dir_)) in_ = e;
        } else {
            hi_ = t_;
        }
        if (glm::abs(e.d) <= glm::abs(best_.at.d)) best_ = {t_, e};
        ++step_;
        bracket_next();
    }

    // Probes at the quarters of [the hit, r.t], only where r lies more than two safe steps
    // beyond the hit, so a hit met head-on costs nothing.
    MARCH_HD void probe_first(const RefinedHit& r) {
        result_ = r;
        if (!(r.t - t_hit_ > 2.0f * hit_.d)) return finish(r);
        step_ = 1;
        ask(Stage::Probe, probe_at(1));
    }
    MARCH_HD float probe_at(int k) const {
        return t_hit_ + (result_.t - t_hit_) * (0.25f * float(k));
    }
    // The first probe inside: the zero is sought again from the hit to it (bisection first:
    // the bracket is [t_hit, m]). A probe that rounded onto r is r.
    MARCH_HD void take_probe(const GradSample& e) {
        if (e.d <= 0.0f) {
            if (q_ == result_.t) return finish(result_);
            return bracket(t_hit_, q_, e, keep_.at, {q_, e}, false);
        }
        if (++step_ > 3) return finish(result_);
        ask(Stage::Probe, probe_at(step_));
    }

    glm::vec3 dir_;
    float eps_, t_hit_, t_out_;
    bool has_out_, refine_;
    Stage stage_ = Stage::AtHit;
    bool then_probe_ = false;
    int step_ = 0;
    float q_;          // the query's t
    float t_;          // the last point evaluated, forward or in the bracket
    float end_ = 0.0f; // the window's end
    float lo_ = 0.0f, hi_ = 0.0f;
    GradSample hit_{}, s_{}, in_{};
    RefinedHit keep_{}, best_{}, result_{};
};

// The refiner of hit h (h.hit true) under mp: refining where mp asks for it and the program's
// distances are bounds (estimates are not refined, program.h), else the first stage only.
MARCH_HD inline HitRefiner refiner_for(const Program& prog, const MarchParams& mp, const Ray& ray,
                                       const Hit& h) {
    return HitRefiner(mp, ray, h, mp.refine && prog.all_bounds);
}

// The refined t and the evaluation there, one evaluation per query, as it comes; the number
// of evaluations is added to *evaluations where it is given (the speedup table's work model).
MARCH_HD inline RefinedHit refine_hit(const Program& prog, const MarchParams& mp, const Ray& ray,
                                      const Hit& h, std::int64_t* evaluations = nullptr) {
    HitRefiner r = refiner_for(prog, mp, ray, h);
    while (!r.done()) {
        if (evaluations) ++*evaluations;
        r.take(evaluate_with_gradient(prog, ray.origin + r.query_t() * ray.dir));
    }
    return r.result();
}

} // namespace marcher
