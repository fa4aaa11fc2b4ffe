// The lane operations every Highway source of the marcher shares (simd_eval.cpp,
// simd_march.cpp, simd_clip.cpp, simd_gradient.cpp): the vector types, glm's min, max, abs, dot
// and length with glm's exact IEEE semantics, and a leaf's frame (eval.h's to_leaf_frame), so
// that SIMD code computes the scalar code's values bit for bit. Per target: a file compiled through
// foreach_target.h includes this inside HWY_BEFORE_NAMESPACE(), once for each target (the include
// guard toggles with HWY_TARGET_TOGGLE, as Highway's own per-target headers do).
#if defined(MARCHER_SIMD_OPS_H_) == defined(HWY_TARGET_TOGGLE) // NOLINT
#ifdef MARCHER_SIMD_OPS_H_
#undef MARCHER_SIMD_OPS_H_
#else
#define MARCHER_SIMD_OPS_H_
#endif

#include "marcher/program.h" // Instr, for the leaf frame

#include <glm/glm.hpp>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = decltype(hn::MaskFromVec(hn::Zero(DF())));
using MI = decltype(hn::MaskFromVec(hn::Zero(DI())));

HWY_INLINE VF S(float x) {
    return hn::Set(DF(), x);
}

// glm::min(a, b) = b < a ? b : a and glm::max(a, b) = a < b ? b : a. x86's minps(x, y) is
// x < y ? x : y (the second operand on a NaN or a tie), Highway's Min there: so Min(b, a) is
// glm::min(a, b) exactly, NaN and signed zeros included. Elsewhere the select itself.
HWY_INLINE VF gmin(VF a, VF b) {
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128 && HWY_TARGET != HWY_SCALAR
    return hn::Min(b, a);
#else
    return hn::IfThenElse(b < a, b, a);
#endif
}
HWY_INLINE VF gmax(VF a, VF b) {
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128 && HWY_TARGET != HWY_SCALAR
    return hn::Max(b, a);
#else
    return hn::IfThenElse(a < b, b, a);
#endif
}
// glm's abs, x >= 0 ? x : -x: keeps -0 (and a NaN's sign), which Highway's Abs (the sign bit
// cleared) would not, and 1 / abs(-0) or max(abs(-0), 0) would show it.
HWY_INLINE VF gabs(VF x) {
    return hn::IfThenElse(x >= hn::Zero(DF()), x, hn::Neg(x));
}
HWY_INLINE VF gclamp(VF x, float lo, float hi) {
    return gmin(gmax(x, S(lo)), S(hi));
}

struct P3 {
    VF x, y, z;
};

// glm's dot and length sum left to right: (x*x + y*y) + z*z.
HWY_INLINE VF len2(VF x, VF y) {
    return hn::Sqrt(x * x + y * y);
}
HWY_INLINE VF len3(VF x, VF y, VF z) {
    return hn::Sqrt((x * x + y * y) + z * z);
}
HWY_INLINE VF dot3(P3 p, glm::vec3 n) {
    return (p.x * S(n.x) + p.y * S(n.y)) + p.z * S(n.z);
}
HWY_INLINE VF dot3(P3 a, P3 b) {
    return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
HWY_INLINE P3 sub3(P3 p, glm::vec3 a) {
    return {p.x - S(a.x), p.y - S(a.y), p.z - S(a.z)};
}

// eval.h's to_leaf_frame: a translation, or glm's mat3 * (p - origin), columns summed in order.
HWY_INLINE P3 to_leaf_frame(const Instr& in, P3 w) {
    const P3 q = sub3(w, in.xf.origin);
    if (in.translate_only) return q;
    const glm::mat3& m = in.xf.to_local;
    return {(S(m[0][0]) * q.x + S(m[1][0]) * q.y) + S(m[2][0]) * q.z,
            (S(m[0][1]) * q.x + S(m[1][1]) * q.y) + S(m[2][1]) * q.z,
            (S(m[0][2]) * q.x + S(m[1][2]) * q.y) + S(m[2][2]) * q.z};
}

} // namespace HWY_NAMESPACE
} // namespace marcher
HWY_AFTER_NAMESPACE();

#endif // MARCHER_SIMD_OPS_H_
