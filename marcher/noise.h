// Procedural noise of the paper's section 4 (cloud textures) and 5.1 (displaced spheres):
// Ken Perlin's improved gradient noise with its fractal sum, and Geoffrey Gardner's
// sum-of-sines cloud texture. Everything is float, header-only and MARCH_HD, so the CPU
// renderer and the CUDA kernels evaluate the very same functions.
//
// Reproducibility. The paper's authors built their Perlin permutation by shuffling 0..255 with
// the C library's rand(), so their images depend on the library they linked (glibc, MSVC and
// the CUDA port all give different clouds and different displaced spheres). Here the shuffle
// is driven by hash32 (marcher/rng.h), an integer hash that is the same on every platform,
// compiler and device: a seed names one table everywhere, and seed 0 is the default.
//
// Lipschitz bounds. A displaced surface sd(p) + a * noise(f * p) is sphere traced with its step
// divided by 1 + a * f * K, where K bounds |grad noise|. kPerlinLipschitz and fbm_lipschitz()
// give such K; the derivation is at kPerlinLipschitz.
//
// Generic. perlin, fbm, their helpers and noise_sin are templates over the number type
// (marcher/dual.h): float gives the noise, Dual also its exact gradient (the lattice cell,
// the hashes and the sine's quadrant come from the value alone, so they are constants).
#pragma once

#include "marcher/dual.h"
#include "marcher/hd.h"
#include "marcher/rng.h"

#include <cstdint>

namespace marcher {

// ---------------------------------------------------------------------------------------------
// Perlin's improved noise (Perlin, "Improving Noise", SIGGRAPH 2002)

// The permutation of 0..255 that hashes lattice points, stored twice (perm[i + 256] ==
// perm[i]) so that nested lookups perm[perm[x] + y] + 1 (at most 511) need no wrap.
struct PerlinTable {
    unsigned char perm[512];
};

// The permutation for `seed`: a Fisher-Yates shuffle of the identity, walking i from 255 down
// to 1 and swapping entry i with entry j, uniform in 0..i. The j-th draw is
// hash32(i ^ hash32(seed)) mapped to 0..i by a 32x32 -> 64-bit multiply (Lemire's range
// reduction, bias below 256 / 2^32). Integer arithmetic only, so the table is bit-identical on
// every platform and compiler, host or device (building it is meant for the host: 256 hashes).
MARCH_HD inline PerlinTable make_perlin_table(std::uint32_t seed) {
    PerlinTable t;
    for (int i = 0; i < 256; ++i) t.perm[i] = static_cast<unsigned char>(i);
    const std::uint32_t key = hash32(seed);
    for (int i = 255; i > 0; --i) {
        const std::uint32_t h = hash32(static_cast<std::uint32_t>(i) ^ key);
        const int j = static_cast<int>(
            (static_cast<std::uint64_t>(h) * static_cast<std::uint64_t>(i + 1)) >> 32);
        const unsigned char tmp = t.perm[i];
        t.perm[i] = t.perm[j];
        t.perm[j] = tmp;
    }
    for (int i = 0; i < 256; ++i) t.perm[256 + i] = t.perm[i];
    return t;
}

// Perlin's quintic fade 6t^5 - 15t^4 + 10t^3: 0 at t = 0, 1 at t = 1, first and second
// derivatives 0 at both ends (so the noise is C2 across cell faces). Its derivative
// 30 t^2 (1 - t)^2 peaks at t = 1/2 with the value 15/8.
template <Real S>
MARCH_HD inline S perlin_fade(S t) {
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

// g . (x, y, z) for the gradient selected by the low 4 bits of hash h. The 12 gradients are
// the midpoints of the cube's edges, (+-1, +-1, 0), (+-1, 0, +-1), (0, +-1, +-1) (length
// sqrt 2), numbered 0..11 in that order with the first sign varying fastest; 12..15 pad the
// set to 16 so that a 4-bit mask selects it, repeating (1,1,0), (-1,1,0), (0,-1,1), (0,-1,-1)
// as Perlin's paper prescribes (the four sum to zero, so the padding adds no bias in the
// mean).
template <Real S>
MARCH_HD inline S perlin_grad_dot(int h, S x, S y, S z) {
    switch (h & 15) {
    case 0:
        return x + y;
    case 1:
        return -x + y;
    case 2:
        return x - y;
    case 3:
        return -x - y;
    case 4:
        return x + z;
    case 5:
        return -x + z;
    case 6:
        return x - z;
    case 7:
        return -x - z;
    case 8:
        return y + z;
    case 9:
        return -y + z;
    case 10:
        return y - z;
    case 11:
        return -y - z;
    case 12:
        return x + y;
    case 13:
        return -x + y;
    case 14:
        return -y + z;
    default:
        return -y - z;
    }
}

template <Real S>
MARCH_HD inline S perlin_lerp(S t, S a, S b) {
    return a + t * (b - a);
}

// Improved Perlin noise at p. The lattice cell containing p has corners c in {0,1}^3 (offset
// by floor(p)); each corner hashes to a gradient g_c through three nested table lookups, and
// the noise is the trilinear interpolation, with weights fade(frac(p)), of the corner values
// g_c . (frac(p) - c). The lattice repeats every 256 units along each axis.
//
// Properties: C2. Range about [-1, 1]: for any table |n| <= sum_c W_c max_g |g . r_c| (in
// the notation at kPerlinLipschitz), whose maximum over the cell is 1.036 (grid search; it is
// exactly 1 at the centre); the default table's sampled extremes are about +-0.976 and its
// standard deviation 0.27. Exactly 0 at every integer lattice point: the fractional position
// is then exactly 0, so only corner 000 has weight, and its value is g . 0. Lipschitz constant
// kPerlinLipschitz. Precise while frac(p) is, i.e. for |p| well below 2^23; from |p| = 2^31,
// where the floor is no int, an axis's cell is 0 (perlin_cell).
// The lattice cell's index along one axis, from the floor of the coordinate: floor & 255, and
// cell 0 where the floor is not an int (NaN, |x| >= 2^31), where a cast would be undefined (x86
// gives INT_MIN, SIMD conversions saturate). One rule for every backend (simd_noise.h).
MARCH_HD inline int perlin_cell(float fl) {
    return glm::abs(fl) < 2147483648.0f ? static_cast<int>(fl) & 255 : 0;
}

template <Real3 V3>
MARCH_HD inline scalar_of<V3> perlin(const PerlinTable& t, V3 p) {
    using S = scalar_of<V3>;
    const glm::vec3 fl = glm::floor(math::value(p));
    const V3 f = p - fl;
    const int X = perlin_cell(fl.x), Y = perlin_cell(fl.y), Z = perlin_cell(fl.z);
    const S u = perlin_fade(f.x), v = perlin_fade(f.y), w = perlin_fade(f.z);

    // Hash of corner (X+i, Y+j, Z+k): perm[perm[perm[X+i] + Y+j] + Z+k].
    const int A = t.perm[X] + Y, B = t.perm[X + 1] + Y;
    const int AA = t.perm[A] + Z, AB = t.perm[A + 1] + Z;
    const int BA = t.perm[B] + Z, BB = t.perm[B + 1] + Z;

    const S x0 = f.x, x1 = f.x - 1.0f;
    const S y0 = f.y, y1 = f.y - 1.0f;
    const S z0 = f.z, z1 = f.z - 1.0f;
    const S n000 = perlin_grad_dot(t.perm[AA], x0, y0, z0);
    const S n100 = perlin_grad_dot(t.perm[BA], x1, y0, z0);
    const S n010 = perlin_grad_dot(t.perm[AB], x0, y1, z0);
    const S n110 = perlin_grad_dot(t.perm[BB], x1, y1, z0);
    const S n001 = perlin_grad_dot(t.perm[AA + 1], x0, y0, z1);
    const S n101 = perlin_grad_dot(t.perm[BA + 1], x1, y0, z1);
    const S n011 = perlin_grad_dot(t.perm[AB + 1], x0, y1, z1);
    const S n111 = perlin_grad_dot(t.perm[BB + 1], x1, y1, z1);

    const S nx00 = perlin_lerp(u, n000, n100), nx10 = perlin_lerp(u, n010, n110);
    const S nx01 = perlin_lerp(u, n001, n101), nx11 = perlin_lerp(u, n011, n111);
    return perlin_lerp(w, perlin_lerp(v, nx00, nx10), perlin_lerp(v, nx01, nx11));
}

// An upper bound on |grad perlin| over all of space, for every table.
//
// Inside a cell, with f = frac(p), corner weights W_c(f) = prod_a (c_a ? s(f_a) : 1 - s(f_a))
// (s the fade) and corner offsets r_c = f - c, the noise is n = sum_c W_c (g_c . r_c), so
//     grad n = sum_c W_c g_c  +  sum_c (g_c . r_c) grad W_c,
// and for a unit direction u
//     u . grad n = sum_c g_c . v_c,   v_c = W_c u + (grad W_c . u) r_c.
// Whatever the table, g_c . v_c is at most max_g g . v_c = |v_c|_(2) (the sum of the two
// largest |components|, since every gradient has two unit entries), hence
//     |grad n(f)| <= F(f) = max_u sum_c |v_c(f, u)|_(2),
// a function of the position in the cell alone; its supremum is the Lipschitz constant of
// the construction (every table's maximum gradient is at most that).
//
// Elementary bounds on the two sums: the first is a convex combination of vectors of length
// sqrt 2, so at most sqrt 2. In the second, component a is s'(f_a) times the weighted
// difference of corner values along the edges parallel to a; s' <= 15/8, each corner value
// is at most the sum of |r_c| components, and the interpolated |offsets| are at most 1/2 per
// axis ((1 - s(t)) t + s(t)(1 - t) <= 1/2), so each component is at most (15/8) * 3 and
// |grad n| <= sqrt 2 + sqrt 3 * 45/8 = 11.2: true, but three times the real worst case,
// because no gradient assignment makes all three components large at once.
//
// The sharp value: at the cell centre f = (1/2, 1/2, 1/2) with u along an axis, say x,
// W_c = 1/8 and d/dx W_c = +-15/32, so v_c = (-7/64, +-15/64, +-15/64) and each corner
// contributes 30/64: F = 8 * 30/64 = 15/4, attained by gradients (0, +-1, +-1) that make the
// corner values g_c . r_c -1 on the face x = 0 and +1 on the face x = 1.
// Nowhere else is F larger: a dense search (33^3 positions x 2000 directions, refined) finds
// its maximum 15/4 exactly there, and an interval-arithmetic branch and bound over the cell
// (by symmetry f in [0, 1/2]^3 sorted; F is convex in u, so a box of directions is bounded at
// its vertices) certifies F <= 3.76 everywhere (up to the double rounding of the interval
// arithmetic, far below the margin; the hidden test "[.certify]" reruns it, about 3 minutes).
// kPerlinLipschitz is that certified 3.76
// (0.3 % above 15/4); noise_test.cpp re-checks it on the default table (sampled gradients
// reach 3.0 at random points, 3.65 at the best of its 2^24 cell centres) and against F on a
// grid of cell positions.
inline constexpr float kPerlinLipschitz = 3.76f;

// ---------------------------------------------------------------------------------------------
// Fractal sum (fBm)

// Fractal Brownian motion: sum over i < octaves of gain^i * perlin(lacunarity^i * p), divided
// by the sum of |gain^i| (the amplitudes), so that |fbm| <= max |perlin| and the range stays
// that of perlin. octaves < 1 is treated as 1. Lipschitz constant fbm_lipschitz(...).
template <Real3 V3>
MARCH_HD inline scalar_of<V3> fbm(const PerlinTable& t, V3 p, int octaves, float lacunarity,
                                  float gain) {
    scalar_of<V3> sum = 0.0f;
    float norm = 0.0f, amp = 1.0f, freq = 1.0f;
    for (int i = 0; i < (octaves < 1 ? 1 : octaves); ++i) {
        sum += amp * perlin(t, freq * p);
        norm += glm::abs(amp);
        amp *= gain;
        freq *= lacunarity;
    }
    return sum / norm;
}

// Lipschitz constant of fbm(., octaves, lacunarity, gain): octave i is perlin scaled by
// lacunarity^i in space and gain^i in value, so its gradient is at most
// |gain^i| |lacunarity^i| K; the sum of these over the sum of |gain^i|.
MARCH_HD inline float fbm_lipschitz(int octaves, float lacunarity, float gain) {
    float num = 0.0f, norm = 0.0f, amp = 1.0f, freq = 1.0f;
    for (int i = 0; i < (octaves < 1 ? 1 : octaves); ++i) {
        num += glm::abs(amp) * glm::abs(freq) * kPerlinLipschitz;
        norm += glm::abs(amp);
        amp *= gain;
        freq *= lacunarity;
    }
    return num / norm;
}

// The texture value T in [0, 1] of the paper's cloud materials: 0.5 (n + 1), clamped.
MARCH_HD inline float to_unit(float n) {
    return glm::clamp(0.5f * (n + 1.0f), 0.0f, 1.0f);
}

// ---------------------------------------------------------------------------------------------
// Gardner's cloud texture (Gardner, "Visual Simulation of Clouds", SIGGRAPH 1985)
//
//   T(x, y, z) = k * sum_{i=1..n} [C_i sin(FX_i x + PX_i) + T0]
//                  * sum_{i=1..n} [C_i sin(FY_i y + PY_i) + T0]
//   FX_{i+1} = 2 FX_i,  FY_{i+1} = 2 FY_i,  C_{i+1} = 0.707 C_i,  3 < n < 8,
//   PX_1 = PY_1 = 0, and for i > 1
//   PX_i = (pi/2) sin(0.5 FY_{i-1} y) + pi sin(0.5 FX_i z),
//   PY_i = (pi/2) sin(0.5 FX_{i-1} x) + pi sin(0.5 FY_i z).
//
// The phases: the paper prints PY_i = pi/2 sin(.5 FX_{i-1} i X) + pi sin(FX_i Z/2), with a
// stray "i" and FX in PY's z term; Gardner's paper itself was not available to check. Read
// consistently, each axis's phase is driven by the other axis at half the previous octave's
// frequency (that cross-coupling is what breaks the grid of a plain product of sines) plus z
// at half the octave's own frequency (what makes the texture solid), so PY mirrors PX with
// x <-> y, FX <-> FY. The one 1985 implementation found (BRL-CAD's 2D cloud shader by
// P. Dykstra) agrees on the cross-coupling, the pi/2 amplitude, the per-term T0 and the
// 0.707 decay (it has no z); SIGGRAPH '99 course notes (McReynolds and Blythe) print a 2D
// variant whose phases follow the same axis, which loses the coupling. The authors' own code
// departs from both (T0 inside the sine, the first X term dropped, FY built from FX, an ad hoc (T +
// 3)/10 for k); it is not followed. Frequencies are in radians per unit: FX_1 = fx, FY_1 = fy
// (BRL-CAD multiplies by 2 pi).
//
// k: T0 is inside each term as Gardner writes it, so each sum lies in
// [n T0 - S_C, n T0 + S_C] with S_C = sum_i |C_i|; |each sum| <= S = S_C + n |T0|, and
// k = 1 / S^2 makes |T| <= 1 everywhere, approached where all sines peak together (with the
// default parameters the sampled maximum of k * raw is about 0.92).
//
// n outside 4..7 is clamped to that range (documented, not asserted: device code cannot
// report, and the clamp also bounds the loop).

// sin x in float arithmetic only, for host and device alike. CUDA's sinf carries a Payne-Hanek
// slow path for huge arguments that computes in double (ptxas's
// --warn-on-double-precision-use flags every sinf), so Gardner's sines use this instead: the
// argument is reduced by k pi/2, k = round(2x/pi), with pi/2 split in three parts
// (Cody-Waite: the first two products are exact), and the remainder r in [-pi/4, pi/4] goes
// to the sine or cosine polynomial of the quadrant (Cephes' minimax coefficients for
// sinf/cosf). Error about 1e-7 (sampled maximum 9e-8 for |x| <= 10^4; noise_test.cpp
// demands 2e-7 up to 1000), growing for much larger |x| as r inherits the rounding of k pi/2;
// at most 1 in magnitude for every finite x. The same formula runs on CPU and GPU.
//
// Generic: for a Dual argument the quadrant k comes from the value, and the gradient is the
// derivative of the polynomial that gives the value (within 3.2e-7 of cos x for
// |x| <= 1000, sampled; gradient_test.cpp demands 1e-6 up to 100).
//
// noise_cos is the same reduction one quadrant on (cos x = sin(x + pi/2), with the pi/2 added
// to the exact quadrant count rather than to the rounded argument), so it is as accurate.
template <int kQuarterTurns, Real S>
MARCH_HD inline S noise_sin_quadrant(S x) {
    const float k = glm::floor(math::value(x) * 0.636619772f + 0.5f); // round(x / (pi/2))
    const S r = ((x - k * 1.5703125f) - k * 4.837512969970703125e-4f) - k * 7.54978995489188216e-8f;
    const S r2 = r * r;
    const S s = r + r * r2 * (-1.66666546e-1f + r2 * (8.33216087e-3f + r2 * -1.95152959e-4f));
    const S c = 1.0f - 0.5f * r2 +
                r2 * r2 * (4.16666457e-2f + r2 * (-1.38873163e-3f + r2 * 2.44331571e-5f));
    const float kq = kQuarterTurns == 0 ? k : k + float(kQuarterTurns); // exact, |k| < 2^24
    const float q = kq - 4.0f * glm::floor(0.25f * kq);                 // quadrant mod 4
    const S v = (q == 0.0f || q == 2.0f) ? s : c;
    return math::clamp((q >= 2.0f) ? -v : v, -1.0f, 1.0f);
}
template <Real S>
MARCH_HD inline S noise_sin(S x) {
    return noise_sin_quadrant<0>(x);
}
template <Real S>
MARCH_HD inline S noise_cos(S x) {
    return noise_sin_quadrant<1>(x);
}

// Parameters of Gardner's texture. n: number of sines per axis (clamped to 4..7); fx, fy:
// first frequencies FX_1, FY_1 (radians per unit); c: first amplitude C_1; t0: the contrast
// T0 added to every term.
struct GardnerParams {
    int n = 6;
    float fx = 1, fy = 1;
    float c = 1;
    float t0 = 0.5f;
};

// n clamped to Gardner's 3 < n < 8.
MARCH_HD inline int gardner_terms(const GardnerParams& g) {
    return g.n < 4 ? 4 : (g.n > 7 ? 7 : g.n);
}

// The product of the two sums without k. Smooth; bounded by 1 / gardner_k(g) in magnitude.
MARCH_HD inline float gardner_raw(const GardnerParams& g, glm::vec3 p) {
    constexpr float kHalfPi = 1.57079633f, kPi = 3.14159265f;
    const int n = gardner_terms(g);
    float fx = g.fx, fy = g.fy, c = g.c;
    float sx = 0.0f, sy = 0.0f;
    float px = 0.0f, py = 0.0f; // PX_1 = PY_1 = 0
    for (int i = 1; i <= n; ++i) {
        sx += c * noise_sin(fx * p.x + px) + g.t0;
        sy += c * noise_sin(fy * p.y + py) + g.t0;
        // Phases of term i + 1 from FX_i, FY_i (the "previous" frequencies) and the next ones.
        const float fx_next = 2.0f * fx, fy_next = 2.0f * fy;
        px = kHalfPi * noise_sin(0.5f * fy * p.y) + kPi * noise_sin(0.5f * fx_next * p.z);
        py = kHalfPi * noise_sin(0.5f * fx * p.x) + kPi * noise_sin(0.5f * fy_next * p.z);
        fx = fx_next;
        fy = fy_next;
        c *= 0.707f;
    }
    return sx * sy;
}

// k = 1 / S^2 with S = sum_{i=1..n} |C_i| + n |T0| (see above), so |k * raw| <= 1. 0 when S
// is 0 (then raw is 0 too).
MARCH_HD inline float gardner_k(const GardnerParams& g) {
    const int n = gardner_terms(g);
    float s = 0.0f, c = glm::abs(g.c);
    for (int i = 0; i < n; ++i) {
        s += c + glm::abs(g.t0);
        c *= 0.707f;
    }
    return s > 0.0f ? 1.0f / (s * s) : 0.0f;
}

// Gardner's texture value T = k * raw, clamped to [0, 1] (negative only when T0 is too small
// for the sums to stay positive).
MARCH_HD inline float gardner(const GardnerParams& g, glm::vec3 p) {
    return glm::clamp(gardner_k(g) * gardner_raw(g, p), 0.0f, 1.0f);
}

} // namespace marcher
