#include "marcher/expr_enclosure.h"

#include "marcher/noise.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace marcher {

const double kNoiseLipschitz = double(kPerlinLipschitz) * (1 + 1e-6);

namespace {

using scene::ExprKind;
using scene::Function;
using E = Enclosure;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Upper bounds of sums and products of non-negative bounds (0 times infinity is 0; 0 stays
// exact).
double uadd(double a, double b) {
    return a + b == 0 ? 0.0 : up(a + b);
}
double umul(double a, double b) {
    return (a == 0 || b == 0) ? 0.0 : up(a * b);
}
double udiv(double a, double b) {
    return a == 0 ? 0.0 : (b > 0 ? up(a / b) : kInf);
}
double usqrt(double a) {
    return a == 0 ? 0.0 : up(std::sqrt(a));
}

double gradient_norm(const E& a) {
    double s = 0;
    for (Interval g : a.gradient) s = uadd(s, umul(mag(g), mag(g)));
    return usqrt(s);
}

E constant(Interval v) {
    return {v, {}, 0};
}

E unbounded(Trouble t = Trouble::None) {
    E r{entire(), {entire(), entire(), entire()}, kInf};
    r.trouble = t;
    return r;
}

E neg(const E& a) {
    return {-a.value, {-a.gradient[0], -a.gradient[1], -a.gradient[2]}, a.lipschitz};
}

E add(const E& a, const E& b) {
    E r{a.value + b.value, {}, uadd(a.lipschitz, b.lipschitz)};
    for (int i = 0; i < 3; ++i) r.gradient[i] = a.gradient[i] + b.gradient[i];
    return r;
}

E sub(const E& a, const E& b) {
    return add(a, neg(b));
}

E mul(const E& a, const E& b) {
    E r{a.value * b.value,
        {},
        uadd(umul(mag(a.value), b.lipschitz), umul(mag(b.value), a.lipschitz))};
    for (int i = 0; i < 3; ++i) r.gradient[i] = a.value * b.gradient[i] + b.value * a.gradient[i];
    return r;
}

E div(const E& a, const E& b) {
    if (contains(b.value, 0)) return unbounded();
    E r{a.value / b.value, {}, 0};
    r.lipschitz =
        udiv(uadd(a.lipschitz, umul(mag(r.value), b.lipschitz)), mig(b.value)); // mig exact
    for (int i = 0; i < 3; ++i) r.gradient[i] = (a.gradient[i] - r.value * b.gradient[i]) / b.value;
    return r;
}

// h(a), where h takes the values `value` and has derivatives `deriv` over a's values.
E chain(const E& a, Interval value, Interval deriv) {
    E r{value, {}, umul(mag(deriv), a.lipschitz)};
    for (int i = 0; i < 3; ++i) r.gradient[i] = deriv * a.gradient[i];
    return r;
}

E join(const E& a, const E& b, Interval value) {
    E r{value, {}, std::max(a.lipschitz, b.lipschitz)};
    for (int i = 0; i < 3; ++i) r.gradient[i] = hull(a.gradient[i], b.gradient[i]);
    return r;
}

E emin(const E& a, const E& b) {
    if (a.value.hi <= b.value.lo) return a;
    if (b.value.hi <= a.value.lo) return b;
    return join(a, b, min(a.value, b.value));
}

E emax(const E& a, const E& b) {
    if (a.value.lo >= b.value.hi) return a;
    if (b.value.lo >= a.value.hi) return b;
    return join(a, b, max(a.value, b.value));
}

E eabs(const E& a) {
    if (a.value.lo >= 0) return a;
    if (a.value.hi <= 0) return neg(a);
    E r{abs(a.value), {}, a.lipschitz};
    for (int i = 0; i < 3; ++i) r.gradient[i] = {-mag(a.gradient[i]), mag(a.gradient[i])};
    return r;
}

// An upper bound on the Perron root of the non-negative k x k matrix a, which is at most
// max_i (a v)_i / v_i for every positive v (Collatz-Wielandt); v from a few power iterations
// makes that tight.
double perron_bound(const double a[3][3], int k) {
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j)
            if (!std::isfinite(a[i][j])) return kInf;
    double v[3] = {1, 1, 1};
    for (int it = 0; it < 30; ++it) {
        double w[3] = {}, top = 0;
        for (int i = 0; i < k; ++i) {
            for (int j = 0; j < k; ++j) w[i] += a[i][j] * v[j];
            top = std::max(top, w[i]);
        }
        if (top == 0) return 0;
        for (int i = 0; i < k; ++i) v[i] = std::max(w[i] / top, 1e-6);
    }
    double bound = 0;
    for (int i = 0; i < k; ++i) {
        double w = 0;
        for (int j = 0; j < k; ++j) w = uadd(w, umul(a[i][j], v[j]));
        bound = std::max(bound, udiv(w, v[i]));
    }
    return up(bound * (1 + 0x1p-40));
}

// A bound on ||J||_2 for the Jacobian J whose rows are the arguments' gradients: the root of
// the Perron bound of the Gram matrix J J^T's magnitudes, each row's square norm at most
// min(L^2, sum of its entries' squared magnitudes), each cross term the magnitude of the
// rows' interval dot product (|J J^T| <= that entrywise, so its spectral radius is no more).
// Rows that are orthogonal whatever their directions, as grad length(x, z) and e_y, give 0
// there: length(length(x, z) - 1, y) keeps L = 1 on the axis of its hole.
double jacobian_bound(const E* const* arg, int k) {
    double a[3][3] = {};
    for (int j = 0; j < k; ++j)
        for (int l = 0; l < k; ++l) {
            Interval dot = point(0);
            double sq = 0;
            for (int c = 0; c < 3; ++c) {
                dot = dot + arg[j]->gradient[c] * arg[l]->gradient[c];
                sq = uadd(sq, umul(mag(arg[j]->gradient[c]), mag(arg[j]->gradient[c])));
            }
            a[j][l] = j == l ? std::min(sq, umul(arg[j]->lipschitz, arg[j]->lipschitz)) : mag(dot);
        }
    double trace = 0; // ||J||_2^2 <= the sum of the rows' square norms, too
    for (int j = 0; j < k; ++j) trace = uadd(trace, a[j][j]);
    return usqrt(std::min(perron_bound(a, k), trace));
}

// A lower bound of a / sqrt(a^2 + r) over r in [r_lo, r_hi] (r >= 0), at least -1.
double unit_down(double a, double r_lo, double r_hi) {
    if (a >= 0) {
        const double den = usqrt(uadd(umul(a, a), r_hi));
        return den > 0 ? down(a / den) : 0.0;
    }
    const double den = down(std::sqrt(std::max(0.0, down(down(a * a) + r_lo))));
    return den > 0 ? std::max(-1.0, down(a / den)) : -1.0;
}

E length(const E* const* arg, int k) {
    Interval sq[3], s = point(0);
    bool origin = true;
    for (int j = 0; j < k; ++j) {
        sq[j] = sqr(arg[j]->value);
        s = s + sq[j];
        origin = origin && contains(arg[j]->value, 0);
    }
    E r{sqrt(s), {}, jacobian_bound(arg, k)};
    Interval u[3];
    for (int j = 0; j < k; ++j) {
        Interval rest = point(0);
        for (int l = 0; l < k; ++l)
            if (l != j) rest = rest + sq[l];
        const Interval a = arg[j]->value;
        u[j] = origin ? Interval{-1, 1}
                      : Interval{unit_down(a.lo, rest.lo, rest.hi),
                                 std::min(1.0, -unit_down(-a.hi, rest.lo, rest.hi))};
    }
    for (int c = 0; c < 3; ++c) {
        Interval g = point(0);
        double col = 0;
        for (int j = 0; j < k; ++j) {
            g = g + u[j] * arg[j]->gradient[c];
            col = uadd(col, umul(mag(arg[j]->gradient[c]), mag(arg[j]->gradient[c])));
        }
        r.gradient[c] = clip(g, usqrt(col));
    }
    return r;
}

E noise(const E* const* arg) {
    // The evaluator gives NaN where an argument reaches 2^31 (expr_code.h): no bound there.
    for (int j = 0; j < 3; ++j)
        if (!(arg[j]->value.lo > -2147483648.0 && arg[j]->value.hi < 2147483648.0))
            return unbounded(Trouble::Jump);
    E r{{-kNoiseValueBound, kNoiseValueBound}, {}, umul(kNoiseLipschitz, jacobian_bound(arg, 3))};
    for (int c = 0; c < 3; ++c) {
        double col = 0;
        for (int j = 0; j < 3; ++j)
            col = uadd(col, umul(mag(arg[j]->gradient[c]), mag(arg[j]->gradient[c])));
        const double h = umul(kNoiseLipschitz, usqrt(col));
        r.gradient[c] = {-h, h};
    }
    return r;
}

E atan2_rule(const E& y, const E& x) {
    if (contains(y.value, 0) && x.value.lo <= 0)
        return unbounded(x.value.hi < 0 ? Trouble::Jump : Trouble::None); // cut, or origin
    const Interval r2 = sqr(x.value) + sqr(y.value);
    E r{atan2(y.value, x.value), {}, 0};
    const double by_parts =
        udiv(uadd(umul(mag(x.value), y.lipschitz), umul(mag(y.value), x.lipschitz)), r2.lo);
    const double by_radius =
        udiv(usqrt(uadd(umul(x.lipschitz, x.lipschitz), umul(y.lipschitz, y.lipschitz))),
             down(std::sqrt(r2.lo)));
    r.lipschitz = std::min(by_parts, by_radius);
    for (int i = 0; i < 3; ++i)
        r.gradient[i] = (x.value * y.gradient[i] - y.value * x.gradient[i]) / r2;
    return r;
}

bool is_constant(const E& a) {
    return a.value.lo == a.value.hi && a.lipschitz == 0;
}

E pow_rule(const E& a, const E& b) {
    if (is_constant(b)) {
        const double p = b.value.lo;
        if (p == 0) return constant(point(1));
        if (p == std::round(p) && std::fabs(p) <= 64) {
            const int n = int(p);
            return chain(a, pow_integer(a.value, n), point(p) * pow_integer(a.value, n - 1));
        }
        if (a.value.lo > 0)
            return chain(a, pow_positive(a.value, p), point(p) * pow_positive(a.value, p - 1));
        if (a.value.lo == 0 && p > 1) { // x^p and p x^(p-1) rise from 0
            if (a.value.hi == 0) return constant(point(0));
            const Interval x = point(a.value.hi);
            return chain(a, {0, pow_positive(x, p).hi},
                         point(p) * Interval{0, pow_positive(x, p - 1).hi});
        }
        return unbounded(); // 0^p with p < 1 (derivative), or a negative base: NaN
    }
    if (!(a.value.lo > 0)) return unbounded();
    const E lg = chain(a, log(a.value), point(1) / a.value);
    const E t = mul(b, lg);
    const Interval v = exp(t.value);
    return chain(t, v, v);
}

E log_rule(const E& a) {
    const double m = std::numeric_limits<float>::min();
    if (a.value.hi < m) return constant({libm_down(std::log(m)), libm_up(std::log(m))});
    if (a.value.lo <= m) return unbounded(); // derivative up to 1 / FLT_MIN: useless
    return chain(a, log(a.value), point(1) / a.value);
}

E sqrt_rule(const E& a) {
    if (a.value.hi <= 0) return constant(point(0));
    const Interval v = sqrt(a.value);
    const Interval d = a.value.lo > 0 ? point(0.5) / v : Interval{0, kInf};
    return chain(a, v, d);
}

// asin, or acos (sign -1): the argument clamped to [-1, 1].
E arcsin_rule(const E& a, bool is_acos) {
    const Interval v = is_acos ? acos(a.value) : asin(a.value);
    if (a.value.hi < -1 || a.value.lo > 1) return constant(v);
    if (a.value.lo <= -1 || a.value.hi >= 1) return unbounded(); // derivative infinite at +-1
    const Interval d = point(1) / sqrt(point(1) - sqr(a.value));
    return chain(a, v, is_acos ? -d : d);
}

E smoothstep_rule(const E& e0, const E& e1, const E& x) {
    const E span = sub(e1, e0);
    if (contains(span.value, 0)) return unbounded();
    const E t = emin(emax(div(sub(x, e0), span), constant(point(0))), constant(point(1)));
    const auto h = [](double s) { return sqr(point(s)) * (point(3) - point(2) * point(s)); };
    const auto dh = [](double s) { return point(6) * point(s) * (point(1) - point(s)); };
    const double lo = std::max(t.value.lo, 0.0), hi = std::min(t.value.hi, 1.0);
    const Interval d{std::min(dh(lo).lo, dh(hi).lo),
                     contains({lo, hi}, 0.5) ? 1.5 : std::max(dh(lo).hi, dh(hi).hi)};
    return chain(t, {h(lo).lo, h(hi).hi}, d);
}

// floor(a) where no integer lies in a's interval (else a jump).
E floor_rule(const E& a) {
    const double k = std::floor(a.value.lo);
    if (!finite(a.value) || std::floor(a.value.hi) != k) return unbounded(Trouble::Jump);
    return constant(point(k));
}

E mod_rule(const E& a, const E& b) {
    if (contains(b.value, 0)) return unbounded();
    const Interval q = a.value / b.value;
    const double k = std::floor(q.lo);
    if (!finite(q) || std::floor(q.hi) != k) return unbounded(Trouble::Jump);
    return sub(a, mul(b, constant(point(k))));
}

E sign_rule(const E& a) {
    if (a.value.lo > 0) return constant(point(1));
    if (a.value.hi < 0) return constant(point(-1));
    if (a.value.lo == 0 && a.value.hi == 0) return constant(point(0));
    return unbounded(Trouble::Jump);
}

E step_rule(const E& edge, const E& x) {
    if (x.value.hi < edge.value.lo) return constant(point(0));
    if (x.value.lo >= edge.value.hi) return constant(point(1));
    return unbounded(Trouble::Jump);
}

E call(const scene::ExprNode& n, const E* const* a) {
    switch (n.function) {
    case Function::Sqrt:
        return sqrt_rule(*a[0]);
    case Function::Abs:
        return eabs(*a[0]);
    case Function::Min:
        return emin(*a[0], *a[1]);
    case Function::Max:
        return emax(*a[0], *a[1]);
    case Function::Clamp:
        return emin(emax(*a[0], *a[1]), *a[2]);
    case Function::Mix:
        return add(*a[0], mul(sub(*a[1], *a[0]), *a[2]));
    case Function::Sin:
        return chain(*a[0], sin(a[0]->value), cos(a[0]->value));
    case Function::Cos:
        return chain(*a[0], cos(a[0]->value), -sin(a[0]->value));
    case Function::Tan: {
        if (tan_has_pole(a[0]->value)) return unbounded();
        const Interval v = tan(a[0]->value);
        return chain(*a[0], v, point(1) + sqr(v));
    }
    case Function::Asin:
        return arcsin_rule(*a[0], false);
    case Function::Acos:
        return arcsin_rule(*a[0], true);
    case Function::Atan:
        return chain(*a[0], atan(a[0]->value), point(1) / (point(1) + sqr(a[0]->value)));
    case Function::Atan2:
        return atan2_rule(*a[0], *a[1]);
    case Function::Exp: {
        const Interval v = exp(a[0]->value);
        return chain(*a[0], v, v);
    }
    case Function::Log:
        return log_rule(*a[0]);
    case Function::Pow:
        return pow_rule(*a[0], *a[1]);
    case Function::Floor:
        return floor_rule(*a[0]);
    case Function::Fract: {
        const E k = floor_rule(*a[0]);
        return k.bounded() ? sub(*a[0], k) : k;
    }
    case Function::Mod:
        return mod_rule(*a[0], *a[1]);
    case Function::Sign:
        return sign_rule(*a[0]);
    case Function::Step:
        return step_rule(*a[0], *a[1]);
    case Function::Smoothstep:
        return smoothstep_rule(*a[0], *a[1], *a[2]);
    case Function::Length:
        return length(a, n.arity);
    case Function::Noise:
        return noise(a);
    }
    return unbounded();
}

} // namespace

bool Enclosure::bounded() const {
    bool ok = finite(value) && std::isfinite(lipschitz);
    for (Interval g : gradient) ok = ok && finite(g);
    return ok;
}

ExprEncloser::ExprEncloser(const scene::Expression& e) : expr_(e), node_(e.nodes.size()) {}

const Enclosure& ExprEncloser::enclose(const Box& box) {
    for (std::size_t i = 0; i < expr_.nodes.size(); ++i) {
        const scene::ExprNode& n = expr_.nodes[i];
        const E* a[scene::kMaxArgs] = {};
        for (int j = 0; j < n.arity; ++j) a[j] = &node_[n.args[j]];
        E r;
        switch (n.kind) {
        case ExprKind::Number:
            r = constant(point(n.number));
            break;
        case ExprKind::X:
        case ExprKind::Y:
        case ExprKind::Z: {
            const int c = int(n.kind) - int(ExprKind::X);
            r = {box.axis[c], {}, 1};
            r.gradient[c] = point(1);
            break;
        }
        case ExprKind::Negate:
            r = neg(*a[0]);
            break;
        case ExprKind::Add:
            r = add(*a[0], *a[1]);
            break;
        case ExprKind::Subtract:
            r = sub(*a[0], *a[1]);
            break;
        case ExprKind::Multiply:
            r = mul(*a[0], *a[1]);
            break;
        case ExprKind::Divide:
            r = div(*a[0], *a[1]);
            break;
        case ExprKind::Power:
            r = pow_rule(*a[0], *a[1]);
            break;
        case ExprKind::Call:
            r = call(n, a);
            break;
        }
        if (r.bounded()) {
            r.lipschitz = std::min(r.lipschitz, gradient_norm(r));
            r.culprit = -1;
            r.trouble = Trouble::None;
        } else {
            // The first operand that had no bound is to blame, else this node.
            r.culprit = int(i);
            if (r.trouble == Trouble::None) r.trouble = Trouble::Unbounded;
            for (int j = 0; j < n.arity; ++j)
                if (a[j]->culprit >= 0) {
                    r.culprit = a[j]->culprit;
                    r.trouble = a[j]->trouble;
                    break;
                }
        }
        node_[i] = r;
    }
    return node_.back();
}

} // namespace marcher
