// Procedural surfaces (the paper's section 5): displaced spheres and the Mandelbulb.
//
// Displacement raises the Lipschitz constant above 1, so these functions are not distance
// bounds as they stand; each comes with its constant L, and the compiler divides the leaf's
// value by L (a function divided by its Lipschitz constant is 1-Lipschitz with the same zero
// set, hence a bound that sphere tracing may step by).
#pragma once

#include "marcher/complex_power.h"
#include "marcher/dual.h"
#include "marcher/hd.h"
#include "marcher/noise.h"

namespace marcher {

// Sines go through noise.h's noise_sin: the C library's and CUDA's sinf reduce large
// arguments in double, and device code must stay in float.
//
// The SDFs are templates over the number type (marcher/dual.h), so the Dual instantiation
// differentiates the very formula the float one evaluates, the Mandelbulb's iteration included.

// The paper's perturbed sphere, |p| - r + c sin(phi + f x) sin(phi + f y) sin(phi + f z).
// Its authors' code has phi = 0 and frequency f; the paper writes f = 1 and a phase phi.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdPerturbedSphere(V3 p, float r, float c, float f, float phi) {
    return math::length(p) - r +
           c * noise_sin(phi + f * p.x) * noise_sin(phi + f * p.y) * noise_sin(phi + f * p.z);
}

// Lipschitz constant of sdPerturbedSphere: 1 + |c| f. With a = sin, b, c' the three sine
// factors, |grad(a b c')|^2 / f^2 = cos^2 A sin^2 B sin^2 C + (two more) = vw + uw + uv - 3uvw
// for u, v, w = sin^2 of the arguments in [0, 1]; that is multilinear, so its maximum is at a
// vertex of the unit cube: 1. The product's gradient is thus at most f, and c times it c f.
MARCH_HD inline float perturbed_sphere_lipschitz(float c, float f) {
    return 1.0f + glm::abs(c) * f;
}

// Sphere displaced by Perlin fBm: |p| - r + a fbm(f p).
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdPerlinSphere(const PerlinTable& table, V3 p, float r, float a,
                                             float f, int octaves) {
    return math::length(p) - r + a * fbm(table, f * p, octaves, 2.0f, 0.5f);
}

// Lipschitz constant of sdPerlinSphere: 1 + |a| f L_fbm, from noise.h's bound on fbm.
MARCH_HD inline float perlin_sphere_lipschitz(float a, float f, int octaves) {
    return 1.0f + glm::abs(a) * f * fbm_lipschitz(octaves, 2.0f, 0.5f);
}

// |perlin| <= sqrt(6): each corner value is a dot product of a gradient of length sqrt(2) with
// an offset of length at most sqrt(3), and the interpolation is a convex combination; fbm
// keeps perlin's range. Loose (the sampled maximum is about 1), but certain.
inline constexpr float kPerlinBound = 2.4494898f;

// A displaced sphere's bound from the value v of its displaced SDF: v / L near the shell; far
// outside it (by more than the largest displacement `reach`), the distance to the bounding
// sphere |p| - (radius + reach), which needs no noise and steps farther. In between, both are
// lower bounds and the larger is taken, capped by 2 reach - far so that the two regimes meet
// continuously (max and min of 1-Lipschitz functions stay 1-Lipschitz).
template <Real S>
MARCH_HD inline S displaced_bound(S length_p, float radius, float reach, S v, float inv_lipschitz) {
    const S far = length_p - (radius + reach);
    if (far > reach) return far;
    const S near = v * inv_lipschitz;
    return far > 0.0f ? math::min(math::max(far, near), 2.0f * reach - far) : near;
}

// Whether the Mandelbulb of `power` takes mandelbulb_power's algebraic z^n: integer powers
// (scene files allow 2 to 16; the paper's is 8). Other powers keep the trigonometric form.
MARCH_HD inline bool mandelbulb_integer_power(float power) {
    return power >= 2.0f && power <= 64.0f && power == glm::floor(power);
}

// The Mandelbulb's z^n for integer n without trigonometry: the paper's
// r^n (sin n theta cos n phi, sin n theta sin n phi, cos n theta), theta = acos(z.z / r) in
// [0, pi] and phi = atan2(z.y, z.x), so cos theta = z.z / r, sin theta = rho / r
// (rho = |(z.x, z.y)|), cos phi = z.x / rho and sin phi = z.y / rho, and by de Moivre
// r^n (cos n theta + i sin n theta) = (z.z + i rho)^n and cos n phi + i sin n phi =
// ((z.x + i z.y) / rho)^n. On the z axis (rho = 0) phi is taken as 0: the first two
// components are r^n sin(n theta) = Im (z.z + 0i)^n = 0 times it, whatever phi is. Only
// products, sums, one square root and two divisions, all correctly rounded on the CPU and on
// the GPU (--fmad=false), so the orbit is the same on both, where acos, atan2 and pow came from
// two libraries; what still does is the ball's radius r_set (powf, once per evaluation) and the
// final ln r of sdMandelbulb.
template <Real3 V3>
MARCH_HD inline V3 mandelbulb_power(V3 z, int n) {
    using S = scalar_of<V3>;
    const S rho = math::sqrt(z.x * z.x + z.y * z.y);
    const Complex<S> a = complex_pow(Complex<S>{z.z, rho}, n);
    Complex<S> b{S(1.0f), S(0.0f)};
    if (rho > 0.0f) b = complex_pow(Complex<S>{z.x / rho, z.y / rho}, n);
    return V3(a.im * b.re, a.im * b.im, a.re);
}

// The Mandelbulb of power n by the standard distance estimator 0.5 ln(r) r / dr, iterating
// z <- z^n + p in spherical coordinates (theta = acos(z.z / r), phi = atan2(z.y, z.x), as the
// paper writes them; for integer n by mandelbulb_power, the same map without the angles) with
// dr <- n r^(n-1) dr + 1 from dr = 1. The paper omits the estimator
// (shared/DESIGN.md, errata). For orbits that stay bounded the same formula is kept (it is
// negative where |z| ends below 1, as near the origin, and 0 at the origin itself). Not a
// proven bound; marchlab sdfcheck measures it. `step_factor` scales the estimate only (the
// compiler's factor below 1 for estimates, compile.cpp), not the ball's distance far out, which
// is a bound as it stands and keeps the bounding sphere's contract (program.h, Op::Bound).
// simd_eval.cpp's lanes mirror the integer-power loop operation for operation.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdMandelbulb(V3 p, float power, int iterations, float bailout,
                                           float step_factor = 1.0f) {
    using S = scalar_of<V3>;
    // |z^n| = |z|^n, so for |c| > 2^(1/(n-1)) = r_set, |z^n + c| >= |c|^n - |c| > |c| and the
    // orbit escapes: the set lies in the ball of radius r_set. Far outside it the estimator
    // overshoots (0.5 ln(10) 10 = 11.5 at |p| = 10), so there the ball's distance is used.
    const float r_set = glm::pow(2.0f, 1.0f / (power - 1.0f));
    const S lp = math::length(p);
    if (lp > r_set + 0.5f) return lp - r_set;
    const bool algebraic = mandelbulb_integer_power(power);
    const int n = int(power);
    V3 z = p;
    S dr = 1.0f;
    S r = lp;
    for (int i = 0; i < iterations; ++i) {
        if (r > bailout) break;
        if (r == 0.0f) { // z^n = 0: the orbit restarts at p
            z = p, r = lp, dr = 1.0f;
            continue;
        }
        if (algebraic) {
            dr = power * real_pow(r, n - 1) * dr + 1.0f;
            z = mandelbulb_power(z, n) + p;
        } else {
            const S theta = math::acos(math::clamp(z.z / r, -1.0f, 1.0f)) * power;
            const S phi = math::atan2(z.y, z.x) * power;
            const S rn = math::pow(r, power);
            dr = power * (rn / r) * dr + 1.0f;
            constexpr float kHalfPi = 1.57079633f;
            const S st = noise_sin(theta), ct = noise_sin(theta + kHalfPi);
            const S sp = noise_sin(phi), cp = noise_sin(phi + kHalfPi);
            z = rn * V3(st * cp, st * sp, ct) + p;
        }
        r = math::length(z);
    }
    return r > 0.0f ? 0.5f * math::log(r) * r / dr * step_factor : S(0.0f);
}

} // namespace marcher
