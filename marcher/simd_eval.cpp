// simd_eval.h's interpreter, once per Highway target: foreach_target.h includes this file again
// for each target in HWY_TARGETS, with HWY_NAMESPACE naming it; the dispatch table and the
// plain-C++ entry points are compiled once (HWY_ONCE). Every function here mirrors one of
// eval.h / sdf.h / csg.h / sdf_procedural.h / noise.h operation for operation: keep them in
// step (simd_eval_test.cpp fails on any bit of difference).
#include "marcher/simd_eval.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marcher/simd_eval.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include <hwy/highway.h>

#include "marcher/simd_noise.h" // per target: perlin's cell and corner hashes
#include "marcher/simd_ops.h"   // per target: the types, S(), gmin, gmax, gabs, len3, dot3

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {

// sdf.h's udSegment (2D and 3D).
HWY_INLINE VF ud_segment2(VF px, VF py, glm::vec2 a, glm::vec2 b) {
    const VF pax = px - S(a.x), pay = py - S(a.y);
    const glm::vec2 ba = b - a;
    const VF h = gclamp((pax * S(ba.x) + pay * S(ba.y)) / S(glm::dot(ba, ba)), 0.0f, 1.0f);
    return len2(pax - h * S(ba.x), pay - h * S(ba.y));
}
HWY_INLINE VF ud_segment3(P3 p, glm::vec3 a, glm::vec3 b) {
    const P3 pa = sub3(p, a);
    const glm::vec3 ba = b - a;
    const VF h = gclamp(dot3(pa, ba) / S(glm::dot(ba, ba)), 0.0f, 1.0f);
    return len3(pa.x - h * S(ba.x), pa.y - h * S(ba.y), pa.z - h * S(ba.z));
}

// sdf.h's udTriangle: both sides of its case split, then the select.
HWY_INLINE VF ud_triangle(P3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 n = glm::cross(b - a, c - a);
    const MF inside = hn::And(hn::And(dot3(sub3(p, a), glm::cross(b - a, n)) <= S(0.0f),
                                      dot3(sub3(p, b), glm::cross(c - b, n)) <= S(0.0f)),
                              dot3(sub3(p, c), glm::cross(a - c, n)) <= S(0.0f));
    const VF plane = gabs(dot3(sub3(p, a), n)) / S(glm::length(n));
    const VF edges = gmin(ud_segment3(p, a, b), gmin(ud_segment3(p, b, c), ud_segment3(p, c, a)));
    return hn::IfThenElse(inside, plane, edges);
}

HWY_INLINE VF sd_box(P3 p, glm::vec3 b) {
    const VF qx = gabs(p.x) - S(b.x), qy = gabs(p.y) - S(b.y), qz = gabs(p.z) - S(b.z);
    const VF zero = hn::Zero(DF());
    return len3(gmax(qx, zero), gmax(qy, zero), gmax(qz, zero)) +
           gmin(gmax(qx, gmax(qy, qz)), zero);
}

HWY_INLINE VF sd_equilateral_triangle(VF px, VF py, float height) {
    const float r = height / 3.0f;
    const float half_side = 1.7320508f * r;
    px = gabs(px);
    const VF base = hn::Neg(py) - S(r);
    const VF right = (S(0.8660254f) * px + S(0.5f) * py) - S(r);
    const MF inside = hn::And(base <= S(0.0f), right <= S(0.0f));
    const glm::vec2 corner(half_side, -r), apex(0.0f, 2.0f * r);
    const VF edges =
        gmin(ud_segment2(px, py, glm::vec2(0.0f, -r), corner), ud_segment2(px, py, corner, apex));
    return hn::IfThenElse(inside, gmax(base, right), edges);
}

// sdf.h's opExtrude and the min(max(d.x, d.y), 0) + length(max(d, 0)) of the capped cylinder.
HWY_INLINE VF extrude_tail(VF wx, VF wy) {
    const VF zero = hn::Zero(DF());
    return gmin(gmax(wx, wy), zero) + len2(gmax(wx, zero), gmax(wy, zero));
}

// Out of line, as perlin and expr_eval: inlined into the interpreter's switch, the heavy leaves
// made one function so large that clang's sanitizer build spent over 8 minutes on this file
// (under 3 minutes of CPU with these three out of line); a call per vector costs them little.
HWY_NOINLINE VF sd_pyramid(P3 p, float base, float height) {
    const float hb = 0.5f * base;
    const VF ax = gabs(p.x), az = gabs(p.z);
    const MF swap = az > ax;
    p.x = hn::IfThenElse(swap, az, ax);
    p.z = hn::IfThenElse(swap, ax, az);
    const glm::vec3 n = glm::normalize(glm::vec3(height, hb, 0.0f));
    const VF side = dot3(sub3(p, glm::vec3(hb, 0.0f, 0.0f)), n);
    const MF inside = hn::And(side <= S(0.0f), p.y >= S(0.0f));
    const glm::vec3 apex(0.0f, height, 0.0f);
    const VF to_side = ud_triangle(p, glm::vec3(hb, 0.0f, -hb), glm::vec3(hb, 0.0f, hb), apex);
    const VF zero = hn::Zero(DF());
    const VF ox = gmax(p.x - S(hb), zero), oz = gmax(p.z - S(hb), zero);
    const VF to_base = hn::Sqrt((ox * ox + oz * oz) + p.y * p.y);
    return hn::IfThenElse(inside, gmax(side, hn::Neg(p.y)), gmin(to_side, to_base));
}

// noise.h's noise_sin_quadrant: noise_sin (kQuarterTurns 0) and noise_cos (1).
template <int kQuarterTurns>
HWY_INLINE VF noise_sin_quadrant(VF x) {
    const VF k = hn::Floor(x * S(0.636619772f) + S(0.5f));
    const VF r = ((x - k * S(1.5703125f)) - k * S(4.837512969970703125e-4f)) -
                 k * S(7.54978995489188216e-8f);
    const VF r2 = r * r;
    const VF s =
        r + r * r2 * (S(-1.66666546e-1f) + r2 * (S(8.33216087e-3f) + r2 * S(-1.95152959e-4f)));
    const VF c = (S(1.0f) - S(0.5f) * r2) +
                 r2 * r2 * (S(4.16666457e-2f) + r2 * (S(-1.38873163e-3f) + r2 * S(2.44331571e-5f)));
    const VF kq = kQuarterTurns == 0 ? k : k + S(float(kQuarterTurns));
    const VF q = kq - S(4.0f) * hn::Floor(S(0.25f) * kq);
    const VF v = hn::IfThenElse(hn::Or(q == S(0.0f), q == S(2.0f)), s, c);
    return gclamp(hn::IfThenElse(q >= S(2.0f), hn::Neg(v), v), -1.0f, 1.0f);
}
HWY_INLINE VF noise_sin(VF x) {
    return noise_sin_quadrant<0>(x);
}

// sdf_procedural.h's displaced_bound, its three regimes selected per lane.
HWY_INLINE VF displaced_bound(VF len, float radius, float reach, VF v, float inv_lipschitz) {
    const VF far = len - S(radius + reach);
    const VF near = v * S(inv_lipschitz);
    const VF shell = gmin(gmax(far, near), S(2.0f * reach) - far);
    return hn::IfThenElse(far > S(reach), far, hn::IfThenElse(far > S(0.0f), shell, near));
}

// complex_power.h's complex_pow and real_pow, mirrored on lanes: its templates, defined outside
// this target's code, cannot call the target's vector operations (GCC refuses to inline
// them into a function compiled without the target's instruction set).
struct CV {
    VF re, im;
};
HWY_INLINE CV cx_pow(CV w, int n) {
    CV acc = w;
    bool have = false;
    for (;;) {
        if (n & 1) {
            acc = have ? CV{acc.re * w.re - acc.im * w.im, acc.re * w.im + acc.im * w.re} : w;
            have = true;
        }
        n >>= 1;
        if (n == 0) return acc;
        const VF ab = w.re * w.im;
        w = {w.re * w.re - w.im * w.im, ab + ab};
    }
}
HWY_INLINE VF real_pow(VF x, int n) {
    VF acc = x;
    bool have = false;
    for (;;) {
        if (n & 1) {
            acc = have ? acc * x : x;
            have = true;
        }
        n >>= 1;
        if (n == 0) return acc;
        x = x * x;
    }
}

// sdf_procedural.h's sdMandelbulb for an integer power (simd_covers admits no other), with its
// loop's branches as lane masks: a lane stops once past the bailout (live), restarts at p where
// r is 0, and the loop ends when no lane is live. The final ln r is glibc's logf, lane by lane,
// as the scalar code calls it (no SIMD log has its bits); once per evaluation, against the
// iterations' sqrt, divisions and products in lanes. Out of line, as sd_pyramid.
HWY_NOINLINE VF sd_mandelbulb(P3 p, float power, int iterations, float bailout, float step_factor,
                              MF valid) {
    const DF df;
    const int n = int(power);
    const float r_set = glm::pow(2.0f, 1.0f / (power - 1.0f));
    const VF lp = len3(p.x, p.y, p.z);
    const MF far = lp > S(r_set + 0.5f);
    const VF ball = lp - S(r_set);
    MF live = hn::AndNot(far, valid);
    if (hn::AllFalse(df, live)) return ball;
    P3 z = p;
    VF dr = S(1.0f), r = lp;
    const VF zero = hn::Zero(df);
    for (int i = 0; i < iterations; ++i) {
        live = hn::AndNot(r > S(bailout), live);
        if (hn::AllFalse(df, live)) break;
        const MF restart = hn::And(live, r == zero);
        const MF step = hn::AndNot(restart, live);
        // mandelbulb_power(z, n) + p
        const VF rho = len2(z.x, z.y);
        const CV a = cx_pow({z.z, rho}, n);
        const CV b0 = cx_pow({z.x / rho, z.y / rho}, n);
        const MF off_axis = rho > zero;
        const VF bre = hn::IfThenElse(off_axis, b0.re, S(1.0f));
        const VF bim = hn::IfThenElse(off_axis, b0.im, zero);
        const VF drn = S(power) * real_pow(r, n - 1) * dr + S(1.0f);
        const P3 zn{a.im * bre + p.x, a.im * bim + p.y, a.re + p.z};
        z = {hn::IfThenElse(step, zn.x, hn::IfThenElse(restart, p.x, z.x)),
             hn::IfThenElse(step, zn.y, hn::IfThenElse(restart, p.y, z.y)),
             hn::IfThenElse(step, zn.z, hn::IfThenElse(restart, p.z, z.z))};
        dr = hn::IfThenElse(step, drn, hn::IfThenElse(restart, S(1.0f), dr));
        r = hn::IfThenElse(step, len3(z.x, z.y, z.z), hn::IfThenElse(restart, lp, r));
    }
    HWY_ALIGN float lr[hn::MaxLanes(df)];
    hn::Store(r, df, lr);
    for (size_t j = 0; j < hn::Lanes(df); ++j) lr[j] = glm::log(lr[j]);
    const VF est = S(0.5f) * hn::Load(df, lr) * r / dr * S(step_factor);
    return hn::IfThenElse(far, ball, hn::IfThenElse(r > zero, est, zero));
}

// What a vector's evaluation shares: the program, and its Perlin permutation widened to 32-bit
// entries for the gathers (built at the first Perlin leaf of an EvaluateBatch call, 2 KiB).
struct Context {
    explicit Context(const Program& p) : prog(p) {}
    const Program& prog;
    PermPairs pairs{prog.noise};

    const std::int32_t* perm_pairs() { return pairs.get(); }
};

// noise.h's perlin_fade and perlin_lerp.
HWY_INLINE VF perlin_fade(VF t) {
    return t * t * t * (t * (t * S(6.0f) - S(15.0f)) + S(10.0f));
}
HWY_INLINE VF perlin_lerp(VF t, VF a, VF b) {
    return a + t * (b - a);
}

// noise.h's perlin_grad_dot without its switch: the hash picks u in {x, y} and v in {y, z}
// and their signs, per lane. Against the table: 0..11 are the edge midpoints (u = x below 8,
// v = y below 4, signs from bits 0 and 1); 12 and 13 repeat 0 and 1; 14 is -y + z, 15 is
// -y - z. x - y and x + (-y) are the same IEEE operation, and a + b equals b + a, so each
// case gives the switch's bits.
HWY_INLINE VF perlin_grad_dot(VI h, VF x, VF y, VF z) {
    const DI di;
    h = hn::And(h, hn::Set(di, 15));
    const auto is = [&](int k) { return hn::RebindMask(DF(), h == hn::Set(di, k)); };
    const MF low8 = hn::RebindMask(DF(), h < hn::Set(di, 8));
    const MF low4 = hn::RebindMask(DF(), h < hn::Set(di, 4));
    const MF xy = hn::Or(is(12), is(13)); // 12, 13: x and y, as 0 and 1
    const VF u = hn::IfThenElse(hn::Or(low8, xy), x, y);
    const VF v = hn::IfThenElse(hn::Or(low4, xy), y, z);
    const MF bit0 = hn::RebindMask(DF(), hn::And(h, hn::Set(di, 1)) != hn::Zero(di));
    const MF bit1 = hn::RebindMask(DF(), hn::And(h, hn::Set(di, 2)) != hn::Zero(di));
    const MF neg_u = hn::Or(bit0, is(14));
    const MF neg_v = hn::AndNot(is(14), bit1);
    return hn::IfThenElse(neg_u, hn::Neg(u), u) + hn::IfThenElse(neg_v, hn::Neg(v), v);
}

// noise.h's perlin: the corner hashes from simd_noise.h, the rest in floats.
HWY_NOINLINE VF perlin(const std::int32_t* pairs, P3 p) {
    const VF flx = hn::Floor(p.x), fly = hn::Floor(p.y), flz = hn::Floor(p.z);
    const VF fx = p.x - flx, fy = p.y - fly, fz = p.z - flz;
    const CornerHashes c =
        perlin_hashes(pairs, perlin_cell(flx), perlin_cell(fly), perlin_cell(flz));
    const VF u = perlin_fade(fx), v = perlin_fade(fy), w = perlin_fade(fz);
    const VF x0 = fx, x1 = fx - S(1.0f);
    const VF y0 = fy, y1 = fy - S(1.0f);
    const VF z0 = fz, z1 = fz - S(1.0f);
    const VF n000 = perlin_grad_dot(c.h[0], x0, y0, z0);
    const VF n100 = perlin_grad_dot(c.h[1], x1, y0, z0);
    const VF n010 = perlin_grad_dot(c.h[2], x0, y1, z0);
    const VF n110 = perlin_grad_dot(c.h[3], x1, y1, z0);
    const VF n001 = perlin_grad_dot(c.h[4], x0, y0, z1);
    const VF n101 = perlin_grad_dot(c.h[5], x1, y0, z1);
    const VF n011 = perlin_grad_dot(c.h[6], x0, y1, z1);
    const VF n111 = perlin_grad_dot(c.h[7], x1, y1, z1);
    const VF nx00 = perlin_lerp(u, n000, n100), nx10 = perlin_lerp(u, n010, n110);
    const VF nx01 = perlin_lerp(u, n001, n101), nx11 = perlin_lerp(u, n011, n111);
    return perlin_lerp(w, perlin_lerp(v, nx00, nx10), perlin_lerp(v, nx01, nx11));
}

// noise.h's fbm with lacunarity 2 and gain 1/2, as sdPerlinSphere calls it.
HWY_INLINE VF fbm(const std::int32_t* pairs, P3 p, int octaves) {
    VF sum = hn::Zero(DF());
    float norm = 0.0f, amp = 1.0f, freq = 1.0f;
    for (int i = 0; i < (octaves < 1 ? 1 : octaves); ++i) {
        sum = sum + S(amp) * perlin(pairs, {S(freq) * p.x, S(freq) * p.y, S(freq) * p.z});
        norm += glm::abs(amp);
        amp *= 0.5f;
        freq *= 2.0f;
    }
    return sum / S(norm);
}

// expr_eval.h's expr_apply, per lane.
HWY_INLINE VF expr_apply(Context& ctx, ExprOp op, VF a, VF b, VF c) {
    const VF zero = hn::Zero(DF()), one = S(1.0f);
    switch (op) {
    case ExprOp::Neg:
        return hn::Neg(a);
    case ExprOp::Sqrt:
        return hn::Sqrt(gmax(a, zero));
    case ExprOp::Abs:
        return gabs(a);
    case ExprOp::Sin:
        return noise_sin_quadrant<0>(a);
    case ExprOp::Cos:
        return noise_sin_quadrant<1>(a);
    case ExprOp::Tan:
        return noise_sin_quadrant<0>(a) / noise_sin_quadrant<1>(a);
    case ExprOp::Floor:
        return hn::Floor(a);
    case ExprOp::Fract:
        return a - hn::Floor(a);
    case ExprOp::Sign:
        return hn::IfThenElse(a > zero, one, hn::IfThenElse(a < zero, S(-1.0f), zero));
    case ExprOp::Add:
        return a + b;
    case ExprOp::Sub:
        return a - b;
    case ExprOp::Mul:
        return a * b;
    case ExprOp::Div:
        return a / b;
    case ExprOp::Min:
        return gmin(a, b);
    case ExprOp::Max:
        return gmax(a, b);
    case ExprOp::Mod:
        return a - b * hn::Floor(a / b);
    case ExprOp::Step:
        return hn::IfThenElse(b < a, zero, one);
    case ExprOp::Length2:
        return len2(a, b);
    case ExprOp::Clamp:
        return gmin(gmax(a, b), c);
    case ExprOp::Mix:
        return a + (b - a) * c;
    case ExprOp::Smoothstep: {
        const VF t = gclamp((c - a) / (b - a), 0.0f, 1.0f);
        return t * t * (S(3.0f) - S(2.0f) * t);
    }
    case ExprOp::Length3:
        return len3(a, b, c);
    case ExprOp::Noise: { // NaN where an argument is NaN or at least 2^31 in magnitude
        const VF limit = S(2147483648.0f);
        const MF in_range =
            hn::And(hn::And(hn::Abs(a) < limit, hn::Abs(b) < limit), hn::Abs(c) < limit);
        return hn::IfThenElse(in_range, perlin(ctx.perm_pairs(), {a, b, c}), S(NAN));
    }
    default: // the leaves; the transcendental ops never reach here (simd_covers)
        return a;
    }
}

// expr_eval.h's expr_eval at a vector of points.
HWY_NOINLINE VF expr_eval(Context& ctx, ExprCode code, P3 p) {
    VF stack[kMaxExprStack];
    int sp = 0;
    for (int i = code.begin; i < code.begin + code.count; ++i) {
        const ExprInstr in = ctx.prog.expr[i];
        switch (in.op) {
        case ExprOp::X:
            stack[sp++] = p.x;
            break;
        case ExprOp::Y:
            stack[sp++] = p.y;
            break;
        case ExprOp::Z:
            stack[sp++] = p.z;
            break;
        case ExprOp::Const:
            stack[sp++] = S(in.value);
            break;
        default: {
            const int n = expr_arity(in.op);
            sp -= n;
            const VF a = stack[sp];
            const VF b = n > 1 ? stack[sp + 1] : a;
            const VF c = n > 2 ? stack[sp + 2] : a;
            stack[sp++] = expr_apply(ctx, in.op, a, b, c);
        }
        }
    }
    return sp > 0 ? stack[sp - 1] : hn::Zero(DF());
}

// eval.h's eval_local<op>, without the final scale. The displaced spheres' noise is computed
// only where some valid lane is near enough to use it (the scalar code's branch, per vector).
template <Op op>
HWY_INLINE VF local_sdf(Context& ctx, const Instr& in, P3 p, MF valid) {
    const glm::vec4 a = in.param;
    if constexpr (op == Op::Sphere) {
        return len3(p.x, p.y, p.z) - S(a.x);
    } else if constexpr (op == Op::Box) {
        return sd_box(p, glm::vec3(a));
    } else if constexpr (op == Op::TriPrism) {
        return extrude_tail(sd_equilateral_triangle(p.x, p.y, a.x), gabs(p.z) - S(0.5f * a.y));
    } else if constexpr (op == Op::CappedCylinder) {
        return extrude_tail(gabs(len2(p.x, p.z)) - S(a.x), gabs(p.y) - S(0.5f * a.y));
    } else if constexpr (op == Op::Pyramid) {
        return sd_pyramid(p, a.x, a.y);
    } else if constexpr (op == Op::InfiniteCylinder) {
        return len2(p.x, p.z) - S(a.x);
    } else if constexpr (op == Op::Plane) {
        return dot3(p, glm::vec3(a)) - S(a.w);
    } else if constexpr (op == Op::PerturbedSphere) {
        const VF len = len3(p.x, p.y, p.z);
        const float reach = glm::abs(a.y);
        const MF far = len - S(a.x + reach) > S(reach);
        VF v = hn::Zero(DF());
        if (!hn::AllTrue(DF(), hn::Or(far, hn::Not(valid)))) {
            const VF sines = S(a.y) * noise_sin(S(a.w) + S(a.z) * p.x) *
                             noise_sin(S(a.w) + S(a.z) * p.y) * noise_sin(S(a.w) + S(a.z) * p.z);
            v = hn::IfThenElse(far, hn::Zero(DF()), (len - S(a.x)) + sines);
        }
        return displaced_bound(len, a.x, reach, v, in.inv_lipschitz);
    } else if constexpr (op == Op::PerlinSphere) {
        const VF len = len3(p.x, p.y, p.z);
        const float reach = glm::abs(a.y) * kPerlinBound;
        const MF far = len - S(a.x + reach) > S(reach);
        VF v = hn::Zero(DF());
        if (!hn::AllTrue(DF(), hn::Or(far, hn::Not(valid)))) {
            const P3 q{S(a.z) * p.x, S(a.z) * p.y, S(a.z) * p.z};
            const VF noise = S(a.y) * fbm(ctx.perm_pairs(), q, int(a.w));
            v = hn::IfThenElse(far, hn::Zero(DF()), (len - S(a.x)) + noise);
        }
        return displaced_bound(len, a.x, reach, v, in.inv_lipschitz);
    } else if constexpr (op == Op::Mandelbulb) {
        return sd_mandelbulb(p, a.x, int(a.y), a.z, in.inv_lipschitz, valid);
    } else { // Function: eval.h's three regimes; the expression once per lane, at p inside the
             // ball and at its projection R p / |p| in the shell, where the scalar code takes it
        const VF len = len3(p.x, p.y, p.z);
        const float r = a.x;
        const VF far = len - S(r);
        const MF outside = far > S(0.1f * r);
        if (hn::AllTrue(DF(), hn::Or(outside, hn::Not(valid)))) return far;
        const MF shell = far > hn::Zero(DF());
        const VF to_ball = S(r) / len;
        const P3 q{hn::IfThenElse(shell, p.x * to_ball, p.x),
                   hn::IfThenElse(shell, p.y * to_ball, p.y),
                   hn::IfThenElse(shell, p.z * to_ball, p.z)};
        const VF e = expr_eval(ctx, function_code(in), q) * S(in.inv_lipschitz);
        const VF faded = gmax(far, e * (S(1.0f) - far * S(10.0f / r)));
        return hn::IfThenElse(outside, far, hn::IfThenElse(shell, faded, e));
    }
}

template <Op op>
HWY_INLINE VF leaf(Context& ctx, const Instr& in, P3 w, MF valid) {
    return local_sdf<op>(ctx, in, to_leaf_frame(in, w), valid) * S(in.xf.scale);
}

HWY_INLINE VF smooth_union(VF a, VF b, float k) {
    if (!(k > 0.0f)) return gmin(a, b);
    const VF h = gmax(S(k) - gabs(a - b), hn::Zero(DF()));
    return gmin(a, b) - h * h * S(0.25f) / S(k);
}

// eval.h's combine_op<op>: (ad, al) op= (bd, bl).
template <Op op>
HWY_INLINE void combine(float k, VF& ad, VI& al, VF bd, VI bl) {
    const DI di;
    MF take_a;
    VF d;
    if constexpr (op == Op::Union) {
        // IsNaN, not ad != ad: Highway's float != is ordered on AVX3 (_CMP_NEQ_OQ, false for
        // a NaN) where C++'s is true.
        take_a = hn::Or(ad <= bd, hn::IsNaN(ad));
        d = hn::IfThenElse(take_a, ad, bd);
    } else if constexpr (op == Op::Intersection) {
        take_a = ad >= bd;
        d = hn::IfThenElse(take_a, ad, bd);
    } else if constexpr (op == Op::Difference) {
        take_a = ad >= hn::Neg(bd);
        d = hn::IfThenElse(take_a, ad, hn::Neg(bd));
    } else if constexpr (op == Op::SmoothUnion) {
        take_a = ad <= bd;
        d = smooth_union(ad, bd, k);
    } else if constexpr (op == Op::SmoothIntersection) {
        take_a = ad >= bd;
        d = hn::Neg(smooth_union(hn::Neg(ad), hn::Neg(bd), k));
    } else { // SmoothDifference: smooth intersection with -b
        take_a = ad >= hn::Neg(bd);
        d = hn::Neg(smooth_union(hn::Neg(ad), bd, k));
    }
    ad = d;
    al = hn::IfThenElse(hn::RebindMask(di, take_a), al, bl);
}

// The whole program at one vector of points; lanes outside `valid` are padding, whose values
// are never used and which never keep a Bound's subtree alive.
HWY_INLINE void eval_vector(Context& ctx, P3 w, MF valid, VF& out_d, VI& out_leaf) {
    const Program& prog = ctx.prog;
    const DF df;
    const DI di;
    const VF far = S(kFarAway);
    const VI none = hn::Set(di, -1);
    VF sd[kMaxStack];
    VI sl[kMaxStack];
    struct Pending { // a partly skipped subtree: its last instruction and the lanes that skip
        int last;
        MF skip;
    };
    Pending pending[kMaxStack];
    int sp = 0, np = 0;
    for (int c = 0; c < prog.count; ++c) {
        const Instr& in = prog.code[c];
        switch (in.op) {
        case Op::Bound: {
            const VF b =
                len3(w.x - S(in.param.x), w.y - S(in.param.y), w.z - S(in.param.z)) - S(in.param.w);
            const MF skip = b > gmax(sd[sp - 1], hn::Zero(df));
            if (hn::AllTrue(df, hn::Or(skip, hn::Not(valid)))) {
                sd[sp] = far, sl[sp] = none, ++sp;
                c += in.skip;
            } else if (!hn::AllFalse(df, hn::And(skip, valid))) {
                pending[np].last = c + in.skip;
                pending[np].skip = skip;
                ++np;
            }
            break;
        }
#define MARCHLAB_SIMD_LEAF(OP)                                                                     \
    case OP:                                                                                       \
        sd[sp] = leaf<OP>(ctx, in, w, valid), sl[sp] = hn::Set(di, c), ++sp;                       \
        break;
            MARCHLAB_SIMD_LEAF(Op::Sphere)
            MARCHLAB_SIMD_LEAF(Op::Box)
            MARCHLAB_SIMD_LEAF(Op::TriPrism)
            MARCHLAB_SIMD_LEAF(Op::CappedCylinder)
            MARCHLAB_SIMD_LEAF(Op::Pyramid)
            MARCHLAB_SIMD_LEAF(Op::InfiniteCylinder)
            MARCHLAB_SIMD_LEAF(Op::Plane)
            MARCHLAB_SIMD_LEAF(Op::PerturbedSphere)
            MARCHLAB_SIMD_LEAF(Op::PerlinSphere)
            MARCHLAB_SIMD_LEAF(Op::Mandelbulb)
            MARCHLAB_SIMD_LEAF(Op::Function)
#undef MARCHLAB_SIMD_LEAF
#define MARCHLAB_SIMD_COMBINE(OP)                                                                  \
    case OP:                                                                                       \
        --sp;                                                                                      \
        combine<OP>(in.param.x, sd[sp - 1], sl[sp - 1], sd[sp], sl[sp]);                           \
        break;
            MARCHLAB_SIMD_COMBINE(Op::Union)
            MARCHLAB_SIMD_COMBINE(Op::Intersection)
            MARCHLAB_SIMD_COMBINE(Op::Difference)
            MARCHLAB_SIMD_COMBINE(Op::SmoothUnion)
            MARCHLAB_SIMD_COMBINE(Op::SmoothIntersection)
            MARCHLAB_SIMD_COMBINE(Op::SmoothDifference)
#undef MARCHLAB_SIMD_COMBINE
        default: // not covered: simd_covers() keeps such programs on eval_batch.h
            break;
        }
        for (; np > 0 && pending[np - 1].last == c; --np) {
            const MF skip = pending[np - 1].skip;
            sd[sp - 1] = hn::IfThenElse(skip, far, sd[sp - 1]);
            sl[sp - 1] = hn::IfThenElse(hn::RebindMask(di, skip), none, sl[sp - 1]);
        }
    }
    out_d = sp > 0 ? sd[0] : far;
    out_leaf = sp > 0 ? sl[0] : none;
}

void EvaluateBatch(const Program& prog, const PointBatch& pts, int n, float* HWY_RESTRICT d,
                   int* HWY_RESTRICT leaf_out) {
    const DF df;
    const DI di;
    const int N = int(hn::Lanes(df));
    Context ctx(prog);
    for (int i = 0; i < n; i += N) {
        const int rem = n - i;
        const MF valid = hn::FirstN(df, size_t(rem));
        // A last vector's padding lanes are zeroed so that no garbage (a denormal, a NaN)
        // enters the arithmetic. PointBatch's arrays are kBatch long, a multiple of every
        // target's N. (Four vectors per instruction instead of one, as eval_batch.h runs an
        // instruction over the batch, measured slower on AVX3: sphere 2.1 against 2.7 G/s.)
        P3 w{hn::LoadU(df, pts.x + i), hn::LoadU(df, pts.y + i), hn::LoadU(df, pts.z + i)};
        if (rem < N)
            w = {hn::IfThenElseZero(valid, w.x), hn::IfThenElseZero(valid, w.y),
                 hn::IfThenElseZero(valid, w.z)};
        VF vd;
        VI vl;
        eval_vector(ctx, w, valid, vd, vl);
        if (rem >= N) {
            hn::StoreU(vd, df, d + i);
            hn::StoreU(vl, di, leaf_out + i);
        } else {
            HWY_ALIGN float td[hn::MaxLanes(df)];
            HWY_ALIGN int tl[hn::MaxLanes(di)];
            hn::Store(vd, df, td);
            hn::Store(vl, di, tl);
            for (int j = 0; j < rem; ++j) d[i + j] = td[j], leaf_out[i + j] = tl[j];
        }
    }
}

const char* TargetName() {
    return hwy::TargetName(HWY_TARGET);
}

} // namespace HWY_NAMESPACE
} // namespace marcher
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marcher {

HWY_EXPORT(EvaluateBatch);
HWY_EXPORT(TargetName);

// Whether expr_eval.h's op has a SIMD version here: all but the platform's transcendental
// functions (exp, log, pow, asin, acos, atan, atan2), which glibc computes with its own
// algorithms, so no SIMD code can promise their bits.
static constexpr bool expr_op_vectorised(ExprOp op) {
    return !(op == ExprOp::Asin || op == ExprOp::Acos || op == ExprOp::Atan || op == ExprOp::Exp ||
             op == ExprOp::Log || op == ExprOp::Pow || op == ExprOp::Atan2);
}

bool simd_covers(const Program& prog, std::string* why) {
    for (int c = 0; c < prog.count; ++c) {
        const Instr& in = prog.code[c];
        std::string missing = in.op == Op::Mandelbulb && !mandelbulb_integer_power(in.param.x)
                                  ? "Mandelbulb with a non-integer power"
                              : in.op == Op::BvhUnion ? "BvhUnion"
                                                      : "";
        if (in.op == Op::Function) {
            const ExprCode code = function_code(in);
            for (int i = code.begin; i < code.begin + code.count && missing.empty(); ++i)
                if (!expr_op_vectorised(prog.expr[i].op))
                    missing = "Function with a transcendental op (exp, log, pow, asin, acos, "
                              "atan or atan2)";
        }
        if (!missing.empty()) {
            if (why) *why = missing;
            return false;
        }
    }
    return true;
}

void simd_evaluate_batch(const Program& prog, const PointBatch& pts, int n, float* d, int* leaf) {
    HWY_DYNAMIC_DISPATCH(EvaluateBatch)(prog, pts, n, d, leaf);
}

const char* simd_target_name() {
    return HWY_DYNAMIC_DISPATCH(TargetName)();
}

namespace {
// MARCHLAB_SIMD, read once (a function-local static: thread-safe, whichever thread asks first).
bool enabled_by_environment() {
    static const bool on = [] {
        const char* env = std::getenv("MARCHLAB_SIMD");
        const std::string mode = env ? env : "";
        if (mode == "off") return false;
        if (!mode.empty() && mode != "on" && !simd_force_target(mode))
            std::fprintf(stderr,
                         "marchlab: MARCHLAB_SIMD=%s is not a target of this CPU; using %s\n",
                         mode.c_str(), simd_target_name());
        return true;
    }();
    return on;
}
// -1: as the environment says; 0 off; 1 on (set_simd_enabled).
std::atomic<int> g_enabled{-1};
} // namespace

bool simd_enabled() {
    const int on = g_enabled.load();
    return on < 0 ? enabled_by_environment() : on != 0;
}

void set_simd_enabled(bool on) {
    g_enabled.store(on ? 1 : 0);
}

std::string simd_description(const Program& prog) {
    if (!simd_enabled()) return "eval_batch (MARCHLAB_SIMD=off)";
    std::string why;
    if (!simd_covers(prog, &why)) return "eval_batch (" + why + " not vectorised)";
    return simd_target_name();
}

namespace {
// The target simd_force_target set (0: none). Highway's SupportedTargets() and
// SupportedAndGeneratedTargets() return only a forced target, so listing the CPU's targets
// lifts the force for the listing and puts it back.
std::atomic<std::int64_t> g_forced{0};

void restrict_to(std::int64_t target) {
    g_forced.store(target);
    hwy::SetSupportedTargetsForTest(target);
    hwy::GetChosenTarget().Update(hwy::SupportedTargets());
}
} // namespace

std::vector<std::string> simd_available_targets() {
    const std::int64_t forced = g_forced.load();
    if (forced != 0) hwy::SetSupportedTargetsForTest(0);
    std::vector<std::string> names;
    for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
        names.emplace_back(hwy::TargetName(t));
    if (forced != 0) restrict_to(forced);
    return names;
}

bool simd_force_target(const std::string& name) {
    if (name.empty()) {
        restrict_to(0);
        return true;
    }
    hwy::SetSupportedTargetsForTest(0); // list from the CPU's own targets, not a forced one
    for (const std::int64_t t : hwy::SupportedAndGeneratedTargets()) {
        if (name != hwy::TargetName(t)) continue;
        restrict_to(t);
        return true;
    }
    if (g_forced.load() != 0) restrict_to(g_forced.load()); // unknown name: nothing changes
    return false;
}

} // namespace marcher
#endif // HWY_ONCE
