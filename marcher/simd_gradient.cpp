// simd_gradient.h's lane Duals, once per Highway target (foreach_target.h, as simd_eval.cpp).
// Each operation mirrors dual.h's (namespace math) operation for operation, and each leaf
// sdf.h's formula: keep them in step (simd_gradient_test.cpp fails on any bit of difference).
#include "marcher/simd_gradient.h"

#include "marcher/simd_eval.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marcher/simd_gradient.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

#include "marcher/simd_ops.h" // per target: the types, S(), gmin, gmax, gabs, to_leaf_frame

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {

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
// Dual - float, Dual + Dual, Dual * float
HWY_INLINE DV sub(DV a, float b) {
    return {a.v - S(b), a.gx, a.gy, a.gz};
}
HWY_INLINE DV add(DV a, DV b) {
    return {a.v + b.v, a.gx + b.gx, a.gy + b.gy, a.gz + b.gz};
}
HWY_INLINE DV mul(DV a, float b) {
    return {a.v * S(b), a.gx * S(b), a.gy * S(b), a.gz * S(b)};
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

template <Op op>
HWY_INLINE DV local_sdf(const Instr& in, DV3 p) {
    const glm::vec4 a = in.param;
    if constexpr (op == Op::Sphere) return sub(dlength(p), a.x);           // sdSphere
    if constexpr (op == Op::Plane) return sub(ddot(p, glm::vec3(a)), a.w); // sdPlane
    // sdBox: q = abs(p) - b; length(max(q, 0)) + min(max(q.x, max(q.y, q.z)), 0)
    const DV3 q{sub(dabs(p.x), a.x), sub(dabs(p.y), a.y), sub(dabs(p.z), a.z)};
    return add(dlength({dmax(q.x, 0.0f), dmax(q.y, 0.0f), dmax(q.z, 0.0f)}),
               dmin(dmax(q.x, dmax(q.y, q.z)), 0.0f));
}

// eval_batch_gradient.h's leaf_gradient_lanes<op>, a vector at a time.
template <Op op>
void LeafLanes(const Instr& in, int index, const PointBatch& pts, int n, float* v, float* gx,
               float* gy, float* gz, int* tag) {
    const DF df;
    const DI di;
    const int N = int(hn::Lanes(df));
    const glm::mat3& m = in.xf.to_local;
    for (int i = 0; i < n; i += N) {
        const MF live = hn::FirstN(df, size_t(n - i));
        const P3 w{hn::MaskedLoad(live, df, pts.x + i), hn::MaskedLoad(live, df, pts.y + i),
                   hn::MaskedLoad(live, df, pts.z + i)};
        const DV d = mul(local_sdf<op>(in, variable(to_leaf_frame(in, w))), in.xf.scale);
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

bool LeafGradient(const Instr& in, int index, const PointBatch& pts, int n, float* v, float* gx,
                  float* gy, float* gz, int* tag) {
    switch (in.op) {
    case Op::Sphere:
        LeafLanes<Op::Sphere>(in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    case Op::Box:
        LeafLanes<Op::Box>(in, index, pts, n, v, gx, gy, gz, tag);
        return true;
    case Op::Plane:
        LeafLanes<Op::Plane>(in, index, pts, n, v, gx, gy, gz, tag);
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

bool simd_leaf_gradient(const Instr& in, int index, const PointBatch& pts, int n, float* v,
                        float* gx, float* gy, float* gz, int* tag) {
    if (!simd_enabled()) return false;
    return HWY_DYNAMIC_DISPATCH(LeafGradient)(in, index, pts, n, v, gx, gy, gz, tag);
}

} // namespace marcher
#endif // HWY_ONCE
