// Tests of marcher/expr_enclosure.h (and the interval arithmetic under it, marcher/interval.h)
// against independent truth: every operator and function, written here in double from its
// documented meaning, is sampled at random points inside random boxes; the enclosure of the
// one-call expression over the box must contain every sampled value, and its gradient every
// central difference (taken h inside the box, so the difference quotient of a Lipschitz
// function lies in the hull of its gradients over the box).
#include "marcher/expr_enclosure.h"

#include "marcher/noise.h"
#include "scenes/expression_parser.h"

#include <catch2/catch.hpp>

#include <array>
#include <cfloat>
#include <cmath>
#include <functional>
#include <random>

using marcher::Box;
using marcher::ExprEncloser;
using marcher::Interval;

namespace {

using Fn = std::function<double(double, double, double)>;

struct Case {
    const char* text;
    Fn f;
};

double glsl_smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

const std::vector<Case>& cases() {
    static const std::vector<Case> c = {
        {"-x", [](double x, double, double) { return -x; }},
        {"x + y", [](double x, double y, double) { return x + y; }},
        {"x - y", [](double x, double y, double) { return x - y; }},
        {"x * y", [](double x, double y, double) { return x * y; }},
        {"x / y", [](double x, double y, double) { return x / y; }},
        {"x ^ 3", [](double x, double, double) { return x * x * x; }},
        {"x ^ -2", [](double x, double, double) { return 1 / (x * x); }},
        {"pow(x, 2.5)", [](double x, double, double) { return std::pow(x, 2.5); }},
        {"pow(x, 0.5)", [](double x, double, double) { return std::pow(x, 0.5); }},
        {"pow(x, y)", [](double x, double y, double) { return std::pow(x, y); }},
        {"sqrt(x)", [](double x, double, double) { return std::sqrt(std::max(x, 0.0)); }},
        {"abs(x)", [](double x, double, double) { return std::fabs(x); }},
        {"min(x, y)", [](double x, double y, double) { return std::min(x, y); }},
        {"max(x, y)", [](double x, double y, double) { return std::max(x, y); }},
        {"clamp(x, y, z)",
         [](double x, double y, double z) { return std::min(std::max(x, y), z); }},
        {"mix(x, y, z)", [](double x, double y, double z) { return x + (y - x) * z; }},
        {"sin(3*x)", [](double x, double, double) { return std::sin(3 * x); }},
        {"cos(3*x)", [](double x, double, double) { return std::cos(3 * x); }},
        {"tan(x)", [](double x, double, double) { return std::tan(x); }},
        {"asin(x)", [](double x, double, double) { return std::asin(std::clamp(x, -1.0, 1.0)); }},
        {"acos(x)", [](double x, double, double) { return std::acos(std::clamp(x, -1.0, 1.0)); }},
        {"atan(x)", [](double x, double, double) { return std::atan(x); }},
        {"atan2(y, x)", [](double x, double y, double) { return std::atan2(y, x); }},
        {"exp(x)", [](double x, double, double) { return std::exp(x); }},
        {"log(x)", [](double x, double, double) { return std::log(std::max(x, double(FLT_MIN))); }},
        {"floor(x)", [](double x, double, double) { return std::floor(x); }},
        {"fract(x)", [](double x, double, double) { return x - std::floor(x); }},
        {"mod(x, y)", [](double x, double y, double) { return x - y * std::floor(x / y); }},
        {"sign(x)", [](double x, double, double) { return double((x > 0) - (x < 0)); }},
        {"step(y, x)", [](double x, double y, double) { return x < y ? 0.0 : 1.0; }},
        {"smoothstep(y, z, x)",
         [](double x, double y, double z) { return glsl_smoothstep(y, z, x); }},
        {"length(x, y)", [](double x, double y, double) { return std::hypot(x, y); }},
        {"length(x, y, z)",
         [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }},
        {"length(x*y, y - 1, z)",
         [](double x, double y, double z) {
             return std::sqrt(x * x * y * y + (y - 1) * (y - 1) + z * z);
         }},
    };
    return c;
}

bool within(Interval a, double v, double slack) {
    return a.lo - slack * (1 + std::fabs(v)) <= v && v <= a.hi + slack * (1 + std::fabs(v));
}

} // namespace

TEST_CASE("every function's enclosure holds its values and its difference quotients",
          "[expr_enclosure]") {
    std::mt19937 rng(16);
    std::uniform_real_distribution<double> u(0, 1);
    for (const Case& c : cases()) {
        const scene::Expression e = scene::parse_expression(c.text);
        ExprEncloser enc(e);
        int bounded = 0;
        for (int trial = 0; trial < 400; ++trial) {
            Box b;
            for (Interval& a : b.axis) {
                const double centre = -3 + 6 * u(rng), half = std::pow(10.0, -4 + 4.3 * u(rng));
                a = {centre - half, centre + half};
            }
            const marcher::Enclosure en = enc.enclose(b);
            if (!en.bounded()) continue;
            ++bounded;
            for (int s = 0; s < 20; ++s) {
                constexpr double h = 1e-6;
                std::array<double, 3> p;
                for (int i = 0; i < 3; ++i) {
                    const Interval a = b.axis[i];
                    const double inner = std::max(0.0, a.hi - a.lo - 2 * h);
                    p[i] = a.lo + std::min(h, 0.5 * (a.hi - a.lo)) + inner * u(rng);
                }
                const double v = c.f(p[0], p[1], p[2]);
                CAPTURE(c.text, b.axis[0].lo, b.axis[0].hi, b.axis[1].lo, b.axis[1].hi,
                        b.axis[2].lo, b.axis[2].hi, p[0], p[1], p[2], v, en.value.lo, en.value.hi);
                REQUIRE(within(en.value, v, 1e-14));
                for (int i = 0; i < 3; ++i) {
                    if (b.axis[i].hi - b.axis[i].lo < 2 * h) continue;
                    std::array<double, 3> q = p, r = p;
                    q[i] += h;
                    r[i] -= h;
                    const double d = (c.f(q[0], q[1], q[2]) - c.f(r[0], r[1], r[2])) / (2 * h);
                    CAPTURE(i, d, en.gradient[i].lo, en.gradient[i].hi);
                    REQUIRE(within(en.gradient[i], d, 1e-5));
                }
            }
        }
        CAPTURE(c.text);
        CHECK(bounded > 40); // not vacuous
    }
}

TEST_CASE("point enclosures are tight: length(x, y, z) has gradient p / |p|", "[expr_enclosure]") {
    const scene::Expression e = scene::parse_expression("length(x, y, z)");
    ExprEncloser enc(e);
    const marcher::Enclosure& en = enc.enclose(Box{{Interval{0.3, 0.3}, {-0.4, -0.4}, {1.2, 1.2}}});
    const double n = std::sqrt(0.09 + 0.16 + 1.44);
    CHECK_THAT(en.gradient[0].lo, Catch::Matchers::WithinRel(0.3 / n, 1e-12));
    CHECK_THAT(en.gradient[1].hi, Catch::Matchers::WithinRel(-0.4 / n, 1e-12));
    CHECK(en.gradient[2].hi - en.gradient[2].lo < 1e-12);
    CHECK(en.lipschitz <= 1 + 1e-12);
}

TEST_CASE("length keeps L = 1 on a box around the origin; sqrt of the squares has none",
          "[expr_enclosure]") {
    const Box b{{Interval{-0.1, 0.2}, {-0.1, 0.1}, {-0.3, 0.05}}};
    const scene::Expression good = scene::parse_expression("length(x, y, z) - 1");
    ExprEncloser g(good);
    CHECK(g.enclose(b).lipschitz <= 1 + 1e-12);
    const scene::Expression bad = scene::parse_expression("sqrt(x*x + y*y + z*z) - 1");
    ExprEncloser s(bad);
    const marcher::Enclosure en = s.enclose(b);
    CHECK_FALSE(en.bounded());
    CHECK(bad.nodes[en.culprit].function == scene::Function::Sqrt);
    CHECK(en.trouble == marcher::Trouble::Unbounded);
}

TEST_CASE("jumps are named: floor across an integer, step across its edge", "[expr_enclosure]") {
    const Box b{{Interval{-0.5, 0.5}, {0.1, 0.2}, {0, 0}}};
    for (const char* text : {"1 + floor(x)", "2*step(0, x)", "sign(x) + y", "fract(x)*y"}) {
        const scene::Expression e = scene::parse_expression(text);
        ExprEncloser enc(e);
        const marcher::Enclosure en = enc.enclose(b);
        CAPTURE(text);
        CHECK_FALSE(en.bounded());
        CHECK(en.trouble == marcher::Trouble::Jump);
        CHECK(e.nodes[en.culprit].kind == scene::ExprKind::Call);
    }
    // Away from the jump the same functions are constant: slope 0.
    const scene::Expression e = scene::parse_expression("floor(x) + step(0, x)");
    ExprEncloser enc(e);
    const marcher::Enclosure en = enc.enclose(Box{{Interval{0.25, 0.75}, {0, 1}, {0, 1}}});
    CHECK(en.bounded());
    CHECK(en.lipschitz == 0);
}

TEST_CASE("noise's value bound 1.5 holds on sampled points of the default table",
          "[expr_enclosure]") {
    const marcher::PerlinTable t = marcher::make_perlin_table(0);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-20, 20);
    float worst = 0;
    for (int i = 0; i < 200000; ++i)
        worst = std::max(worst, std::fabs(marcher::perlin(t, glm::vec3(u(rng), u(rng), u(rng)))));
    CAPTURE(worst);
    CHECK(worst <= marcher::kNoiseValueBound);
    CHECK(marcher::kNoiseLipschitz >= 3.76);
}
