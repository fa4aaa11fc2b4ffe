// simd_march.h's lane march, once per Highway target (foreach_target.h, as simd_eval.cpp).
// StepVector mirrors march.h's MarchState::step and step_rule.h operation for operation: keep
// them in step (simd_march_test.cpp fails on any bit of difference).
#include "marcher/simd_march.h"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marcher/simd_march.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

#include "marcher/simd_ops.h" // per target: the types, S(), gmin, gmax

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {

// Vectors tile the batch exactly, so no load or store passes lane kBatch (or pts, or d).
constexpr int kMaxN = int(HWY_LANES(float));
#if !HWY_HAVE_SCALABLE
static_assert(kBatch % kMaxN == 0, "a batch must be whole vectors");
#endif

void MarchPoints(const MarchLanes& L, PointBatch& pts) {
    const DF df;
    const int N = int(hn::Lanes(df));
    HWY_ASSERT(kBatch % N == 0 && N <= kMaxN); // scalable vectors: checked at run time
    for (int i = 0; i < L.active; i += N) {    // kBatch is a multiple of N: no store passes pts
        const VF t = hn::Load(df, L.t + i);
        hn::StoreU(hn::Load(df, L.ox + i) + t * hn::Load(df, L.dx + i), df, pts.x + i);
        hn::StoreU(hn::Load(df, L.oy + i) + t * hn::Load(df, L.dy + i), df, pts.y + i);
        hn::StoreU(hn::Load(df, L.oz + i) + t * hn::Load(df, L.dz + i), df, pts.z + i);
    }
}

// What is uniform over the lanes: the tracer and its parameters, as MarchState has them.
struct Rule {
    Tracer tracer;
    float omega; // MarchState::omega
    const MarchParams& mp;
    float grow; // footprint * pixel_angle, as eps_at computes it
};

// step_rule.h's proposals, lane-wise.
HWY_INLINE VF ProposedLength(const Rule& r, VF t, VF d, VF tp, VF dp, VF plain, VF& slope) {
    const MarchParams& mp = r.mp;
    const VF min_step = S(mp.min_step);
    switch (r.tracer) {
    case Tracer::Sphere:
        if (mp.tracer.sphere_factor < 1.0f) return gmax(S(mp.tracer.sphere_factor) * d, min_step);
        return plain;
    case Tracer::Relaxed: {
        VF w = S(r.omega);
        if (r.omega > 1.0f) { // relaxed_factor
            const VF s = (dp - d) / (t - tp);
            w = hn::IfThenElse(hn::And(t > tp, s > S(0.0f)), gmin(w, S(2.0f) / (S(1.0f) + s)), w);
        }
        return hn::IfThenElse(w > S(1.0f), gmax(w * d, min_step), plain);
    }
    case Tracer::Enhanced: { // enhanced_step
        const float stretch = mp.tracer.max_stretch;
        const VF z = t - tp;
        const VF num = (z - dp) + d, den = (z + dp) - d;
        const VF len = hn::IfThenElse(
            den > S(0.0f), d + (S(mp.tracer.enhanced_omega) * d) * (num / den), S(stretch) * d);
        const VF clamped = gmin(gmax(len, d), S(stretch) * d);
        return gmax(hn::IfThenElse(z > S(0.0f), clamped, d), min_step);
    }
    case Tracer::AutoRelaxed: { // auto_slope, then auto_step
        const float stretch = mp.tracer.max_stretch;
        const VF z = t - tp;
        const VF secant = gmin(gmax((d - dp) / z, S(-1.0f)), S(1.0f));
        slope =
            hn::IfThenElse(z > S(0.0f), slope + S(mp.tracer.auto_beta) * (secant - slope), slope);
        const float m_cap = 1.0f - 2.0f / stretch;
        const VF len = (S(2.0f) * d) / (S(1.0f) - gmin(slope, S(m_cap)));
        return gmax(gmin(gmax(len, d), S(stretch) * d), min_step);
    }
    case Tracer::Segment:
        break; // not covered
    }
    return plain;
}

void MarchStep(const Program& prog, const MarchParams& mp, MarchLanes& L, const float* dist,
               const int* leaf, Trace* out, Hit* hits) {
    const DF df;
    const DI di;
    const int N = int(hn::Lanes(df));
    const Rule rule{prog.all_bounds ? mp.tracer.kind : Tracer::Sphere,
                    prog.all_bounds ? mp.omega : 1.0f, mp, mp.footprint * mp.pixel_angle};
    const bool check_overstep = mp.tracer.check_overstep, check_end = mp.tracer.check_end;
    enum : std::int32_t { kMarching, kStopped, kHit }; // a lane after its step
    const int active = L.active;
    int kept = 0;
    for (int i = 0; i < active; i += N) {
        const MF live = hn::FirstN(df, size_t(active - i));
        const VF t = hn::Load(df, L.t + i), tp = hn::Load(df, L.t_prev + i);
        const VF dp = hn::Load(df, L.d_prev + i), t_stop = hn::Load(df, L.t_stop + i);
        const VF d = hn::LoadU(df, dist + i);
        const VI steps = hn::Add(hn::Load(di, L.steps + i), hn::Set(di, 1));
        const VF slope = hn::Load(df, L.slope + i);
        const MF relaxed = hn::RebindMask(df, hn::Load(di, L.relaxed + i) != hn::Zero(di));

        // a step on trust whose spheres do not overlap, or that landed inside: undone
        MF over = hn::And(relaxed, hn::Or(d < S(0.0f), dp + d < t - tp));
        if (!check_overstep) over = hn::FirstN(df, 0);
        const VF t_over = tp + gmax(dp, S(mp.min_step));
        const VF eps_t = gmax(S(mp.eps), S(rule.grow) * t);
        const MF hit = hn::AndNot(over, hn::Or(d < eps_t, t + d == t));
        const VF plain = gmax(d, S(mp.min_step));
        VF slope_next = slope;
        VF len = ProposedLength(rule, t, d, tp, dp, plain, slope_next);
        if (check_end) len = hn::IfThenElse(t + len >= t_stop, plain, len);
        // a lane that neither hit nor was undone steps from t by len (a hit's state is retired
        // below as it is)
        const VF t_next = hn::IfThenElse(over, t_over, t + len);
        const MF relaxed_next = hn::AndNot(over, len > plain);
        const VF tp_next = hn::IfThenElse(over, tp, t), dp_next = hn::IfThenElse(over, dp, d);
        slope_next = hn::IfThenElse(over, S(-1.0f), slope_next);
        const MF running =
            hn::And(t_next < t_stop, hn::RebindMask(df, steps < hn::Set(di, mp.max_steps)));
        const MF keep = hn::And(live, hn::AndNot(hit, running));

        // retire the lanes that hit or stopped, with their state as march() returns it
        const MF leaves = hn::AndNot(keep, live);
        if (!hn::AllFalse(df, leaves)) {
            const VI code =
                hn::IfThenElse(hn::RebindMask(di, hit), hn::Set(di, kHit), hn::Set(di, kStopped));
            alignas(64) std::int32_t state[kMaxN], sv[kMaxN];
            alignas(64) float tv[kMaxN], tpv[kMaxN], dpv[kMaxN];
            hn::Store(hn::IfThenElseZero(hn::RebindMask(di, leaves), code), di, state);
            hn::Store(t, df, tv), hn::Store(tp, df, tpv), hn::Store(dp, df, dpv);
            hn::Store(steps, di, sv);
            for (int k = 0; k < N; ++k) {
                if (state[k] == kMarching) continue;
                Trace& tr = out[L.ray[i + k]];
                tr.steps = sv[k];
                if (state[k] == kHit) {
                    tr.hit = true;
                    hits[L.ray[i + k]] = {true,        tv[k],  sv[k], leaf[i + k],
                                          dist[i + k], tpv[k], dpv[k]};
                }
            }
        }

        const VI relaxed_bits =
            hn::IfThenElseZero(hn::RebindMask(di, relaxed_next), hn::Set(di, 1));
        if (kept == i && hn::AllTrue(df, keep)) { // the common case: nothing moves but the state
            hn::Store(t_next, df, L.t + i), hn::Store(tp_next, df, L.t_prev + i);
            hn::Store(dp_next, df, L.d_prev + i), hn::Store(slope_next, df, L.slope + i);
            hn::Store(steps, di, L.steps + i), hn::Store(relaxed_bits, di, L.relaxed + i);
            kept += N;
            continue;
        }
        // the others close up in order (kept <= i: the stores land on lanes already read)
        const MI keep_i = hn::RebindMask(di, keep);
        hn::CompressBlendedStore(t_next, keep, df, L.t + kept);
        hn::CompressBlendedStore(tp_next, keep, df, L.t_prev + kept);
        hn::CompressBlendedStore(dp_next, keep, df, L.d_prev + kept);
        hn::CompressBlendedStore(t_stop, keep, df, L.t_stop + kept);
        hn::CompressBlendedStore(slope_next, keep, df, L.slope + kept);
        hn::CompressBlendedStore(hn::Load(df, L.ox + i), keep, df, L.ox + kept);
        hn::CompressBlendedStore(hn::Load(df, L.oy + i), keep, df, L.oy + kept);
        hn::CompressBlendedStore(hn::Load(df, L.oz + i), keep, df, L.oz + kept);
        hn::CompressBlendedStore(hn::Load(df, L.dx + i), keep, df, L.dx + kept);
        hn::CompressBlendedStore(hn::Load(df, L.dy + i), keep, df, L.dy + kept);
        hn::CompressBlendedStore(hn::Load(df, L.dz + i), keep, df, L.dz + kept);
        hn::CompressBlendedStore(steps, keep_i, di, L.steps + kept);
        hn::CompressBlendedStore(relaxed_bits, keep_i, di, L.relaxed + kept);
        kept += int(hn::CompressBlendedStore(hn::Load(di, L.ray + i), keep_i, di, L.ray + kept));
    }
    L.active = kept;
}

} // namespace HWY_NAMESPACE
} // namespace marcher
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marcher {

HWY_EXPORT(MarchPoints);
HWY_EXPORT(MarchStep);

MarchLanes::MarchLanes() {
    std::memset(static_cast<void*>(this), 0, sizeof(*this));
}

bool simd_march_covers(const Program& prog, const MarchParams& mp) {
    return !(prog.all_bounds && mp.tracer.kind == Tracer::Segment);
}

void simd_march_points(const MarchLanes& lanes, PointBatch& pts) {
    HWY_DYNAMIC_DISPATCH(MarchPoints)(lanes, pts);
}

void simd_march_step(const Program& prog, const MarchParams& mp, MarchLanes& lanes, const float* d,
                     const int* leaf, Trace* out, Hit* hits) {
    HWY_DYNAMIC_DISPATCH(MarchStep)(prog, mp, lanes, d, leaf, out, hits);
}

} // namespace marcher
#endif // HWY_ONCE
