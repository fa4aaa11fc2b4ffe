// Interval arithmetic in double, host only: for each operation an interval that contains the
// exact (real-number) result for every choice of the operands inside their intervals. It
// serves the certified Lipschitz bounds of function surfaces (marcher/expr_lipschitz.h).
//
// Rounding. The hardware rounds to nearest, so a computed bound may lie half an ulp inside
// the exact one. Rather than switch the rounding mode (which the compiler may constant-fold
// or reorder around, and which libm does not honour), every bound is pushed outward after it
// is computed:
//   - + - * / and sqrt are correctly rounded (IEEE 754), within half an ulp: one step of
//     nextafter outward contains the exact value;
//   - the libm functions (sin, cos, tan, asin, acos, atan, atan2, exp, log, pow) are not
//     correctly rounded; glibc documents at most 1 to 2 ulp for them in double. Their bounds
//     are widened by a relative 2^-50 (4 to 8 ulp) and then one nextafter step, a margin of
//     at least twice the documented error.
// Exact operations (negation, abs, min, max, comparisons, floor) are not widened. Bounds may
// be infinite: an infinite bound means "unbounded", and 0 times an infinite bound is taken as
// 0 (each true value is finite, so a factor that is exactly 0 gives 0), as usual in extended
// interval arithmetic. NaN never appears in a returned bound; an operation whose result is
// undefined somewhere on its operands returns entire() and leaves the diagnosis to the caller.
//
// The compile flags must keep IEEE semantics: no -ffast-math (it would fold the infinities
// and NaN checks away); the project builds with -fno-math-errno -ffp-contract=off only.
#pragma once

namespace marcher {

struct Interval {
    double lo = 0, hi = 0;
};

Interval point(double x);
Interval entire();
bool finite(Interval a);
bool contains(Interval a, double x);
// max |x| over a: the magnitude; min |x| over a: the mignitude (0 when a contains 0).
double mag(Interval a);
double mig(Interval a);
Interval hull(Interval a, Interval b);
// a intersected with [-c, c] (c >= 0); where they are disjoint (never, for the sound
// enclosures this is used on) the result is the nearest end of [-c, c].
Interval clip(Interval a, double c);

// One ulp outward, and the libm margin.
double down(double x);
double up(double x);
double libm_down(double x);
double libm_up(double x);

Interval operator-(Interval a);
Interval operator+(Interval a, Interval b);
Interval operator-(Interval a, Interval b);
Interval operator*(Interval a, Interval b);
// entire() when b contains 0.
Interval operator/(Interval a, Interval b);
Interval sqr(Interval a);
Interval min(Interval a, Interval b);
Interval max(Interval a, Interval b);
Interval abs(Interval a);

// Elementary functions on their domains; the caller clamps or refuses outside them.
Interval sqrt(Interval a); // a >= 0
Interval exp(Interval a);
Interval log(Interval a); // a > 0
Interval sin(Interval a);
Interval cos(Interval a);
Interval tan(Interval a); // no pole pi/2 + k pi inside a (tan_has_pole)
Interval atan(Interval a);
Interval asin(Interval a); // a inside [-1, 1]
Interval acos(Interval a); // a inside [-1, 1]
// x^p for x > 0 and any real p; x^n for any x and an integer n, in |n| products (meant for
// small |n|), entire() where n < 0 and x holds 0.
Interval pow_positive(Interval x, double p);
Interval pow_integer(Interval x, int n);
// The angle of the points (x, y) of the box, where the box holds neither the origin nor a
// point of the negative x axis (atan2's cut); entire() otherwise.
Interval atan2(Interval y, Interval x);

// Whether a holds a pole of tan (pi/2 + k pi), or might within the rounding of pi.
bool tan_has_pole(Interval a);

} // namespace marcher
