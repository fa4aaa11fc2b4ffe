// Tests of marcher/expr_lipschitz.h against independent truth: each example surface of
// scenes/README.md is written here a second time as a double-precision C++ function, its
// largest gradient norm over the ball is found by dense random sampling (central
// differences) and a local search from the best samples, and the certified bound must lie
// at or above that maximum and, where the method is tight, within the tolerance of it.
// Refusals are checked for their culprit, column and message.
#include "marcher/expr_lipschitz.h"

#include "marcher/expr_enclosure.h"
#include "marcher/noise.h"
#include "scenes/expression_parser.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>

using marcher::certify_lipschitz;
using marcher::LipschitzCertificate;
using V = std::array<double, 3>;
using Fn = std::function<double(V)>;

namespace {

double len(double a, double b, double c = 0) {
    return std::sqrt(a * a + b * b + c * c);
}

double grad_norm(const Fn& f, V p) {
    constexpr double h = 1e-6;
    double s = 0;
    for (int i = 0; i < 3; ++i) {
        V a = p, b = p;
        a[i] += h;
        b[i] -= h;
        const double d = (f(a) - f(b)) / (2 * h);
        s += d * d;
    }
    return std::sqrt(s);
}

// The largest sampled |grad f| in the ball: random points, then a shrinking random search
// around the best of them.
double sampled_max(const Fn& f, double radius, int samples = 200000) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-radius, radius);
    std::vector<std::pair<double, V>> best;
    for (int i = 0; i < samples; ++i) {
        V p{u(rng), u(rng), u(rng)};
        if (len(p[0], p[1], p[2]) > radius) continue;
        best.push_back({grad_norm(f, p), p});
    }
    std::partial_sort(best.begin(), best.begin() + 20, best.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    double top = best[0].first;
    std::normal_distribution<double> n(0, 1);
    for (int k = 0; k < 20; ++k) {
        auto [g, p] = best[k];
        for (double step = 0.01 * radius; step > 1e-5 * radius; step *= 0.7)
            for (int t = 0; t < 30; ++t) {
                V q{p[0] + step * n(rng), p[1] + step * n(rng), p[2] + step * n(rng)};
                if (len(q[0], q[1], q[2]) > radius) continue;
                const double gq = grad_norm(f, q);
                if (gq > g) {
                    g = gq;
                    p = q;
                }
            }
        top = std::max(top, g);
    }
    return top;
}

LipschitzCertificate check_bound(const char* text, const Fn& f, double radius, double slack,
                                 const marcher::LipschitzOptions& options = {}) {
    const LipschitzCertificate c =
        certify_lipschitz(scene::parse_expression(text), float(radius), options);
    const double truth = sampled_max(f, radius);
    CAPTURE(text, marcher::describe(c), c.bound, c.sampled, c.boxes, truth);
    REQUIRE_FALSE(c.refusal);
    CHECK(c.bound >= truth * (1 - 1e-6)); // sound (the sampled truth has difference error)
    CHECK(c.sampled <= truth * (1 + 1e-6));
    CHECK(c.bound <= truth * slack);
    WARN(text << ": certified " << c.bound << ", sampled by the certifier " << c.sampled
              << ", sampled here " << truth << ", " << c.boxes << " boxes");
    return c;
}

} // namespace

TEST_CASE("the README's surfaces certify within the tolerance of their sampled maxima",
          "[expr_lipschitz]") {
    SECTION("sphere, L = 1") {
        const auto c = check_bound(
            "length(x, y, z) - 1", [](V p) { return len(p[0], p[1], p[2]) - 1; }, 1.1, 1.05);
        CHECK(c.converged);
    }
    SECTION("torus, L = 1") {
        check_bound(
            "length(length(x, z) - 1, y) - 0.25",
            [](V p) { return len(len(p[0], p[2]) - 1, p[1]) - 0.25; }, 1.3, 1.05);
    }
    SECTION("capsule, L = 1") {
        check_bound(
            "length(x, y - clamp(y, -0.5, 0.5), z) - 0.3",
            [](V p) { return len(p[0], p[1] - std::clamp(p[1], -0.5, 0.5), p[2]) - 0.3; }, 0.9,
            1.05);
    }
    SECTION("displaced sphere, with length for sqrt") {
        check_bound(
            "length(x, y, z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)",
            [](V p) {
                return len(p[0], p[1], p[2]) - 1 +
                       0.05 * std::sin(12 * p[0]) * std::sin(12 * p[1]) * std::sin(12 * p[2]);
            },
            1.1, 1.05);
    }
    SECTION("gyroid shell") {
        check_bound(
            "max(abs(sin(6*x)*cos(6*y) + sin(6*y)*cos(6*z) + sin(6*z)*cos(6*x))/12 "
            "- 0.02, length(x, y, z) - 1)",
            [](V p) {
                const double x = 6 * p[0], y = 6 * p[1], z = 6 * p[2];
                const double g = std::sin(x) * std::cos(y) + std::sin(y) * std::cos(z) +
                                 std::sin(z) * std::cos(x);
                return std::max(std::fabs(g) / 12 - 0.02, len(p[0], p[1], p[2]) - 1);
            },
            1.1, 1.05);
    }
}

TEST_CASE("the rounded box certifies soundly, but twice its slope (a kink the intervals "
          "cannot see through)",
          "[expr_lipschitz]") {
    const auto q = [](double v, double h) { return std::fabs(v) - h; };
    check_bound("length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
                "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0) - 0.1",
                [&](V p) {
                    const double a = q(p[0], 0.4), b = q(p[1], 0.3), c = q(p[2], 0.2);
                    return len(std::max(a, 0.0), std::max(b, 0.0), std::max(c, 0.0)) +
                           std::min(std::max(a, std::max(b, c)), 0.0) - 0.1;
                },
                0.8, 2.05, {0.05, 5000});
}

TEST_CASE("a noise displacement certifies at most 1 + a f K, K = kPerlinLipschitz",
          "[expr_lipschitz]") {
    const marcher::PerlinTable t = marcher::make_perlin_table(0);
    const double a = 0.1, f = 4;
    const Fn fn = [&](V p) {
        const glm::vec3 s(float(f * p[0]), float(f * p[1]), float(f * p[2]));
        return len(p[0], p[1], p[2]) - 1 + a * double(marcher::perlin(t, s));
    };
    const LipschitzCertificate c = certify_lipschitz(
        scene::parse_expression("length(x, y, z) - 1 + 0.1*noise(4*x, 4*y, 4*z)"), 1.2f);
    // Float noise differenced at h = 1e-6 is rounding noise: difference this one coarser.
    const Fn coarse = [&](V p) { return fn(p); };
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    double truth = 0;
    for (int i = 0; i < 100000; ++i) {
        const V p{u(rng), u(rng), u(rng)};
        if (len(p[0], p[1], p[2]) > 1.2) continue;
        constexpr double h = 1e-3;
        double s = 0;
        for (int k = 0; k < 3; ++k) {
            V x = p, y = p;
            x[k] += h;
            y[k] -= h;
            s += std::pow((coarse(x) - coarse(y)) / (2 * h), 2);
        }
        truth = std::max(truth, std::sqrt(s));
    }
    const double formula = 1 + a * f * marcher::kPerlinLipschitz;
    CAPTURE(marcher::describe(c), c.bound, truth, formula);
    REQUIRE_FALSE(c.refusal);
    CHECK(c.bound >= truth);
    CHECK(c.bound <= formula * (1 + 1e-5));
    CHECK(c.bound >= formula * (1 - 1e-5)); // the noise's constant is all it knows
    WARN("noise displacement: certified " << c.bound << ", sampled " << truth << ", 1 + a f K = "
                                          << formula << ", " << c.boxes << " boxes");
}

TEST_CASE("refusals name the culprit, its column and why", "[expr_lipschitz]") {
    const auto refused = [](const char* text, float radius, int column, const char* says,
                            const marcher::LipschitzOptions& o = {}) {
        const LipschitzCertificate c = certify_lipschitz(scene::parse_expression(text), radius, o);
        CAPTURE(text, marcher::describe(c));
        REQUIRE(c.refusal);
        CHECK(c.refusal->column == column);
        CHECK_THAT(c.refusal->message, Catch::Matchers::Contains(says));
        CHECK_THAT(c.refusal->message,
                   Catch::Matchers::StartsWith("column " + std::to_string(column) + ": "));
        CHECK(std::isinf(c.bound));
    };
    SECTION("floor across a jump") {
        refused("length(x, y, z) - 1 + 0.1*floor(4*x)", 1.1f, 27, "'floor' jumps");
    }
    SECTION("1 / x over a ball holding 0") {
        refused("1/x", 1, 2, "the divisor reaches 0");
    }
    SECTION("sqrt of the squares at the origin, with the suggestion") {
        refused("sqrt(x*x + y*y + z*z) - 1", 1.1f, 1, "write length(x, y, z)");
    }
    SECTION("the budget spent before a finite bound came out") {
        refused("1/(2 - x - y - z)", 1, 2, "no finite bound after 3 boxes", {0.05, 4});
        // With the default budget the same function certifies: |grad| = sqrt 3 / (2 - s)^2
        // at most, s = x + y + z <= sqrt 3 on the ball.
        const LipschitzCertificate c =
            certify_lipschitz(scene::parse_expression("1/(2 - x - y - z)"), 1);
        const double truth = std::sqrt(3.0) / std::pow(2 - std::sqrt(3.0), 2);
        CAPTURE(marcher::describe(c), truth);
        REQUIRE_FALSE(c.refusal);
        CHECK(c.bound >= truth);
        CHECK(c.sampled <= truth);
    }
}

TEST_CASE("describe says what was found", "[expr_lipschitz]") {
    const LipschitzCertificate c =
        certify_lipschitz(scene::parse_expression("length(x, y, z) - 1"), 1);
    CHECK_THAT(marcher::describe(c), Catch::Matchers::StartsWith("certified |grad f| <= 1"));
}
