#include "marcher/trace_batch.h"

#include "marcher/eval_batch_gradient.h"
#include "marcher/simd_eval.h"
#if MARCHLAB_HAVE_HIGHWAY
#include "marcher/simd_clip.h"
#include "marcher/simd_march.h"
#endif

#include <algorithm>
#include <vector>

namespace marcher {
namespace {

// The distances of a batch: by the SIMD interpreter where it covers the program (simd_eval.h,
// bit-identical; decided once per trace_batch call), else by eval_batch.h's. visits count
// hierarchy operands, which only eval_batch.h evaluates (simd_covers refuses BvhUnion).
void distances(const Program& prog, bool simd, const PointBatch& pts, int n, float* d, int* leaf,
               int* visits = nullptr) {
    if (simd)
        simd_evaluate_batch(prog, pts, n, d, leaf);
    else
        evaluate_batch(prog, pts, n, d, leaf, visits);
}

// Phase 1: march every ray; fills out[i].steps and, for the hits, hits[i].
void march_all(const Program& prog, bool simd, const MarchParams& mp, const Ray* rays, int n,
               Trace* out, Hit* hits) {
    int lane_ray[kBatch];
    MarchState lane[kBatch] = {};
    PointBatch pts;
    float d[kBatch], lo[kBatch];
    int leaf[kBatch];
    int visits[kBatch];
    int active = 0, next = 0;
    // segment tracing's evaluation has no batched form: its lanes are evaluated one by one
    const bool segment = prog.all_bounds && mp.tracer.kind == Tracer::Segment;

    auto refill = [&] {
        for (; active < kBatch && next < n; ++next) {
            out[next] = Trace{};
            const MarchState start(prog, mp, rays[next]);
            if (!start.running(mp)) continue; // march() takes no step
            lane_ray[active] = next, lane[active] = start;
            ++active;
        }
    };
    refill();
    while (active > 0) {
        for (int i = 0; i < active; ++i) {
            const Ray& r = rays[lane_ray[i]];
            const glm::vec3 p = r.origin + lane[i].t * r.dir;
            pts.x[i] = p.x, pts.y[i] = p.y, pts.z[i] = p.z;
        }
        for (int i = 0; i < active; ++i) visits[i] = 0, lo[i] = -1.0f;
        if (segment) {
            for (int i = 0; i < active; ++i) {
                const SegmentSample e = evaluate_segment(prog,
                                                         {{pts.x[i], pts.y[i], pts.z[i]},
                                                          rays[lane_ray[i]].dir,
                                                          lane[i].segment_length()},
                                                         mp.tracer, &visits[i]);
                d[i] = e.d, leaf[i] = e.leaf, lo[i] = e.lo;
            }
        } else {
            distances(prog, simd, pts, active, d, leaf, visits);
        }
        int kept = 0;
        for (int i = 0; i < active; ++i) {
            Trace& tr = out[lane_ray[i]];
            tr.bvh_visits += visits[i];
            MarchState& s = lane[i];
            if (s.step(mp, d[i], lo[i])) {
                tr.hit = true, tr.steps = s.steps;
                hits[lane_ray[i]] = {true, s.t, s.steps, leaf[i], d[i], s.t_prev, s.d_prev};
                continue;
            }
            if (s.running(mp)) {
                if (kept != i) lane_ray[kept] = lane_ray[i], lane[kept] = s;
                ++kept;
            } else {
                tr.steps = s.steps;
            }
        }
        active = kept;
        refill();
    }
}

#if MARCHLAB_HAVE_HIGHWAY
// Phase 1 with the march state in SIMD lanes (simd_march.h), for the point tracers: the same
// steps as march_all's, bit for bit.
void march_lanes(const Program& prog, bool simd, const MarchParams& mp, const Ray* rays, int n,
                 Trace* out, Hit* hits) {
    MarchLanes lanes;
    PointBatch pts;
    float d[kBatch] = {}; // read a vector at a time: the lanes past `active` are loaded, unused
    int leaf[kBatch] = {}, visits[kBatch];
    // the next rays, clipped kBatch at a time (simd_clip.h) ahead of the lanes that take them
    RayLanes ahead;
    float lo[kBatch], hi[kBatch];
    int first = 0, clipped = 0, taken = 0; // rays [first, first + clipped), taken of them
    auto refill = [&] {
        while (lanes.active < kBatch) {
            if (taken == clipped) {
                first += clipped, taken = 0, clipped = std::min(kBatch, n - first);
                if (clipped <= 0) return;
                for (int i = 0; i < clipped; ++i) {
                    const Ray& r = rays[first + i];
                    ahead.ox[i] = r.origin.x, ahead.oy[i] = r.origin.y, ahead.oz[i] = r.origin.z;
                    ahead.dx[i] = r.dir.x, ahead.dy[i] = r.dir.y, ahead.dz[i] = r.dir.z;
                }
                simd_ray_intervals(prog.regions, mp.eps, ahead, clipped, lo, hi, prog.bvh_nodes,
                                   prog.bvh_items);
            }
            const int r = first + taken;
            out[r] = Trace{};
            const MarchState start(prog, mp, Interval{lo[taken], hi[taken]});
            ++taken;
            if (start.running(mp)) lanes.push(r, rays[r], start); // else no step
        }
    };
    refill();
    while (lanes.active > 0) {
        simd_march_points(lanes, pts);
        if (simd) {
            simd_evaluate_batch(prog, pts, lanes.active, d, leaf);
        } else {
            for (int i = 0; i < lanes.active; ++i) visits[i] = 0;
            evaluate_batch(prog, pts, lanes.active, d, leaf, visits);
            for (int i = 0; i < lanes.active; ++i) out[lanes.ray[i]].bvh_visits += visits[i];
        }
        simd_march_step(prog, mp, lanes, d, leaf, out, hits);
        refill();
    }
}
#endif

// Phase 2: every hit's surface point as trace() resolves it (refined, AD normal), with the
// refiners of up to kBatch hits advanced together: one batched gradient evaluation a round
// (a probe's query, which needs only d, gets the gradient too). Returns the rays whose normals
// are still to be estimated by central differences.
std::vector<int>& resolve_all(const Program& prog, const MarchParams& mp, const Ray* rays, int n,
                              const Hit* hits, Trace* out) {
    thread_local std::vector<int> central;
    central.clear();
    // Refiners stay in their slots while active; lanes index them, so that finishing one moves
    // an int, not a refiner.
    HitRefiner pool[kBatch];
    int ray_of[kBatch], free_slots[kBatch], lane[kBatch];
    int free_count = kBatch;
    for (int k = 0; k < kBatch; ++k) free_slots[k] = kBatch - 1 - k;
    PointBatch pts;
    GradSample at[kBatch];
    int active = 0, next = 0;

    auto refill = [&] {
        for (; active < kBatch && next < n; ++next) {
            if (!out[next].hit) continue;
            start_hit(hits[next], out[next]);
            if (!hit_needs_refiner(mp)) {
                central.push_back(next);
                continue;
            }
            const int k = free_slots[--free_count];
            pool[k] = refiner_for(prog, mp, rays[next], hits[next]);
            ray_of[k] = next, lane[active++] = k;
        }
    };
    refill();
    while (active > 0) {
        for (int i = 0; i < active; ++i) {
            const Ray& r = rays[ray_of[lane[i]]];
            const glm::vec3 p = r.origin + pool[lane[i]].query_t() * r.dir;
            pts.x[i] = p.x, pts.y[i] = p.y, pts.z[i] = p.z;
        }
        evaluate_batch_with_gradient(prog, pts, active, at);
        int kept = 0;
        for (int i = 0; i < active; ++i) {
            const int k = lane[i];
            pool[k].take(at[i]);
            if (!pool[k].done()) {
                lane[kept++] = k;
                continue;
            }
            if (finish_hit(mp, pool[k].result(), out[ray_of[k]])) central.push_back(ray_of[k]);
            free_slots[free_count++] = k;
        }
        active = kept;
        refill();
    }
    return central;
}

// Phase 3: central-difference normals, six SDF evaluations each, in full batches.
void central_normals(const Program& prog, bool simd, const MarchParams& mp, const Ray* rays,
                     const std::vector<int>& hits, Trace* out) {
    constexpr int kPerBatch = kBatch / 6;
    PointBatch pts;
    float d[kBatch];
    int leaf[kBatch];
    for (size_t first = 0; first < hits.size(); first += kPerBatch) {
        const int count = int(std::min<size_t>(kPerBatch, hits.size() - first));
        for (int j = 0; j < count; ++j) {
            const int r = hits[first + size_t(j)];
            const glm::vec3 p = rays[r].origin + out[r].t * rays[r].dir;
            const NormalProbes probes(p, mp.normal_h);
            for (int k = 0; k < 6; ++k) {
                pts.x[6 * j + k] = probes.at[k].x;
                pts.y[6 * j + k] = probes.at[k].y;
                pts.z[6 * j + k] = probes.at[k].z;
            }
        }
        distances(prog, simd, pts, 6 * count, d, leaf);
        for (int j = 0; j < count; ++j)
            out[hits[first + size_t(j)]].normal = normal_from_probes(&d[6 * j]);
    }
}

} // namespace

void trace_batch(const Program& prog, const MarchParams& mp, const Ray* rays, int n, Trace* out) {
    thread_local std::vector<Hit> hits;
    hits.resize(size_t(n));
    const bool simd = simd_enabled() && simd_covers(prog);
#if MARCHLAB_HAVE_HIGHWAY
    if (simd_enabled() && simd_march_covers(prog, mp))
        march_lanes(prog, simd, mp, rays, n, out, hits.data());
    else
#endif
        march_all(prog, simd, mp, rays, n, out, hits.data());
    central_normals(prog, simd, mp, rays, resolve_all(prog, mp, rays, n, hits.data(), out), out);
    for (int i = 0; i < n; ++i) shade_trace(prog, rays[i], out[i]);
}

} // namespace marcher
