// simd_gradient.h's lane Duals, once per Highway target (foreach_target.h, as simd_eval.cpp).
// Each operation mirrors dual.h's (namespace math) operation for operation, and each leaf
// its formula's (sdf.h, sdf_procedural.h, noise.h): keep them in step (simd_gradient_test.cpp fails
// on any bit of difference).
#include "marcher/simd_gradient.h"

#include "marcher/sdf_procedural.h" // kPerlinBound
#include "marcher/simd_eval.h"

#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marcher/simd_gradient.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

#include "marcher/simd_noise.h" // per target: perlin's cell and corner hashes
#include "marcher/simd_ops.h"   // per target: the types, S(), gmin, gmax, gabs, to_leaf_frame

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {

// The emulated targets (EMU128, SCALAR) loop over lanes in every operation: inlined into
// perlin, the Dual helpers made one function so large that clang's sanitizer build spent 20 s
// in IndVarSimplify on it alone. There they stay out of line (a fallback's speed matters
// little); the vector targets inline them.
#undef MARCHER_GRAD_HELPER
#if HWY_TARGET == HWY_EMU128 || HWY_TARGET == HWY_SCALAR
#define MARCHER_GRAD_HELPER HWY_NOINLINE
#else
#define MARCHER_GRAD_HELPER HWY_INLINE
#endif

// A Dual per lane: the value and its gradient's three components.
struct DV {
    VF v, gx, gy, gz;
};
struct DV3 {
    DV x, y, z;
};

HWY_INLINE DV constant(VF v) {
    const VF zero = hn::Zero(DF());
    return {v, zero, zero, zero};
}
// dual_variable: gradients e_x, e_y, e_z.
HWY_INLINE DV3 variable(P3 q) {
    const VF zero = hn::Zero(DF()), one = S(1.0f);
    return {{q.x, one, zero, zero}, {q.y, zero, one, zero}, {q.z, zero, zero, one}};
}
HWY_INLINE DV select(MF m, DV a, DV b) {
    return {hn::IfThenElse(m, a.v, b.v), hn::IfThenElse(m, a.gx, b.gx),
            hn::IfThenElse(m, a.gy, b.gy), hn::IfThenElse(m, a.gz, b.gz)};
}
// dual.h's arithmetic. A float operand is a constant: a VF of one value per lane (noise's
// quadrant, the lattice cell) or a float. Dual * Dual's gradient a.g b.v + a.v b.g is a sum of
// two products, so either operand order gives its bits.
HWY_INLINE DV neg(DV a) {
    return {hn::Neg(a.v), hn::Neg(a.gx), hn::Neg(a.gy), hn::Neg(a.gz)};
}
HWY_INLINE DV add(DV a, DV b) {
    return {a.v + b.v, a.gx + b.gx, a.gy + b.gy, a.gz + b.gz};
}
HWY_INLINE DV sub(DV a, DV b) {
    return {a.v - b.v, a.gx - b.gx, a.gy - b.gy, a.gz - b.gz};
}
HWY_INLINE DV mul(DV a, DV b) {
    return {a.v * b.v, a.gx * b.v + a.v * b.gx, a.gy * b.v + a.v * b.gy, a.gz * b.v + a.v * b.gz};
}
HWY_INLINE DV add(DV a, VF b) { // Dual + float, and float + Dual
    return {a.v + b, a.gx, a.gy, a.gz};
}
HWY_INLINE DV sub(DV a, VF b) {
    return {a.v - b, a.gx, a.gy, a.gz};
}
HWY_INLINE DV sub(VF a, DV b) { // float - Dual: {a - b.v, -b.g}
    return {a - b.v, hn::Neg(b.gx), hn::Neg(b.gy), hn::Neg(b.gz)};
}
HWY_INLINE DV mul(DV a, VF b) { // Dual * float, and float * Dual
    return {a.v * b, a.gx * b, a.gy * b, a.gz * b};
}
HWY_INLINE DV div(DV a, VF b) {
    return {a.v / b, a.gx / b, a.gy / b, a.gz / b};
}
HWY_INLINE DV add(DV a, float b) {
    return add(a, S(b));
}
HWY_INLINE DV sub(DV a, float b) {
    return sub(a, S(b));
}
HWY_INLINE DV sub(float a, DV b) {
    return sub(S(a), b);
}
HWY_INLINE DV mul(DV a, float b) {
    return mul(a, S(b));
}
HWY_INLINE DV3 mul(DV3 a, float b) {
    return {mul(a.x, b), mul(a.y, b), mul(a.z, b)};
}
// abs: a.v > 0 ? g : (a.v < 0 ? -g : 0)
HWY_INLINE DV dabs(DV a) {
    const VF zero = hn::Zero(DF());
    const MF pos = a.v > zero, neg = a.v < zero;
    const auto pick = [&](VF g) {
        return hn::IfThenElse(pos, g, hn::IfThenElse(neg, hn::Neg(g), zero));
    };
    return {gabs(a.v), pick(a.gx), pick(a.gy), pick(a.gz)};
}
// max(a, b) = a.v < b ? Dual(b) : a; min(a, b) = b < a.v ? Dual(b) : a; max of Duals likewise
HWY_INLINE DV dmax(DV a, float b) {
    return select(a.v < S(b), constant(S(b)), a);
}
HWY_INLINE DV dmin(DV a, float b) {
    return select(S(b) < a.v, constant(S(b)), a);
}
HWY_INLINE DV dmax(DV a, DV b) {
    return select(a.v < b.v, b, a);
}
HWY_INLINE DV dmin(DV a, DV b) {
    return select(b.v < a.v, b, a);
}
// clamp = min(max(a, lo), hi)
HWY_INLINE DV dclamp(DV a, float lo, float hi) {
    return dmin(dmax(a, lo), hi);
}
// length(DualVec3): v = |value|, g = v > 0 ? (x.v x.g + y.v y.g + z.v z.g) / v : 0
HWY_INLINE DV dlength(DV3 a) {
    const VF v = len3(a.x.v, a.y.v, a.z.v);
    const MF pos = v > hn::Zero(DF());
    const auto part = [&](VF x, VF y, VF z) {
        return hn::IfThenElseZero(pos, ((a.x.v * x + a.y.v * y) + a.z.v * z) / v);
    };
    return {v, part(a.x.gx, a.y.gx, a.z.gx), part(a.x.gy, a.y.gy, a.z.gy),
            part(a.x.gz, a.y.gz, a.z.gz)};
}
// dot(DualVec3, vec3): v = glm's dot of the values, g = x.g n.x + y.g n.y + z.g n.z
HWY_INLINE DV ddot(DV3 a, glm::vec3 n) {
    const auto part = [&](VF x, VF y, VF z) { return (x * S(n.x) + y * S(n.y)) + z * S(n.z); };
    return {part(a.x.v, a.y.v, a.z.v), part(a.x.gx, a.y.gx, a.z.gx), part(a.x.gy, a.y.gy, a.z.gy),
            part(a.x.gz, a.y.gz, a.z.gz)};
}

// noise.h's noise_sin_quadrant<kQuarterTurns, Dual>: the quadrant k from the value alone (a
// constant per lane), then the polynomials' Duals, the quadrant's select and the clamp.
template <int kQuarterTurns>
HWY_NOINLINE DV noise_sin_quadrant(DV x) {
    const VF k = hn::Floor(x.v * S(0.636619772f) + S(0.5f));
    const DV r = sub(sub(sub(x, k * S(1.5703125f)), k * S(4.837512969970703125e-4f)),
                     k * S(7.54978995489188216e-8f));
    const DV r2 = mul(r, r);
    // r + r r2 (A + r2 (B + r2 C)) and (1 - 0.5 r2) + r2 r2 (D + r2 (E + r2 F))
    const DV s = add(r, mul(mul(r, r2), add(mul(r2, add(mul(r2, -1.95152959e-4f), 8.33216087e-3f)),
                                            -1.66666546e-1f)));
    const DV c = add(sub(1.0f, mul(r2, 0.5f)),
                     mul(mul(r2, r2), add(mul(r2, add(mul(r2, 2.44331571e-5f), -1.38873163e-3f)),
                                          4.16666457e-2f)));
    const VF kq = kQuarterTurns == 0 ? k : k + S(float(kQuarterTurns));
    const VF q = kq - S(4.0f) * hn::Floor(S(0.25f) * kq);
    const DV v = select(hn::Or(q == S(0.0f), q == S(2.0f)), s, c);
    return dclamp(select(q >= S(2.0f), neg(v), v), -1.0f, 1.0f);
}

// sdf_procedural.h's displaced_bound<Dual>, its three regimes selected per lane.
HWY_INLINE DV displaced_bound(DV len, float radius, float reach, DV v, float inv_lipschitz) {
    const DV far = sub(len, radius + reach);
    const DV near = mul(v, inv_lipschitz);
    const DV shell = dmin(dmax(far, near), sub(2.0f * reach, far));
    return select(far.v > S(reach), far, select(far.v > hn::Zero(DF()), shell, near));
}

// noise.h's perlin_fade and perlin_lerp.
MARCHER_GRAD_HELPER DV perlin_fade(DV t) {
    return mul(mul(mul(t, t), t), add(mul(t, sub(mul(t, 6.0f), 15.0f)), 10.0f));
}
MARCHER_GRAD_HELPER DV perlin_lerp(DV t, DV a, DV b) {
    return add(a, mul(t, sub(b, a)));
}

// noise.h's perlin_grad_dot<Dual>: +-u +-v, value and gradient alike, so simd_eval.cpp's
// selects (which give the switch's bits; its comment says why) serve all four components.
MARCHER_GRAD_HELPER DV perlin_grad_dot(VI h, DV x, DV y, DV z) {
    const DI di;
    h = hn::And(h, hn::Set(di, 15));
    const auto is = [&](int k) { return hn::RebindMask(DF(), h == hn::Set(di, k)); };
    const MF xy = hn::Or(is(12), is(13));
    const MF u_x = hn::Or(hn::RebindMask(DF(), h < hn::Set(di, 8)), xy);
    const MF v_y = hn::Or(hn::RebindMask(DF(), h < hn::Set(di, 4)), xy);
    const MF bit0 = hn::RebindMask(DF(), hn::And(h, hn::Set(di, 1)) != hn::Zero(di));
    const MF bit1 = hn::RebindMask(DF(), hn::And(h, hn::Set(di, 2)) != hn::Zero(di));
    const MF neg_u = hn::Or(bit0, is(14));
    const MF neg_v = hn::AndNot(is(14), bit1);
    const auto part = [&](VF px, VF py, VF pz) {
        const VF u = hn::IfThenElse(u_x, px, py), v = hn::IfThenElse(v_y, py, pz);
        return hn::IfThenElse(neg_u, hn::Neg(u), u) + hn::IfThenElse(neg_v, hn::Neg(v), v);
    };
    return {part(x.v, y.v, z.v), part(x.gx, y.gx, z.gx), part(x.gy, y.gy, z.gy),
            part(x.gz, y.gz, z.gz)};
}

// noise.h's perlin<DualVec3>: the cell and the corner hashes from the value (simd_noise.h),
// the fractional position, fades, corner values and lerps as Duals.
HWY_NOINLINE DV perlin(const std::int32_t* pairs, DV3 p) {
    const VF flx = hn::Floor(p.x.v), fly = hn::Floor(p.y.v), flz = hn::Floor(p.z.v);
    const DV fx = sub(p.x, flx), fy = sub(p.y, fly), fz = sub(p.z, flz);
    const CornerHashes c =
        perlin_hashes(pairs, perlin_cell(flx), perlin_cell(fly), perlin_cell(flz));
    const DV u = perlin_fade(fx), v = perlin_fade(fy), w = perlin_fade(fz);
    const DV x0 = fx, x1 = sub(fx, 1.0f);
    const DV y0 = fy, y1 = sub(fy, 1.0f);
    const DV z0 = fz, z1 = sub(fz, 1.0f);
    const DV n000 = perlin_grad_dot(c.h[0], x0, y0, z0);
    const DV n100 = perlin_grad_dot(c.h[1], x1, y0, z0);
    const DV n010 = perlin_grad_dot(c.h[2], x0, y1, z0);
    const DV n110 = perlin_grad_dot(c.h[3], x1, y1, z0);
    const DV n001 = perlin_grad_dot(c.h[4], x0, y0, z1);
    const DV n101 = perlin_grad_dot(c.h[5], x1, y0, z1);
    const DV n011 = perlin_grad_dot(c.h[6], x0, y1, z1);
    const DV n111 = perlin_grad_dot(c.h[7], x1, y1, z1);
    const DV nx00 = perlin_lerp(u, n000, n100), nx10 = perlin_lerp(u, n010, n110);
    const DV nx01 = perlin_lerp(u, n001, n101), nx11 = perlin_lerp(u, n011, n111);
    return perlin_lerp(w, perlin_lerp(v, nx00, nx10), perlin_lerp(v, nx01, nx11));
}

// noise.h's fbm<DualVec3> with lacunarity 2 and gain 1/2, as sdPerlinSphere calls it; the sum
// starts as the constant 0, as there (0 + x turns a -0 into +0).
HWY_NOINLINE DV fbm(const std::int32_t* perm, DV3 p, int octaves) {
    DV sum = constant(hn::Zero(DF()));
    float norm = 0.0f, amp = 1.0f, freq = 1.0f;
    for (int i = 0; i < (octaves < 1 ? 1 : octaves); ++i) {
        sum = add(sum, mul(perlin(perm, mul(p, freq)), amp));
        norm += glm::abs(amp);
        amp *= 0.5f;
        freq *= 2.0f;
    }
    return div(sum, S(norm));
}

// eval.h's displaced spheres: the Dual of sdPerturbedSphere or sdPerlinSphere where the
// `len - (radius + reach) > reach` cut does not take S(0) (computed only where some live lane
// needs it: the scalar branch, per vector), then displaced_bound.
template <Op op>
HWY_NOINLINE DV displaced_sdf(PermPairs& table, const Instr& in, DV3 p, MF live) {
    const glm::vec4 a = in.param;
    const DV len = dlength(p);
    const float reach = op == Op::PerturbedSphere ? glm::abs(a.y) : glm::abs(a.y) * kPerlinBound;
    const MF cut = sub(len, a.x + reach).v > S(reach);
    DV v = constant(hn::Zero(DF()));
    if (!hn::AllTrue(DF(), hn::Or(cut, hn::Not(live)))) {
        DV sd;
        if constexpr (op == Op::PerturbedSphere) { // |p| - r + c sin sin sin, left to right
            const auto sine = [&](DV x) { return noise_sin_quadrant<0>(add(mul(x, a.z), a.w)); };
            sd = add(sub(len, a.x), mul(mul(mul(sine(p.x), a.y), sine(p.y)), sine(p.z)));
        } else { // |p| - r + a fbm(f p)
            sd = add(sub(len, a.x), mul(fbm(table.get(), mul(p, a.z), int(a.w)), a.y));
        }
        v = select(cut, constant(hn::Zero(DF())), sd);
    }
    return displaced_bound(len, a.x, reach, v, in.inv_lipschitz);
}

template <Op op>
HWY_INLINE DV local_sdf(PermPairs& table, const Instr& in, DV3 p, MF live) {
    const glm::vec4 a = in.param;
    if constexpr (op == Op::PerturbedSphere || op == Op::PerlinSphere)
        return displaced_sdf<op>(table, in, p, live);
    if constexpr (op == Op::Sphere) return sub(dlength(p), a.x);           // sdSphere
    if constexpr (op == Op::Plane) return sub(ddot(p, glm::vec3(a)), a.w); // sdPlane
    // sdBox: q = abs(p) - b; length(max(q, 0)) + min(max(q.x, max(q.y, q.z)), 0)
    const DV3 q{sub(dabs(p.x), a.x), sub(dabs(p.y), a.y), sub(dabs(p.z), a.z)};
    return add(dlength({dmax(q.x, 0.0f), dmax(q.y, 0.0f), dmax(q.z, 0.0f)}),
               dmin(dmax(q.x, dmax(q.y, q.z)), 0.0f));
}

// eval_batch_gradient.h's leaf_gradient_lanes<op>, a vector at a time.
template <Op op>
void LeafLanes(const Program& prog, const Instr& in, int index, const PointBatch& pts, int n,
               float* v, float* gx, float* gy, float* gz, int* tag) {
    const DF df;
    const DI di;
    const int N = int(hn::Lanes(df));
    const glm::mat3& m = in.xf.to_local;
    PermPairs table{prog.noise};
    for (int i = 0; i < n; i += N) {
        const MF live = hn::FirstN(df, size_t(n - i));
        // whole vectors (kBatch is a multiple of N), unaligned: PointBatch's arrays are floats
        // (SSE4's MaskedLoad is an aligned load); lanes at n and beyond are zeroed, not used
        const P3 w{hn::IfThenElseZero(live, hn::LoadU(df, pts.x + i)),
                   hn::IfThenElseZero(live, hn::LoadU(df, pts.y + i)),
                   hn::IfThenElseZero(live, hn::LoadU(df, pts.z + i))};
        const DV d =
            mul(local_sdf<op>(table, in, variable(to_leaf_frame(in, w)), live), in.xf.scale);
        VF x = d.gx, y = d.gy, z = d.gz;
        if (!in.translate_only) { // g * to_local, glm's row vector times mat3
            x = (S(m[0][0]) * d.gx + S(m[0][1]) * d.gy) + S(m[0][2]) * d.gz;
            y = (S(m[1][0]) * d.gx + S(m[1][1]) * d.gy) + S(m[1][2]) * d.gz;
            z = (S(m[2][0]) * d.gx + S(m[2][1]) * d.gy) + S(m[2][2]) * d.gz;
        }
        hn::BlendedStore(d.v, live, df, v + i);
        hn::BlendedStore(x, live, df, gx + i);
        hn::BlendedStore(y, live, df, gy + i);
        hn::BlendedStore(z, live, df, gz + i);
        hn::BlendedStore(hn::Set(di, index), hn::RebindMask(di, live), di, tag + i);
    }
}

bool LeafGradient(const Program& prog, const Instr& in, int index, const PointBatch& pts, int n,
                  float* v, float* gx, float* gy, float* gz, int* tag) {
    switch (in.op) {
    case Op::Sphere:
        LeafLanes<Op::Sphere>(prog, in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    case Op::Box:
        LeafLanes<Op::Box>(prog, in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    case Op::Plane:
        LeafLanes<Op::Plane>(prog, in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    case Op::PerturbedSphere:
        LeafLanes<Op::PerturbedSphere>(prog, in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    case Op::PerlinSphere:
        LeafLanes<Op::PerlinSphere>(prog, in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    default:
        return false;
    }
}

} // namespace HWY_NAMESPACE
} // namespace marcher
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marcher {

HWY_EXPORT(LeafGradient);

bool simd_leaf_gradient(const Program& prog, const Instr& in, int index, const PointBatch& pts,
                        int n, float* v, float* gx, float* gy, float* gz, int* tag) {
    if (!simd_enabled()) return false;
    return HWY_DYNAMIC_DISPATCH(LeafGradient)(prog, in, index, pts, n, v, gx, gy, gz, tag);
}

} // namespace marcher
#endif // HWY_ONCE
