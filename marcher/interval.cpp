#include "marcher/interval.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace marcher {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// 0 times an infinite bound is 0 (see the header).
double times(double a, double b) {
    return (a == 0 || b == 0) ? 0.0 : a * b;
}

Interval outward(double lo, double hi) {
    return {down(lo), up(hi)};
}
Interval libm_outward(double lo, double hi) {
    return {libm_down(lo), libm_up(hi)};
}

// Whether a holds offset + k period for an integer k, erring towards yes: the slack covers
// the rounding of pi and of the quotient while |a| is below kReduceLimit.
constexpr double kReduceLimit = 1e6;
bool holds_phase(Interval a, double offset, double period) {
    constexpr double slack = 1e-9;
    const double k_lo = std::ceil((a.lo - offset) / period - slack);
    const double k_hi = std::floor((a.hi - offset) / period + slack);
    return k_lo <= k_hi;
}

// sin(x + shift) over a, shift a multiple of pi/2 (the cosine is the sine shifted by pi/2).
Interval sin_shifted(Interval a, double shift, double (*f)(double)) {
    if (!finite(a) || a.hi - a.lo >= 2 * kPi || mag(a) > kReduceLimit) return {-1, 1};
    const double fa = f(a.lo), fb = f(a.hi);
    Interval r = libm_outward(std::min(fa, fb), std::max(fa, fb));
    if (holds_phase(a, kPi / 2 - shift, 2 * kPi)) r.hi = 1;
    if (holds_phase(a, -kPi / 2 - shift, 2 * kPi)) r.lo = -1;
    return {std::max(r.lo, -1.0), std::min(r.hi, 1.0)};
}

} // namespace

Interval point(double x) {
    return {x, x};
}
Interval entire() {
    return {-kInf, kInf};
}
bool finite(Interval a) {
    return std::isfinite(a.lo) && std::isfinite(a.hi);
}
bool contains(Interval a, double x) {
    return a.lo <= x && x <= a.hi;
}
double mag(Interval a) {
    return std::max(std::fabs(a.lo), std::fabs(a.hi));
}
double mig(Interval a) {
    return contains(a, 0) ? 0.0 : std::min(std::fabs(a.lo), std::fabs(a.hi));
}
Interval hull(Interval a, Interval b) {
    return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}
Interval clip(Interval a, double c) {
    return {std::clamp(a.lo, -c, c), std::clamp(a.hi, -c, c)};
}

double down(double x) {
    return std::nextafter(x, -kInf);
}
double up(double x) {
    return std::nextafter(x, kInf);
}
double libm_down(double x) {
    return down(x - std::fabs(x) * 0x1p-50);
}
double libm_up(double x) {
    return up(x + std::fabs(x) * 0x1p-50);
}

Interval operator-(Interval a) {
    return {-a.hi, -a.lo};
}
Interval operator+(Interval a, Interval b) {
    return outward(a.lo + b.lo, a.hi + b.hi);
}
Interval operator-(Interval a, Interval b) {
    return outward(a.lo - b.hi, a.hi - b.lo);
}

Interval operator*(Interval a, Interval b) {
    const double p[4] = {times(a.lo, b.lo), times(a.lo, b.hi), times(a.hi, b.lo),
                         times(a.hi, b.hi)};
    return outward(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}

Interval operator/(Interval a, Interval b) {
    if (contains(b, 0)) return entire();
    const double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    for (double v : q)
        if (std::isnan(v)) return entire(); // inf / inf
    return outward(*std::min_element(q, q + 4), *std::max_element(q, q + 4));
}

Interval sqr(Interval a) {
    const double l = times(a.lo, a.lo), h = times(a.hi, a.hi);
    if (contains(a, 0)) return {0, up(std::max(l, h))};
    return {std::max(0.0, down(std::min(l, h))), up(std::max(l, h))};
}

Interval min(Interval a, Interval b) {
    return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
}
Interval max(Interval a, Interval b) {
    return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
}
Interval abs(Interval a) {
    if (a.lo >= 0) return a;
    if (a.hi <= 0) return -a;
    return {0, mag(a)};
}

Interval sqrt(Interval a) {
    return {std::max(0.0, down(std::sqrt(std::max(a.lo, 0.0)))),
            up(std::sqrt(std::max(a.hi, 0.0)))};
}

Interval exp(Interval a) {
    return {std::max(0.0, libm_down(std::exp(a.lo))), libm_up(std::exp(a.hi))};
}

Interval log(Interval a) {
    if (!(a.lo > 0)) return entire();
    return libm_outward(std::log(a.lo), std::log(a.hi));
}

Interval sin(Interval a) {
    return sin_shifted(a, 0, [](double x) { return std::sin(x); });
}
Interval cos(Interval a) {
    return sin_shifted(a, kPi / 2, [](double x) { return std::cos(x); });
}

bool tan_has_pole(Interval a) {
    return !finite(a) || a.hi - a.lo >= kPi || mag(a) > kReduceLimit ||
           holds_phase(a, kPi / 2, kPi);
}

Interval tan(Interval a) {
    if (tan_has_pole(a)) return entire();
    return libm_outward(std::tan(a.lo), std::tan(a.hi));
}

Interval atan(Interval a) {
    const double h = kPi / 2 * (1 + 0x1p-50);
    const Interval r = libm_outward(std::atan(a.lo), std::atan(a.hi));
    return {std::max(r.lo, -h), std::min(r.hi, h)};
}

Interval asin(Interval a) {
    const double l = std::clamp(a.lo, -1.0, 1.0), h = std::clamp(a.hi, -1.0, 1.0);
    return libm_outward(std::asin(l), std::asin(h));
}

Interval acos(Interval a) {
    const double l = std::clamp(a.lo, -1.0, 1.0), h = std::clamp(a.hi, -1.0, 1.0);
    const Interval r = libm_outward(std::acos(h), std::acos(l));
    return {std::max(r.lo, 0.0), r.hi};
}

Interval pow_positive(Interval x, double p) {
    if (!(x.lo > 0)) return entire();
    const double a = std::pow(x.lo, p), b = std::pow(x.hi, p); // monotone in x
    return {std::max(0.0, libm_down(std::min(a, b))), libm_up(std::max(a, b))};
}

Interval pow_integer(Interval x, int n) {
    if (n == 0) return point(1);
    if (n < 0) return point(1) / pow_integer(x, -n);
    // x^n is monotone in x for odd n, and in |x| for even n: its ends are the ends' powers.
    const Interval base = (n % 2 == 0) ? abs(x) : x;
    Interval lo = point(1), hi = point(1);
    for (int k = 0; k < n; ++k) {
        lo = lo * point(base.lo);
        hi = hi * point(base.hi);
    }
    return {lo.lo, hi.hi};
}

Interval atan2(Interval y, Interval x) {
    if (contains(y, 0) && x.lo <= 0) return entire();
    // The box is convex and misses the origin and the cut: its angles span those of its
    // corners.
    const double c[4] = {std::atan2(y.lo, x.lo), std::atan2(y.lo, x.hi), std::atan2(y.hi, x.lo),
                         std::atan2(y.hi, x.hi)};
    return libm_outward(*std::min_element(c, c + 4), *std::max_element(c, c + 4));
}

} // namespace marcher
