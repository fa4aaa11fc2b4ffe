// Forward-mode automatic differentiation: a dual number carries a value and its gradient with
// respect to the world point (libfive's derivative evaluators carry the same pair through
// their tapes), so one evaluation of an SDF written over these types gives its distance and
// its exact gradient at once (marcher/eval_gradient.h).
//
// One source per formula. The SDFs (sdf.h, csg.h, sdf_procedural.h) and the noise they use
// (noise.h) are templates over the number type: float with glm::vec2/vec3, or Dual with
// DualVec2/DualVec3. Their math goes through namespace marcher::math, whose float overloads
// forward to the very GLM functions the code called before (so the float instantiation is
// the old code, bit for bit and loop for loop), and whose Dual overloads compute the value
// with that same GLM function on the value (so a Dual's value is bit-identical to the float
// code's result, given -ffp-contract=off on the host and --fmad=false on the device) and the
// gradient by the chain rule.
//
// Conventions where the derivative does not exist (all of them finite, never NaN):
// - comparisons compare values, so a branch of a generic formula takes the float code's side;
// - min, max and clamp return the chosen operand whole, gradient included; at a tie, the one
//   GLM's min / max return (min(a, b) = b < a ? b : a, max(a, b) = a < b ? b : a);
// - abs at 0, sqrt and length at 0, pow at 0, acos at +-1 and atan2 at the origin: gradient
//   zero (a subgradient for abs and length; the one-sided derivatives there are infinite or
//   direction-dependent);
// - floor, sign and step: gradient zero (they are piecewise constant); fract and mod: the
//   gradient of the continuous piece (fract's is the argument's), their jumps ignored;
// - asin at +-1 as acos; pow(a, b) with a <= 0: the exponent's term zero (log a does not
//   exist there), and at a = 0 the whole gradient zero.
// fract, mod, mix and smoothstep are one generic formula each (GLSL's, as GLM writes it), so
// their float and Dual values agree by construction.
// There is no Dual sin or cos: the SDFs take sines from noise.h's noise_sin and noise_cos,
// which are generic and differentiate their own polynomial; a Dual sin built on sinf would
// bring back sinf's double-precision slow path on the device.
#pragma once

#include "marcher/hd.h"

#include <concepts>
#include <type_traits>
#include <utility>

namespace marcher {

// A value and its gradient. Converts implicitly from float, as a constant (gradient zero).
struct Dual {
    float v;     // value
    glm::vec3 g; // gradient with respect to the world point

    Dual() = default;
    MARCH_HD Dual(float value) : v(value), g(0.0f) {}
    MARCH_HD Dual(float value, glm::vec3 grad) : v(value), g(grad) {}
};

struct DualVec2 {
    Dual x, y;
    DualVec2() = default;
    MARCH_HD DualVec2(Dual x_, Dual y_) : x(x_), y(y_) {}
};

struct DualVec3 {
    Dual x, y, z;
    DualVec3() = default;
    MARCH_HD DualVec3(Dual x_, Dual y_, Dual z_) : x(x_), y(y_), z(z_) {}
};

// The point q as the variable of differentiation: gradients e_x, e_y, e_z.
MARCH_HD inline DualVec3 dual_variable(glm::vec3 q) {
    return {Dual(q.x, glm::vec3(1.0f, 0.0f, 0.0f)), Dual(q.y, glm::vec3(0.0f, 1.0f, 0.0f)),
            Dual(q.z, glm::vec3(0.0f, 0.0f, 1.0f))};
}

// ---------------------------------------------------------------------------------------------
// The number types the SDFs are generic over

template <class S>
concept Real = std::same_as<S, float> || std::same_as<S, Dual>;
template <class V>
concept Real3 = std::same_as<V, glm::vec3> || std::same_as<V, DualVec3>;
template <class V>
concept Real2 = std::same_as<V, glm::vec2> || std::same_as<V, DualVec2>;

// The scalar of a vector type (float for glm::vec3, Dual for DualVec3), and the 2-vector of a
// scalar type.
template <class V>
using scalar_of = std::remove_cvref_t<decltype(std::declval<V>().x)>;
template <class S>
using vec2_of = std::conditional_t<std::same_as<S, Dual>, DualVec2, glm::vec2>;
template <class S>
using vec3_of = std::conditional_t<std::same_as<S, Dual>, DualVec3, glm::vec3>;

// ---------------------------------------------------------------------------------------------
// Dual arithmetic (value first, then the product and quotient rules). A mirrored operand
// order calls the other: float + and * commute exactly, so the value is the same.

MARCH_HD inline Dual operator-(Dual a) {
    return {-a.v, -a.g};
}
MARCH_HD inline Dual operator+(Dual a, Dual b) {
    return {a.v + b.v, a.g + b.g};
}
MARCH_HD inline Dual operator+(Dual a, float b) {
    return {a.v + b, a.g};
}
MARCH_HD inline Dual operator+(float a, Dual b) {
    return b + a;
}
MARCH_HD inline Dual operator-(Dual a, Dual b) {
    return {a.v - b.v, a.g - b.g};
}
MARCH_HD inline Dual operator-(Dual a, float b) {
    return {a.v - b, a.g};
}
MARCH_HD inline Dual operator-(float a, Dual b) {
    return {a - b.v, -b.g};
}
MARCH_HD inline Dual operator*(Dual a, Dual b) {
    return {a.v * b.v, a.g * b.v + a.v * b.g};
}
MARCH_HD inline Dual operator*(Dual a, float b) {
    return {a.v * b, a.g * b};
}
MARCH_HD inline Dual operator*(float a, Dual b) {
    return b * a;
}
MARCH_HD inline Dual operator/(Dual a, Dual b) {
    const float v = a.v / b.v;
    return {v, (a.g - v * b.g) / b.v};
}
MARCH_HD inline Dual operator/(Dual a, float b) {
    return {a.v / b, a.g / b};
}
MARCH_HD inline Dual operator/(float a, Dual b) {
    const float v = a / b.v;
    return {v, -v * b.g / b.v};
}
MARCH_HD inline Dual& operator+=(Dual& a, Dual b) {
    return a = a + b;
}
MARCH_HD inline Dual& operator-=(Dual& a, Dual b) {
    return a = a - b;
}
MARCH_HD inline Dual& operator*=(Dual& a, Dual b) {
    return a = a * b;
}
MARCH_HD inline Dual& operator/=(Dual& a, Dual b) {
    return a = a / b;
}

// Comparisons see values only, so generic code branches as the float code does.
#define MARCH_DUAL_COMPARISON(OP)                                                                  \
    MARCH_HD inline bool operator OP(Dual a, Dual b) {                                             \
        return a.v OP b.v;                                                                         \
    }                                                                                              \
    MARCH_HD inline bool operator OP(Dual a, float b) {                                            \
        return a.v OP b;                                                                           \
    }                                                                                              \
    MARCH_HD inline bool operator OP(float a, Dual b) {                                            \
        return a OP b.v;                                                                           \
    }
MARCH_DUAL_COMPARISON(<)
MARCH_DUAL_COMPARISON(<=)
MARCH_DUAL_COMPARISON(>)
MARCH_DUAL_COMPARISON(>=)
MARCH_DUAL_COMPARISON(==)
MARCH_DUAL_COMPARISON(!=)
#undef MARCH_DUAL_COMPARISON

// ---------------------------------------------------------------------------------------------
// Dual vectors: what the SDFs do with points (component-wise, and mixed with float vectors
// and scalars, which are constants)

MARCH_HD inline DualVec3 operator-(DualVec3 a) {
    return {-a.x, -a.y, -a.z};
}
MARCH_HD inline DualVec3 operator+(DualVec3 a, DualVec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
MARCH_HD inline DualVec3 operator+(DualVec3 a, glm::vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
MARCH_HD inline DualVec3 operator+(glm::vec3 a, DualVec3 b) {
    return b + a;
}
MARCH_HD inline DualVec3 operator-(DualVec3 a, DualVec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
MARCH_HD inline DualVec3 operator-(DualVec3 a, glm::vec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
MARCH_HD inline DualVec3 operator-(glm::vec3 a, DualVec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
MARCH_HD inline DualVec3 operator*(DualVec3 a, float s) {
    return {a.x * s, a.y * s, a.z * s};
}
MARCH_HD inline DualVec3 operator*(float s, DualVec3 a) {
    return a * s;
}
MARCH_HD inline DualVec3 operator*(DualVec3 a, Dual s) {
    return {a.x * s, a.y * s, a.z * s};
}
MARCH_HD inline DualVec3 operator*(Dual s, DualVec3 a) {
    return a * s;
}
MARCH_HD inline DualVec3 operator*(Dual s, glm::vec3 a) {
    return {s * a.x, s * a.y, s * a.z};
}
MARCH_HD inline DualVec3 operator/(DualVec3 a, float s) {
    return {a.x / s, a.y / s, a.z / s};
}

MARCH_HD inline DualVec2 operator-(DualVec2 a) {
    return {-a.x, -a.y};
}
MARCH_HD inline DualVec2 operator+(DualVec2 a, DualVec2 b) {
    return {a.x + b.x, a.y + b.y};
}
MARCH_HD inline DualVec2 operator-(DualVec2 a, DualVec2 b) {
    return {a.x - b.x, a.y - b.y};
}
MARCH_HD inline DualVec2 operator-(DualVec2 a, glm::vec2 b) {
    return {a.x - b.x, a.y - b.y};
}
MARCH_HD inline DualVec2 operator*(DualVec2 a, float s) {
    return {a.x * s, a.y * s};
}
MARCH_HD inline DualVec2 operator*(float s, DualVec2 a) {
    return a * s;
}
MARCH_HD inline DualVec2 operator*(Dual s, glm::vec2 a) {
    return {s * a.x, s * a.y};
}

// ---------------------------------------------------------------------------------------------
// The math of the SDFs: float overloads forward to GLM, Dual ones take GLM's value (see the
// top of this file for the conventions at kinks).
namespace math {

// The value of a number or vector, without its gradient.
MARCH_HD MARCH_INLINE float value(float a) {
    return a;
}
MARCH_HD MARCH_INLINE glm::vec3 value(glm::vec3 a) {
    return a;
}
MARCH_HD MARCH_INLINE float value(Dual a) {
    return a.v;
}
MARCH_HD MARCH_INLINE glm::vec2 value(DualVec2 a) {
    return {a.x.v, a.y.v};
}
MARCH_HD MARCH_INLINE glm::vec3 value(DualVec3 a) {
    return {a.x.v, a.y.v, a.z.v};
}

// float and GLM vectors: exactly the GLM calls of the float code.
MARCH_HD MARCH_INLINE float abs(float a) {
    return glm::abs(a);
}
MARCH_HD MARCH_INLINE glm::vec2 abs(glm::vec2 a) {
    return glm::abs(a);
}
MARCH_HD MARCH_INLINE glm::vec3 abs(glm::vec3 a) {
    return glm::abs(a);
}
MARCH_HD MARCH_INLINE float min(float a, float b) {
    return glm::min(a, b);
}
MARCH_HD MARCH_INLINE float max(float a, float b) {
    return glm::max(a, b);
}
MARCH_HD MARCH_INLINE glm::vec2 max(glm::vec2 a, float b) {
    return glm::max(a, glm::vec2(b));
}
MARCH_HD MARCH_INLINE glm::vec3 max(glm::vec3 a, float b) {
    return glm::max(a, glm::vec3(b));
}
MARCH_HD MARCH_INLINE glm::vec3 min(glm::vec3 a, float b) {
    return glm::min(a, glm::vec3(b));
}
MARCH_HD MARCH_INLINE float clamp(float a, float lo, float hi) {
    return glm::clamp(a, lo, hi);
}
MARCH_HD MARCH_INLINE float floor(float a) {
    return glm::floor(a);
}
MARCH_HD MARCH_INLINE float sqrt(float a) {
    return glm::sqrt(a);
}
MARCH_HD MARCH_INLINE float log(float a) {
    return glm::log(a);
}
MARCH_HD MARCH_INLINE float pow(float a, float e) {
    return glm::pow(a, e);
}
MARCH_HD MARCH_INLINE float acos(float a) {
    return glm::acos(a);
}
MARCH_HD MARCH_INLINE float asin(float a) {
    return glm::asin(a);
}
MARCH_HD MARCH_INLINE float atan(float a) {
    return glm::atan(a);
}
MARCH_HD MARCH_INLINE float exp(float a) {
    return glm::exp(a);
}
MARCH_HD MARCH_INLINE float sign(float a) {
    return a > 0.0f ? 1.0f : (a < 0.0f ? -1.0f : 0.0f);
}
// GLSL's step: 0 where x < edge, else 1 (so 1 where either is NaN).
MARCH_HD MARCH_INLINE float step(float edge, float x) {
    return x < edge ? 0.0f : 1.0f;
}
MARCH_HD MARCH_INLINE float atan2(float y, float x) {
    return glm::atan(y, x);
}
MARCH_HD MARCH_INLINE float dot(glm::vec2 a, glm::vec2 b) {
    return glm::dot(a, b);
}
MARCH_HD MARCH_INLINE float dot(glm::vec3 a, glm::vec3 b) {
    return glm::dot(a, b);
}
MARCH_HD MARCH_INLINE float length(glm::vec2 a) {
    return glm::length(a);
}
MARCH_HD MARCH_INLINE float length(glm::vec3 a) {
    return glm::length(a);
}

// Dual scalars.
MARCH_HD inline Dual abs(Dual a) {
    const float v = glm::abs(a.v);
    return {v, a.v > 0.0f ? a.g : (a.v < 0.0f ? -a.g : glm::vec3(0.0f))};
}
MARCH_HD inline Dual min(Dual a, Dual b) {
    return b.v < a.v ? b : a;
}
MARCH_HD inline Dual min(Dual a, float b) {
    return b < a.v ? Dual(b) : a;
}
MARCH_HD inline Dual min(float a, Dual b) {
    return b.v < a ? b : Dual(a);
}
MARCH_HD inline Dual max(Dual a, Dual b) {
    return a.v < b.v ? b : a;
}
MARCH_HD inline Dual max(Dual a, float b) {
    return a.v < b ? Dual(b) : a;
}
MARCH_HD inline Dual max(float a, Dual b) {
    return a < b.v ? b : Dual(a);
}
// glm::clamp is min(max(a, lo), hi): the same choices, so the same value.
MARCH_HD inline Dual clamp(Dual a, float lo, float hi) {
    return min(max(a, lo), hi);
}
MARCH_HD inline Dual floor(Dual a) {
    return Dual(glm::floor(a.v));
}
MARCH_HD inline Dual sqrt(Dual a) {
    const float v = glm::sqrt(a.v);
    return {v, v > 0.0f ? a.g * (0.5f / v) : glm::vec3(0.0f)};
}
MARCH_HD inline Dual log(Dual a) {
    return {glm::log(a.v), a.g / a.v};
}
// d(a^e) = e a^(e-1) da, taken as e (a^e / a) da from the value already computed.
MARCH_HD inline Dual pow(Dual a, float e) {
    const float v = glm::pow(a.v, e);
    return {v, a.v != 0.0f ? a.g * (e * (v / a.v)) : glm::vec3(0.0f)};
}
MARCH_HD inline Dual acos(Dual a) {
    const float s = 1.0f - a.v * a.v;
    return {glm::acos(a.v), s > 0.0f ? a.g * (-1.0f / glm::sqrt(s)) : glm::vec3(0.0f)};
}
MARCH_HD inline Dual asin(Dual a) {
    const float s = 1.0f - a.v * a.v;
    return {glm::asin(a.v), s > 0.0f ? a.g * (1.0f / glm::sqrt(s)) : glm::vec3(0.0f)};
}
MARCH_HD inline Dual atan(Dual a) {
    return {glm::atan(a.v), a.g / (1.0f + a.v * a.v)};
}
MARCH_HD inline Dual exp(Dual a) {
    const float v = glm::exp(a.v);
    return {v, a.g * v};
}
// d(a^b) = b a^(b-1) da + a^b log(a) db.
MARCH_HD inline Dual pow(Dual a, Dual b) {
    const float v = glm::pow(a.v, b.v);
    if (a.v > 0.0f) return {v, a.g * (b.v * (v / a.v)) + b.g * (v * glm::log(a.v))};
    return {v, a.v < 0.0f ? a.g * (b.v * (v / a.v)) : glm::vec3(0.0f)};
}
MARCH_HD inline Dual clamp(Dual a, Dual lo, Dual hi) {
    return min(max(a, lo), hi);
}
MARCH_HD inline Dual sign(Dual a) {
    return Dual(sign(a.v));
}
MARCH_HD inline Dual step(Dual edge, Dual x) {
    return Dual(step(edge.v, x.v));
}
MARCH_HD inline Dual atan2(Dual y, Dual x) {
    const float r2 = x.v * x.v + y.v * y.v;
    return {glm::atan(y.v, x.v), r2 > 0.0f ? (x.v * y.g - y.v * x.g) / r2 : glm::vec3(0.0f)};
}

// GLSL's formulas, generic (GLM's fract, mod, mix and smoothstep compute the same).
template <Real S>
MARCH_HD inline S fract(S a) {
    return a - floor(a);
}
template <Real S>
MARCH_HD inline S mod(S a, S b) {
    return a - b * floor(a / b);
}
template <Real S>
MARCH_HD inline S mix(S a, S b, S t) {
    return a + (b - a) * t;
}
template <Real S>
MARCH_HD inline S smoothstep(S e0, S e1, S x) {
    const S t = clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

// Dual vectors. Values from GLM on the values, so dot and length round as glm::dot and
// glm::length do.
MARCH_HD inline DualVec2 abs(DualVec2 a) {
    return {abs(a.x), abs(a.y)};
}
MARCH_HD inline DualVec3 abs(DualVec3 a) {
    return {abs(a.x), abs(a.y), abs(a.z)};
}
MARCH_HD inline DualVec2 max(DualVec2 a, float b) {
    return {max(a.x, b), max(a.y, b)};
}
MARCH_HD inline DualVec3 max(DualVec3 a, float b) {
    return {max(a.x, b), max(a.y, b), max(a.z, b)};
}
MARCH_HD inline DualVec3 min(DualVec3 a, float b) {
    return {min(a.x, b), min(a.y, b), min(a.z, b)};
}
MARCH_HD inline Dual dot(DualVec2 a, glm::vec2 b) {
    return {glm::dot(value(a), b), a.x.g * b.x + a.y.g * b.y};
}
MARCH_HD inline Dual dot(DualVec2 a, DualVec2 b) {
    return {glm::dot(value(a), value(b)),
            a.x.g * b.x.v + a.x.v * b.x.g + (a.y.g * b.y.v + a.y.v * b.y.g)};
}
MARCH_HD inline Dual dot(DualVec3 a, glm::vec3 b) {
    return {glm::dot(value(a), b), a.x.g * b.x + a.y.g * b.y + a.z.g * b.z};
}
MARCH_HD inline Dual dot(glm::vec3 a, DualVec3 b) {
    return dot(b, a);
}
MARCH_HD inline Dual dot(DualVec3 a, DualVec3 b) {
    return {glm::dot(value(a), value(b)), a.x.g * b.x.v + a.x.v * b.x.g +
                                              (a.y.g * b.y.v + a.y.v * b.y.g) +
                                              (a.z.g * b.z.v + a.z.v * b.z.g)};
}
MARCH_HD MARCH_INLINE Dual length(DualVec2 a) {
    const float v = glm::length(value(a));
    return {v, v > 0.0f ? (a.x.v * a.x.g + a.y.v * a.y.g) / v : glm::vec3(0.0f)};
}
MARCH_HD MARCH_INLINE Dual length(DualVec3 a) {
    const float v = glm::length(value(a));
    return {v, v > 0.0f ? (a.x.v * a.x.g + a.y.v * a.y.g + a.z.v * a.z.g) / v : glm::vec3(0.0f)};
}

} // namespace math
} // namespace marcher
