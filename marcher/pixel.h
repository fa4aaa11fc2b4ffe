// One pixel's work, shared by the CPU renderer and the CUDA kernel: the paper's Algorithm 1
// (a loop over samples, each a jittered camera ray marched and shaded), plus the AOVs of the
// pixel-centre ray.
#pragma once

#include "marcher/cloud.h"
#include "marcher/frame.h"
#include "marcher/march.h"
#include "marcher/refine.h"
#include "marcher/rng.h"

namespace marcher {

// What one camera ray found.
struct Trace {
    glm::vec3 color{0.0f};
    glm::vec3 normal{0.0f}; // unit, outward (the SDF's gradient); zero on a miss
    float t = 0.0f;         // hit distance along the unit ray
    int steps = 0;          // SDF evaluations marching, plus a cloud material's texture samples
    int bvh_visits = 0;     // hierarchy operands evaluated marching (CPU batched tracer)
    int leaf = -1;
    bool hit = false;
};

// Shades a traced ray: its material at a hit, else the background. Cloud materials add the
// texture samples they take to tr.steps.
MARCH_HD inline void shade_trace(const Program& prog, const Ray& ray, Trace& tr) {
    const glm::vec3 background = prog.background.color(ray.dir);
    if (!tr.hit) {
        tr.color = background;
        return;
    }
    const Material& m = prog.materials[prog.code[tr.leaf].material];
    if (m.is_cloud()) {
        const float t =
            cloud_value(m, noise_table(prog), ray.origin + tr.t * ray.dir, ray.dir, tr.steps);
        tr.color = glm::mix(background, m.color, t);
        return;
    }
    tr.color = shade(m, prog.lights, prog.light_count, prog.ambient, tr.normal, ray.dir);
}

// The march parameters of one render: the pixel angle of its frame, which the footprint's
// hit threshold grows with (MarchParams::eps_at).
MARCH_HD inline MarchParams params_for_frame(MarchParams mp, const Frame& f) {
    mp.pixel_angle = f.camera.pixel_angle();
    return mp;
}

// A hit's surface point: t refined to the SDF's zero when asked (refine.h), the leaf there,
// and, with AD normals, the normal from the gradient of the same evaluation. resolve_hit does it
// all for one ray; the batched tracer runs hit_needs_refiner's refiners in batches and
// finishes each with finish_hit. Both return whether the normal is still to be estimated by
// central differences at tr.t (Normals::Central), which the batched tracer does in batches.
MARCH_HD inline void start_hit(const Hit& h, Trace& tr) {
    tr.hit = true, tr.t = h.t, tr.leaf = h.leaf;
}
MARCH_HD inline bool hit_needs_refiner(const MarchParams& mp) {
    return mp.refine || mp.normals == Normals::Ad;
}
MARCH_HD inline bool finish_hit(const MarchParams& mp, const RefinedHit& r, Trace& tr) {
    if (mp.refine) {
        tr.t = r.t;
        if (r.at.leaf >= 0) tr.leaf = r.at.leaf;
    }
    if (mp.normals == Normals::Central) return true;
    tr.normal = unit_normal(r.at.grad);
    return false;
}
MARCH_HD inline bool resolve_hit(const Program& prog, const MarchParams& mp, const Ray& ray,
                                 const Hit& h, Trace& tr) {
    start_hit(h, tr);
    if (!hit_needs_refiner(mp)) return true;
    return finish_hit(mp, refine_hit(prog, mp, ray, h), tr);
}

MARCH_HD inline Trace trace(const Program& prog, const MarchParams& mp, const Ray& ray) {
    const Hit h = march(prog, mp, ray);
    Trace tr;
    tr.steps = h.steps;
    if (h.hit && resolve_hit(prog, mp, ray, h, tr))
        tr.normal = estimate_normal(prog, ray.origin + tr.t * ray.dir, mp.normal_h);
    shade_trace(prog, ray, tr);
    return tr;
}

// Sample position in image coordinates: the pixel centre for spp = 1, else uniform in the
// pixel from the counter-based hash of (pixel, sample, seed).
MARCH_HD inline glm::vec2 sample_position(int x, int y, int sample, const Frame& f) {
    if (f.spp == 1) return {float(x) + 0.5f, float(y) + 0.5f};
    const auto pixel = std::uint32_t(y) * std::uint32_t(f.camera.width) + std::uint32_t(x);
    return {float(x) + sample_uniform(pixel, sample, f.seed, 0),
            float(y) + sample_uniform(pixel, sample, f.seed, 1)};
}

// Miss value of the Z AOV: finite (no Inf in output files) and far beyond any t_max, like
// Blender's background depth.
inline constexpr float kMissDepth = 1e10f;

struct PixelResult {
    glm::vec3 color{0.0f};    // mean over samples
    long long steps = 0;      // SDF evaluations over all samples (marching only)
    long long bvh_visits = 0; // their hierarchy operands evaluated (Trace::bvh_visits)
    int max_steps = 0;        // the most any one sample took
    Trace center;             // the pixel-centre ray, when AOVs were asked for

    // Samples are added in sample order, so every backend sums the same floats alike.
    MARCH_HD void add_sample(const Trace& tr) {
        color += tr.color;
        steps += tr.steps;
        bvh_visits += tr.bvh_visits;
        max_steps = glm::max(max_steps, tr.steps);
    }
    MARCH_HD void finish(int spp) { color /= float(spp); }
};

// The rays of a pixel: its spp sample rays, then, when AOVs are wanted and spp > 1, the
// pixel-centre ray (for spp = 1 the one sample is the centre).
MARCH_HD inline int pixel_ray_count(const Frame& f, bool want_aovs) {
    return f.spp + (want_aovs && f.spp > 1 ? 1 : 0);
}
MARCH_HD inline Ray pixel_ray(const Frame& f, int x, int y, int k) {
    if (k >= f.spp) return f.camera.ray(float(x) + 0.5f, float(y) + 0.5f);
    const glm::vec2 xy = sample_position(x, y, k, f);
    return f.camera.ray(xy.x, xy.y);
}
// Which of the pixel's rays gives the AOVs.
MARCH_HD inline int center_ray_index(const Frame& f) {
    return f.spp == 1 ? 0 : f.spp;
}

// The paper's Algorithm 1 for one pixel, one ray at a time (the CUDA kernel's path).
MARCH_HD inline PixelResult render_pixel(const Program& prog, const Frame& f, const MarchParams& mp,
                                         int x, int y, bool want_aovs) {
    PixelResult r;
    for (int s = 0; s < f.spp; ++s) {
        const Trace tr = trace(prog, mp, pixel_ray(f, x, y, s));
        r.add_sample(tr);
        if (want_aovs && s == center_ray_index(f)) r.center = tr;
    }
    r.finish(f.spp);
    if (want_aovs && f.spp > 1) r.center = trace(prog, mp, pixel_ray(f, x, y, f.spp));
    return r;
}

} // namespace marcher
