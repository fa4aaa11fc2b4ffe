// Integer powers by binary powering, of a real number and of a complex one, for the
// Mandelbulb's z^n (sdf_procedural.h). Generic over any number type with +, - and *: float
// (the CPU and the GPU alike) and Dual (dual.h: the gradient comes by the chain rule through
// the same products). simd_eval.cpp's cx_pow and real_pow mirror these on lane vectors (a
// Highway target's vector operations are only defined inside its own code). So every backend
// does the same IEEE multiplications and additions in the same order, with no library call
// for the platforms' math libraries to round differently.
//
// w^n for n >= 1 multiplies the squarings w, w^2, w^4, ... that n's set bits select, from the
// lowest up: n = 8 is three squarings and no product, n = 5 is w * w^4.
#pragma once

#include "marcher/hd.h"

namespace marcher {

template <class S>
struct Complex {
    S re, im;
};

template <class S>
MARCH_HD inline Complex<S> complex_mul(const Complex<S>& a, const Complex<S>& b) {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}

// (a + ib)^2 = a^2 - b^2 + 2ab i; ab + ab is 2ab exactly, with no constant of S's type needed.
template <class S>
MARCH_HD inline Complex<S> complex_square(const Complex<S>& a) {
    const S ab = a.re * a.im;
    return {a.re * a.re - a.im * a.im, ab + ab};
}

// w^n, n >= 1.
template <class S>
MARCH_HD inline Complex<S> complex_pow(Complex<S> w, int n) {
    Complex<S> acc = w;
    bool have = false;
    for (;;) {
        if (n & 1) {
            acc = have ? complex_mul(acc, w) : w;
            have = true;
        }
        n >>= 1;
        if (n == 0) return acc;
        w = complex_square(w);
    }
}

// x^n, n >= 1, by the same powering.
template <class S>
MARCH_HD inline S real_pow(S x, int n) {
    S acc = x;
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

} // namespace marcher
