// Sphere tracing as in the paper (section 2.1.3), and normals from the SDF's gradient.
#pragma once

#include "marcher/eval.h"
#include "marcher/eval_segment.h"
#include "marcher/step_rule.h"
#include "marcher/tracer.h"

#include <cmath>

namespace marcher {

// How a hit's normal is computed: from the exact gradient by forward-mode automatic
// differentiation (one evaluation, eval_gradient.h), or by central differences of the SDF with
// step normal_h (six evaluations; the paper's method).
enum class Normals : unsigned char { Ad, Central };

// No limit on t: rays march until they leave the clipping regions or run out of steps.
inline constexpr float kNoLimit = INFINITY;

// Every parameter of the march. Printed into every result file that depends on it. (What is
// built into the Program, bounding spheres and clipping regions, is compile_options.h's; the
// presets that set both are preset.h's.)
struct MarchParams {
    float eps = 1e-5f;        // hit when d < eps(t) (this includes d < 0: stepped inside)
    float min_step = 0.0f;    // each step advances t by max(omega d, min_step)
    float t_max = kNoLimit;   // miss once t >= t_max (only where a user asks for one)
    int max_steps = 1000;     // miss once this many SDF evaluations found no hit
    float normal_h = 1e-4f;   // central-difference step of the gradient (Normals::Central)
    float omega = 1.0f;       // over-relaxation (Keinert et al. 2014); 1 is plain sphere tracing
    TracerParams tracer;      // the step rule (tracer.h); relaxed, with omega, by default
    float footprint = 0.0f;   // lambda: eps(t) = max(eps, lambda t theta); 0 keeps eps fixed
    float pixel_angle = 0.0f; // theta, one pixel's angle: the renderer sets it from its frame
    bool refine = false;      // refine each hit to the SDF's zero along the ray (refine.h)
    Normals normals = Normals::Central;

    // The hit threshold at distance t: eps, or the pixel footprint's share of it where that is
    // larger, as renderers of fractals do, so that detail below a pixel is not resolved
    // differently by every sample.
    MARCH_HD float eps_at(float t) const { return glm::max(eps, footprint * pixel_angle * t); }
};

struct Hit {
    bool hit;
    float t;   // distance along the unit ray
    int steps; // SDF evaluations spent marching
    int leaf;  // instruction index of the leaf hit, or -1
    float d;   // the SDF at t
    // The last point before t known to be outside (d_out > 0), where refinement may bracket
    // the surface from; t_out = t where there is none (a hit at the first evaluation).
    float t_out, d_out;
};

// One ray's march between SDF evaluations. march() and the CPU's batched tracer both advance
// it with step(), so they take the same steps; the CUDA kernel runs march().
//
// The hit rule, the same for every tracer (tracer.h): a step longer than the plain one (d, or
// min_step) is taken on trust. That is safe while the unbounding spheres of consecutive points
// overlap (d_prev + d >= the step taken): together they cover the segment, so no surface lies
// on it. When they do not, or the step landed inside (d < 0), the march goes back to the plain
// step from the previous point; a hit is only accepted where no surface can have been
// skipped. The fallback lasts one step, not the rest of the ray (otherwise nearly every ray
// loses relaxation at its first approach: measured on the canonical scenes, results/perf/).
// How long the step on trust is, is the tracer's (step_rule.h). For relaxed (Keinert et al.
// 2014, "Enhanced Sphere Tracing", section 3.1) it is omega d, with omega capped at 2 / (1 + s),
// where s is the rate at which d fell over the last step: on a plane approached at that rate
// it is the longest step whose spheres still overlap, so head-on approaches stop overshooting.
//
// The march starts where the ray enters the scene's bounding regions and ends where it
// leaves them or at t_max (ray_clip.h).
struct MarchState {
    float t = 0.0f;
    float t_stop = 0.0f; // min(t_max, exit from the regions)
    int steps = 0;
    float omega = 1.0f;
    float t_prev = 0.0f, d_prev = 0.0f; // the previous point and its distance
    bool relaxed = false;               // the last step was longer than d_prev: on trust
    Tracer tracer = Tracer::Relaxed;    // sphere for estimates: nothing to trust them with
    float slope = -1.0f;                // auto's averaged slope of d along the ray
    float segment = INFINITY;           // segment's next segment length (before the interval's end)

    MarchState() = default;
    MARCH_HD MarchState(const Program& prog, const MarchParams& mp, const Ray& ray)
        // Without regions (not compiled, or overflowed) the interval is [0, infinity).
        : MarchState(prog, mp,
                     ray_interval(prog.regions, mp.eps, ray, prog.bvh_nodes, prog.bvh_items)) {}
    // The same, from the ray's interval already clipped (simd_clip.h clips many at once).
    MARCH_HD MarchState(const Program& prog, const MarchParams& mp, Interval clip)
        : t_stop(mp.t_max), omega(prog.all_bounds ? mp.omega : 1.0f),
          tracer(prog.all_bounds ? mp.tracer.kind : Tracer::Sphere) {
        if (clip.lo > clip.hi) {
            t_stop = 0.0f;
        } else {
            t_prev = t = clip.lo;
            t_stop = glm::min(t_stop, clip.hi);
        }
    }

    // Whether the ray may take an(other) SDF evaluation at t.
    MARCH_HD bool running(const MarchParams& mp) const {
        return t < t_stop && steps < mp.max_steps;
    }

    // segment: the ray segment that the evaluation at t bounds d's slope over (eval_segment.h).
    MARCH_HD float segment_length() const { return glm::min(segment, t_stop - t); }

    // Takes the distance d evaluated at t, and for segment the lower line's slope lo of d over
    // [t, t + segment_length()]; returns true on a hit (t is then the hit).
    MARCH_HD bool step(const MarchParams& mp, float d, float lo = -1.0f) {
        ++steps;
        if (relaxed && mp.tracer.check_overstep && (d < 0.0f || d_prev + d < t - t_prev)) {
            t = t_prev + glm::max(d_prev, mp.min_step);
            relaxed = false;
            slope = -1.0f;
            return false;
        }
        // A step that cannot move t (d below the float spacing of t, far out) is a hit too:
        // the distance is then below what the point's coordinates resolve.
        if (d < mp.eps_at(t) || t + d == t) return true;
        const float plain = glm::max(d, mp.min_step);
        float len = plain;
        bool certified = false; // segment's steps need no check
        switch (tracer) {
        case Tracer::Sphere:
            if (mp.tracer.sphere_factor < 1.0f)
                len = glm::max(mp.tracer.sphere_factor * d, mp.min_step);
            break;
        case Tracer::Relaxed: {
            const float w = step_rule::relaxed_factor(omega, t, d, t_prev, d_prev);
            if (w > 1.0f) len = glm::max(w * d, mp.min_step);
            break;
        }
        case Tracer::Enhanced:
            len = glm::max(step_rule::enhanced_step(mp.tracer.enhanced_omega, mp.tracer.max_stretch,
                                                    t - t_prev, d, d_prev),
                           mp.min_step);
            break;
        case Tracer::AutoRelaxed:
            slope = step_rule::auto_slope(mp.tracer.auto_beta, slope, t - t_prev, d, d_prev);
            len = glm::max(step_rule::auto_step(mp.tracer.max_stretch, d, slope), mp.min_step);
            break;
        case Tracer::Segment:
            len = step_rule::segment_step(d, lo, segment_length(), plain, mp.eps_at(t),
                                          mp.footprint * mp.pixel_angle);
            segment = mp.tracer.segment_kappa * len;
            certified = true;
            break;
        }
        // a step on trust past the end could not be checked
        if (!certified && t + len >= t_stop && mp.tracer.check_end) len = plain;
        relaxed = !certified && len > plain;
        t_prev = t, d_prev = d;
        t += len;
        return false;
    }
};

MARCH_HD inline Hit march(const Program& prog, const MarchParams& mp, const Ray& ray) {
    MarchState s(prog, mp, ray);
    while (s.running(mp)) {
        const glm::vec3 p = ray.origin + s.t * ray.dir;
        if (s.tracer == Tracer::Segment) {
            const SegmentSample e =
                evaluate_segment(prog, {p, ray.dir, s.segment_length()}, mp.tracer);
            if (s.step(mp, e.d, e.lo)) return {true, s.t, s.steps, e.leaf, e.d, s.t_prev, s.d_prev};
            continue;
        }
        const Sample e = evaluate(prog, p);
        if (s.step(mp, e.d)) return {true, s.t, s.steps, e.leaf, e.d, s.t_prev, s.d_prev};
    }
    return {false, s.t, s.steps, -1, 0.0f, s.t, 0.0f};
}

// The six points of the central-difference gradient: p -+ h along x, y and z.
struct NormalProbes {
    glm::vec3 at[6];
    MARCH_HD NormalProbes(glm::vec3 p, float h) {
        const glm::vec3 dx(h, 0.0f, 0.0f), dy(0.0f, h, 0.0f), dz(0.0f, 0.0f, h);
        at[0] = p + dx, at[1] = p - dx, at[2] = p + dy, at[3] = p - dy, at[4] = p + dz,
        at[5] = p - dz;
    }
};

// The unit vector along a gradient; zero where the gradient vanishes, not a NaN.
MARCH_HD inline glm::vec3 unit_normal(glm::vec3 g) {
    const float len = glm::length(g);
    return len > 0.0f ? g / len : glm::vec3(0.0f);
}

// Unit normal from the SDF at the six probes.
MARCH_HD inline glm::vec3 normal_from_probes(const float* d) {
    return unit_normal(glm::vec3(d[0] - d[1], d[2] - d[3], d[4] - d[5]));
}

// Unit normal by central differences of the whole-scene SDF with step h (6 evaluations).
MARCH_HD inline glm::vec3 estimate_normal(const Program& prog, glm::vec3 p, float h) {
    const NormalProbes probes(p, h);
    float d[6];
    for (int k = 0; k < 6; ++k) d[k] = evaluate(prog, probes.at[k]).d;
    return normal_from_probes(d);
}

} // namespace marcher
