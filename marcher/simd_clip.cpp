// simd_clip.h's ray clipping, once per Highway target (foreach_target.h includes this file
// again for each target, as simd_eval.cpp); the dispatch and the program's uniform checks are
// compiled once (HWY_ONCE). Every function here mirrors ray_clip.h operation for operation:
// keep them in step (simd_clip_test.cpp fails on any bit of difference).
#include "marcher/simd_clip.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marcher/simd_clip.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

#include "marcher/simd_ops.h" // per target: the types, S(), gmin, gmax, gabs, len3, dot3

// region_leaf is inlined into the program's loop in the Release build: out of line, a ray took
// 4.6 against 3.5 ns on AVX3 and 24 against 7 ns on AVX2 (spheres.json's regions). Under the
// sanitizers it is out of line: clang (-O1) then compiles this file in 11 s instead of 71 s,
// and speed does not matter there.
#ifndef MARCHER_CLIP_LEAF
#if defined(__SANITIZE_ADDRESS__)
#define MARCHER_CLIP_LEAF HWY_NOINLINE
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MARCHER_CLIP_LEAF HWY_NOINLINE
#endif
#endif
#ifndef MARCHER_CLIP_LEAF
#define MARCHER_CLIP_LEAF HWY_INLINE
#endif
#endif

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {

struct IntervalV {
    VF lo, hi;
};

HWY_INLINE IntervalV empty_v() {
    return {S(1.0f), hn::Zero(DF())};
}

// detail::within_radius: both sides of each branch, then the selects.
HWY_INLINE IntervalV within_radius(P3 w, P3 u, VF r) {
    const VF a = dot3(u, u);
    const MF tiny = hn::Not(a > S(1e-12f));
    const MF inside = dot3(w, w) <= r * r;
    const VF mid = hn::Neg(dot3(w, u)) / a;
    const P3 closest{w.x + mid * u.x, w.y + mid * u.y, w.z + mid * u.z};
    const VF disc = r * r - dot3(closest, closest);
    const MF miss = disc < hn::Zero(DF());
    const VF half = hn::Sqrt(disc / a);
    const IntervalV e = empty_v();
    const VF lo = hn::IfThenElse(miss, e.lo, mid - half);
    const VF hi = hn::IfThenElse(miss, e.hi, mid + half);
    return {hn::IfThenElse(tiny, hn::IfThenElse(inside, S(-kUnbounded), e.lo), lo),
            hn::IfThenElse(tiny, hn::IfThenElse(inside, S(kUnbounded), e.hi), hi)};
}

// detail::region_leaf: any op but Ball, Box and Cylinder is a HalfSpace, as there.
MARCHER_CLIP_LEAF IntervalV region_leaf(const RegionInstr& in, float grow, P3 o, P3 d) {
    const glm::vec3 a(in.a);
    if (in.op == RegionOp::Ball) {
        const P3 w = sub3(o, a);
        const float r = in.a.w + grow;
        return within_radius(w, d, S(r) + S(1e-5f) * (S(r) + len3(w.x, w.y, w.z)));
    }
    if (in.op == RegionOp::Box) {
        const glm::vec3 lo = a - grow, hi = in.axis + grow;
        const P3 wl = sub3(o, lo);
        const VF slack = S(1e-5f) * (S(glm::length(hi - lo)) + len3(wl.x, wl.y, wl.z));
        const VF ok[3] = {o.x, o.y, o.z}, dk[3] = {d.x, d.y, d.z};
        VF tlo = S(-kUnbounded), thi = S(kUnbounded);
        MF out = hn::FirstN(DF(), 0); // a parallel axis with the origin outside its slab
        for (int k = 0; k < 3; ++k) {
            const VF l = S(lo[k]) - slack, h = S(hi[k]) + slack;
            const MF parallel = gabs(dk[k]) < S(1e-12f);
            out = hn::Or(out, hn::And(parallel, hn::Or(ok[k]<l, ok[k]> h)));
            const VF t0 = (l - ok[k]) / dk[k], t1 = (h - ok[k]) / dk[k];
            tlo = hn::IfThenElse(parallel, tlo, gmax(tlo, gmin(t0, t1)));
            thi = hn::IfThenElse(parallel, thi, gmin(thi, gmax(t0, t1)));
        }
        const IntervalV e = empty_v();
        return {hn::IfThenElse(out, e.lo, tlo), hn::IfThenElse(out, e.hi, thi)};
    }
    if (in.op == RegionOp::Cylinder) {
        const P3 w = sub3(o, a);
        const VF ws = dot3(w, in.axis), ds = dot3(d, in.axis);
        const glm::vec3 x = in.axis;
        const P3 wp{w.x - ws * S(x.x), w.y - ws * S(x.y), w.z - ws * S(x.z)};
        const P3 up{d.x - ds * S(x.x), d.y - ds * S(x.y), d.z - ds * S(x.z)};
        const float r = in.a.w + grow;
        return within_radius(wp, up, S(r) + S(1e-5f) * (S(r) + len3(wp.x, wp.y, wp.z)));
    }
    const VF mo = dot3(o, a), mv = dot3(d, a);
    const VF gap = S(in.a.w + grow) - mo;
    const VF room = gap + S(1e-5f) * ((S(glm::abs(in.a.w)) + gabs(mo)) + S(grow));
    const MF parallel = gabs(mv) < S(1e-12f), keeps = room >= hn::Zero(DF());
    const MF rising = mv > hn::Zero(DF());
    const VF t = room / mv;
    const IntervalV e = empty_v();
    return {hn::IfThenElse(parallel, hn::IfThenElse(keeps, S(-kUnbounded), e.lo),
                           hn::IfThenElse(rising, S(-kUnbounded), t)),
            hn::IfThenElse(parallel, hn::IfThenElse(keeps, S(kUnbounded), e.hi),
                           hn::IfThenElse(rising, t, S(kUnbounded)))};
}

// One vector of rays: the N lanes at o[0..2][0..N) and d[0..2][0..N), `valid` of them real.
// The program is well-formed here (RayIntervals' caller checked it).
HWY_INLINE IntervalV interval_vector(const RayRegions& regions, float eps, const float* const* o,
                                     const float* const* d, int valid, const BvhNode* nodes,
                                     const BvhItem* items) {
    const DF df;
    const P3 vo{hn::LoadU(df, o[0]), hn::LoadU(df, o[1]), hn::LoadU(df, o[2])};
    const P3 vd{hn::LoadU(df, d[0]), hn::LoadU(df, d[1]), hn::LoadU(df, d[2])};
    IntervalV stack[kMaxRegionStack];
    int sp = 0;
    for (int i = 0; i < regions.count; ++i) {
        const RegionInstr& in = regions.code[i];
        if (in.op == RegionOp::Union || in.op == RegionOp::Intersection) {
            const IntervalV b = stack[--sp], a = stack[sp - 1];
            if (in.op == RegionOp::Union) {
                const MF ea = a.lo > a.hi, eb = b.lo > b.hi;
                stack[sp - 1] = {
                    hn::IfThenElse(ea, b.lo, hn::IfThenElse(eb, a.lo, gmin(a.lo, b.lo))),
                    hn::IfThenElse(ea, b.hi, hn::IfThenElse(eb, a.hi, gmax(a.hi, b.hi)))};
            } else {
                stack[sp - 1] = {gmax(a.lo, b.lo), gmin(a.hi, b.hi)};
            }
            continue;
        }
        if (in.op == RegionOp::Hierarchy) { // per lane, scalar: a traversal each
            HWY_ALIGN float lo[hn::MaxLanes(df)], hi[hn::MaxLanes(df)];
            for (int j = 0; j < int(hn::Lanes(df)); ++j) {
                const Interval t =
                    j < valid ? detail::hierarchy_interval(
                                    int(in.a.x), nodes, items, eps,
                                    Ray{{o[0][j], o[1][j], o[2][j]}, {d[0][j], d[1][j], d[2][j]}})
                              : Interval{1.0f, 0.0f};
                lo[j] = t.lo, hi[j] = t.hi;
            }
            stack[sp++] = {hn::Load(df, lo), hn::Load(df, hi)};
            continue;
        }
        stack[sp++] = region_leaf(in, in.inflate + eps, vo, vd);
    }
    if (sp == 0) return {hn::Zero(df), S(kUnbounded)}; // not reached (count > 0): for GCC
    return {gmax(stack[0].lo, hn::Zero(df)), stack[0].hi};
}

void RayIntervals(const RayRegions& regions, float eps, const RayLanes& rays, int n,
                  float* HWY_RESTRICT lo, float* HWY_RESTRICT hi, const BvhNode* nodes,
                  const BvhItem* items) {
    const DF df;
    const int N = int(hn::Lanes(df));
    for (int i = 0; i < n; i += N) {
        const int rem = n - i;
        if (rem >= N) {
            const float* o[3] = {rays.ox + i, rays.oy + i, rays.oz + i};
            const float* d[3] = {rays.dx + i, rays.dy + i, rays.dz + i};
            const IntervalV t = interval_vector(regions, eps, o, d, N, nodes, items);
            hn::StoreU(t.lo, df, lo + i);
            hn::StoreU(t.hi, df, hi + i);
            continue;
        }
        // The last, partial vector: its rays copied into zero-padded lanes, so that the
        // caller's lanes past n are never read and no garbage enters the arithmetic.
        HWY_ALIGN float pad[6][hn::MaxLanes(df)] = {};
        const float* src[6] = {rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz};
        for (int c = 0; c < 6; ++c)
            for (int j = 0; j < rem; ++j) pad[c][j] = src[c][i + j];
        const float* o[3] = {pad[0], pad[1], pad[2]};
        const float* d[3] = {pad[3], pad[4], pad[5]};
        const IntervalV t = interval_vector(regions, eps, o, d, rem, nodes, items);
        HWY_ALIGN float tlo[hn::MaxLanes(df)], thi[hn::MaxLanes(df)];
        hn::Store(t.lo, df, tlo);
        hn::Store(t.hi, df, thi);
        for (int j = 0; j < rem; ++j) lo[i + j] = tlo[j], hi[i + j] = thi[j];
    }
}

} // namespace HWY_NAMESPACE
} // namespace marcher
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marcher {

HWY_EXPORT(RayIntervals);

namespace {
// Whether ray_interval runs the whole program rather than returning [0, kUnbounded) for every
// ray: no combinator short of operands, no Hierarchy without the hierarchy. (A program that
// would overflow kMaxRegionStack, which build_regions never emits and ray_interval does not
// check, clips nothing here either.) Uniform across rays, so decided once, here.
bool runs_whole_program(const RayRegions& regions, const BvhNode* nodes, const BvhItem* items) {
    if (regions.count == 0) return false;
    int sp = 0;
    for (int i = 0; i < regions.count; ++i) {
        const RegionOp op = regions.code[i].op;
        if (op == RegionOp::Union || op == RegionOp::Intersection) {
            if (sp < 2) return false;
            --sp;
            continue;
        }
        if (op == RegionOp::Hierarchy && (!nodes || !items)) return false;
        if (sp == kMaxRegionStack) return false;
        ++sp;
    }
    return true;
}
} // namespace

void simd_ray_intervals(const RayRegions& regions, float eps, const RayLanes& rays, int n,
                        float* lo, float* hi, const BvhNode* nodes, const BvhItem* items) {
    if (!runs_whole_program(regions, nodes, items)) {
        for (int i = 0; i < n; ++i) lo[i] = 0.0f, hi[i] = kUnbounded;
        return;
    }
    HWY_DYNAMIC_DISPATCH(RayIntervals)(regions, eps, rays, n, lo, hi, nodes, items);
}

} // namespace marcher
#endif // HWY_ONCE
