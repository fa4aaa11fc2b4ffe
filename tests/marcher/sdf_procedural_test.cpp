// marcher/sdf_procedural.h: displaced spheres and the Mandelbulb estimator.
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "marcher/sdf_procedural.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using Catch::Matchers::WithinAbs;

namespace {

// Largest |f(a) - f(b)| / |a - b| over random close pairs in a box.
template <class F>
double sampled_lipschitz(F f, float half, int pairs, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-half, half), step(-1e-2f, 1e-2f);
    double worst = 0.0;
    for (int i = 0; i < pairs; ++i) {
        const glm::vec3 a(u(rng), u(rng), u(rng));
        const glm::vec3 b = a + glm::vec3(step(rng), step(rng), step(rng));
        const double d = glm::length(glm::dvec3(a) - glm::dvec3(b));
        if (d < 1e-4) continue;
        worst = std::max(worst, std::abs(double(f(a)) - double(f(b))) / d);
    }
    return worst;
}

} // namespace

TEST_CASE("displaced spheres stay within their documented Lipschitz bounds", "[procedural]") {
    for (const auto& [c, f] :
         {std::pair{0.12f, 10.0f}, std::pair{0.3f, 3.0f}, std::pair{-0.2f, 6.0f}}) {
        const float bound = marcher::perturbed_sphere_lipschitz(c, f);
        const double seen = sampled_lipschitz(
            // by value: clang 14 cannot capture structured bindings
            [c = c, f = f](glm::vec3 p) { return marcher::sdPerturbedSphere(p, 1.0f, c, f, 0.3f); },
            1.5f, 100000, 1);
        CAPTURE(c, f, bound, seen);
        CHECK(seen <= bound * (1.0 + 1e-3) + 1e-3);
        CHECK(seen > 0.5 * bound); // the bound is not absurdly loose
    }
    const marcher::PerlinTable table = marcher::make_perlin_table(0);
    for (const auto& [a, f, oct] : {std::tuple{0.15f, 3.0f, 4}, std::tuple{0.3f, 5.0f, 1}}) {
        const float bound = marcher::perlin_sphere_lipschitz(a, f, oct);
        const double seen = sampled_lipschitz(
            [&table, a = a, f = f, oct = oct](glm::vec3 p) {
                return marcher::sdPerlinSphere(table, p, 1.0f, a, f, oct);
            },
            1.5f, 100000, 2);
        CAPTURE(a, f, oct, bound, seen);
        CHECK(seen <= bound * (1.0 + 1e-3) + 1e-3);
    }
}

TEST_CASE("scaled by 1/L, a displaced sphere leaf is 1-Lipschitz in the compiled program",
          "[procedural]") {
    const auto prog =
        test::compile_surfaces(R"([{"type": "perturbed_sphere", "radius": 1, "amplitude": 0.2,
        "frequency": 8, "material": "white", "transform": {"scale": 1.5}}])");
    const double seen = sampled_lipschitz(
        [&](glm::vec3 p) { return marcher::evaluate(*prog, p).d; }, 2.0f, 100000, 3);
    CHECK(seen <= 1.0 + 2e-3);
}

TEST_CASE("halving the step leaves the hit mask of displaced spheres unchanged", "[procedural]") {
    // If 1/L were too small a correction, full steps would tunnel through bumps that half
    // steps catch. Rendered at pixel centres, colour only matters through the mask AOV.
    const std::string surfaces = R"([
      {"type": "perturbed_sphere", "radius": 0.8, "amplitude": 0.15, "frequency": 12, "material": "white",
       "transform": {"translate": [-0.9, 0, -3]}},
      {"type": "perlin_sphere", "radius": 0.8, "amplitude": 0.2, "frequency": 4, "octaves": 3, "material": "white",
       "transform": {"translate": [0.9, 0, -3]}}])";
    const auto full = test::compile_surfaces(surfaces, 96, 48);
    auto halved = test::compile_surfaces(surfaces, 96, 48);
    for (int i = 0; i < halved->count; ++i) halved->code[i].inv_lipschitz *= 0.5f;
    std::vector<float> rgb_a(3 * 96 * 48), rgb_b(3 * 96 * 48), mask_a(96 * 48), mask_b(96 * 48);
    image::View a{96, 48, rgb_a.data()}, b{96, 48, rgb_b.data()};
    a.mask = mask_a.data(), b.mask = mask_b.data();
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.max_steps = 4000; // half steps need about twice as many
    marcher::render_cpu(*full, mp, {96, 48}, a);
    marcher::render_cpu(*halved, mp, {96, 48}, b);
    int hits = 0, differ = 0;
    for (size_t i = 0; i < mask_a.size(); ++i)
        hits += mask_a[i] > 0.5f, differ += mask_a[i] != mask_b[i];
    CHECK(hits > 250);
    CHECK(differ == 0);
}

namespace {

// The Mandelbulb estimator on the +z axis, re-derived in double. With the code's convention
// theta = acos(z.z / r), phi = atan2(z.y, z.x), a point z = (0, 0, s) with s > 0 has theta = 0,
// so z^n = r^n (sin(n theta) cos(n phi), sin(n theta) sin(n phi), cos(n theta)) = (0, 0, s^n):
// for c = (0, 0, c) with c > 0 the orbit stays on the positive z axis and the map is the real
// s <- s^n + c, with dr <- n s^(n-1) dr + 1 from dr = 1 and s_0 = c. The loop is the
// documented one: stop once s > bailout or after `iterations` steps; DE = 0.5 ln(s) s / dr.
double axis_estimate(double c, double n, int iterations, double bailout) {
    double s = c, dr = 1.0;
    for (int i = 0; i < iterations && s <= bailout; ++i) {
        dr = n * std::pow(s, n - 1.0) * dr + 1.0;
        s = std::pow(s, n) + c;
    }
    return 0.5 * std::log(s) * s / dr;
}

} // namespace

TEST_CASE("the Mandelbulb: the outer ball's distance, and the estimator on the z axis",
          "[procedural]") {
    // Outside the ball of radius r_set + 1/2 the code returns the distance to the ball that
    // holds the set, r_set = 2^(1/(n-1)): for |c| > r_set, |c|^n - |c| > |c| (as |c|^(n-1) > 2),
    // so the orbit grows without bound. For n = 8 that is |p| - 2^(1/7).
    const double r_set = std::pow(2.0, 1.0 / 7.0); // 1.1040895
    for (float r : {1.7f, 3.0f, 5.0f, 10.0f}) {
        for (const glm::vec3 dir :
             {glm::vec3(0.3f, 0.2f, 1.0f), glm::vec3(-1.0f, 0.5f, 0.1f), glm::vec3(0, 0, -1)}) {
            const glm::vec3 p = glm::normalize(dir) * r;
            const float d = marcher::sdMandelbulb(p, 8, 10, 2);
            CAPTURE(r, p.x, p.y, p.z, d);
            // 1e-5: |p| is r to a few float ulps (<= 4e-6 at r = 10)
            CHECK_THAT(d, WithinAbs(double(r) - r_set, 1e-5));
        }
    }
    // Power 4: r_set = 2^(1/3).
    CHECK_THAT(marcher::sdMandelbulb(glm::vec3(0, 4, 0), 4, 10, 2),
               WithinAbs(4.0 - std::cbrt(2.0), 1e-5));

    // Inside that ball, the estimator itself. On the +z axis the orbit is real (see
    // axis_estimate), so the estimate must match the double iteration. Tolerance: relative
    // 1e-5. The float code rounds s and dr by ~6e-8 per operation and, on the axis, computes
    // z^n as (s + 0i)^n = (0, 0, s^n) by squarings (mandelbulb_power); an error in s is carried
    // on by the factor n s^(n-1), the same factor that builds dr, so the relative error of
    // s / dr grows by a few float ulps per iteration (~1e-6 after 10; measured at most 4e-7),
    // and no final s is near 1, where ln(s) would turn an absolute error into a large relative
    // one. Changing the map, the derivative's recurrence, its start or the formula's 0.5 moves
    // these values by far more. c from 0.66 (an orbit lingering near the parabolic point of
    // s^8 + c, still below the bailout after 10 iterations: s = 0.83, a negative estimate) to
    // 1.58 (escape after one iteration), with 2 to 7 iterations between.
    int estimated = 0;
    double previous = -1.0;
    for (double c = 0.66; c < 1.6; c += 0.02) {
        const float z = float(c);
        const double want = axis_estimate(double(z), 8.0, 10, 2.0);
        const float got = marcher::sdMandelbulb(glm::vec3(0.0f, 0.0f, z), 8, 10, 2);
        CAPTURE(c, z, got, want);
        CHECK_THAT(got, Catch::Matchers::WithinRel(want, 1e-5));
        CHECK(want > previous); // farther out along the axis, a larger estimate (a sanity check
                                // of the reference)
        previous = want;
        ++estimated;
    }
    CHECK(estimated > 40);
    // The trigonometric form (a power that is not an integer) on the same axis.
    for (double c = 0.7; c < 1.6; c += 0.05) {
        const float z = float(c);
        const double want = axis_estimate(double(z), 7.5, 10, 2.0);
        CAPTURE(c, want);
        CHECK_THAT(marcher::sdMandelbulb(glm::vec3(0.0f, 0.0f, z), 7.5f, 10, 2),
                   Catch::Matchers::WithinRel(want, 1e-5));
    }
    // Exactly one escape step at c = 1.5: s = 1.5^8 + 1.5 = 27.12890625, dr = 8 * 1.5^7 + 1
    // = 137.6875, so DE = 0.5 ln(27.12890625) 27.12890625 / 137.6875.
    CHECK_THAT(
        marcher::sdMandelbulb(glm::vec3(0, 0, 1.5f), 8, 10, 2),
        Catch::Matchers::WithinRel(0.5 * std::log(27.12890625) * 27.12890625 / 137.6875, 1e-5));
    // Orbits that stay bounded (c below the parabolic point 8^(-1/7) - 8^(-8/7) = 0.650 of
    // s^8 + c) end below 1: a negative estimate, as documented.
    CHECK(marcher::sdMandelbulb(glm::vec3(0, 0, 0.5f), 8, 10, 2) < 0.0f);
    // The origin and points near it never escape: inside the set.
    CHECK(marcher::sdMandelbulb(glm::vec3(0.0f), 8, 10, 2) <= 0.0f);
    CHECK(marcher::sdMandelbulb(glm::vec3(0.1f, -0.05f, 0.08f), 8, 10, 2) <= 0.0f);
}

namespace {

// The paper's power of the point z, r^n (sin n theta cos n phi, sin n theta sin n phi,
// cos n theta) with theta = acos(z.z / r) and phi = atan2(z.y, z.x), in double, with the C
// library's trigonometry: the truth mandelbulb_power's de Moivre form is held to.
glm::dvec3 spherical_power(glm::dvec3 z, int n) {
    const double r = glm::length(z);
    const double theta = n * std::acos(z.z / r), phi = n * std::atan2(z.y, z.x);
    return std::pow(r, n) * glm::dvec3(std::sin(theta) * std::cos(phi),
                                       std::sin(theta) * std::sin(phi), std::cos(theta));
}

} // namespace

TEST_CASE("the Mandelbulb's algebraic z^n is the paper's spherical power", "[procedural]") {
    // Random points in [-1.3, 1.3]^3 (the bailout ball and beyond) for every integer power the
    // scene format allows. Error relative to |z|^n: measured at most 1.2e-6 for n = 8 and
    // 2.4e-6 for n = 16 (about log2 n squarings, each rounding by a few float ulps); the
    // trigonometric form it replaced, with noise_sin, reached 4.8e-5 and 1.2e-4 on the same
    // points. A swapped component, a lost sign or a wrong angle multiple is off by O(1).
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.3f, 1.3f);
    for (int n = 2; n <= 16; ++n) {
        double worst = 0.0;
        for (int i = 0; i < 20000; ++i) {
            const glm::vec3 z(u(rng), u(rng), u(rng));
            const glm::dvec3 want = spherical_power(glm::dvec3(z), n);
            const glm::dvec3 got(marcher::mandelbulb_power(z, n));
            worst =
                std::max(worst, glm::length(got - want) / std::pow(glm::length(glm::dvec3(z)), n));
        }
        CAPTURE(n, worst);
        CHECK(worst < 4e-6);
    }
    // On the z axis phi is taken as 0 (atan2's +-0 or +-pi alike: sin n theta is 0 there):
    // (0, 0, s)^n = (0, 0, s^n), for either sign of s.
    for (const int n : {2, 5, 8}) {
        const glm::vec3 up = marcher::mandelbulb_power(glm::vec3(0.0f, 0.0f, 0.75f), n);
        const glm::vec3 down = marcher::mandelbulb_power(glm::vec3(-0.0f, 0.0f, -0.75f), n);
        CAPTURE(n);
        CHECK(up == glm::vec3(0.0f, 0.0f, std::pow(0.75f, float(n))));
        CHECK(down.x == 0.0f);
        CHECK(down.y == 0.0f);
        CHECK(down.z == float(std::pow(-0.75, n)));
    }
    // In the xy plane (theta = pi / 2) the power is the complex one: (x + iy)^n times
    // sin(n pi / 2), with z = r^n cos(n pi / 2).
    const glm::vec3 w = marcher::mandelbulb_power(glm::vec3(0.6f, 0.8f, 0.0f), 3); // r = 1
    CHECK_THAT(w.x, WithinAbs(-std::cos(3 * std::atan2(0.8, 0.6)), 1e-6));
    CHECK_THAT(w.y, WithinAbs(-std::sin(3 * std::atan2(0.8, 0.6)), 1e-6));
    CHECK_THAT(w.z, WithinAbs(0.0, 1e-6));
    // The whole estimator after one iteration, for the algebraic power (8) and the
    // trigonometric one (7.5): 0.5 ln r1 r1 / dr1 with z1 = z^n + p and dr1 = n r^(n-1) + 1,
    // from the double spherical power, at points whose orbit leaves the unit ball (r1 > 1.5,
    // away from ln's zero). Tolerance 1e-4 relative: the trigonometric form's powers are off
    // by up to 5e-5 of r^n; a wrong angle or derivative is off by far more.
    for (const float power : {8.0f, 7.5f}) {
        int checked = 0;
        for (int i = 0; i < 4000; ++i) {
            const glm::vec3 p(u(rng), u(rng), u(rng));
            const double lp = glm::length(glm::dvec3(p));
            if (lp > std::pow(2.0, 1.0 / (power - 1.0)) + 0.5) continue; // the ball's distance
            const double r = lp;
            const double theta = power * std::acos(double(p.z) / r);
            const double phi = power * std::atan2(double(p.y), double(p.x));
            const glm::dvec3 z1 = std::pow(r, double(power)) *
                                      glm::dvec3(std::sin(theta) * std::cos(phi),
                                                 std::sin(theta) * std::sin(phi), std::cos(theta)) +
                                  glm::dvec3(p);
            const double r1 = glm::length(z1);
            if (r1 < 1.5) continue;
            const double dr1 = power * std::pow(r, power - 1.0) + 1.0;
            const double want = 0.5 * std::log(r1) * r1 / dr1;
            CAPTURE(power, p.x, p.y, p.z, want);
            CHECK_THAT(marcher::sdMandelbulb(p, power, 1, 2.0f),
                       Catch::Matchers::WithinRel(want, 1e-4));
            ++checked;
        }
        CHECK(checked > 300);
    }
    // Only integer powers from 2 take it.
    CHECK(marcher::mandelbulb_integer_power(8.0f));
    CHECK(marcher::mandelbulb_integer_power(2.0f));
    CHECK(!marcher::mandelbulb_integer_power(7.5f));
    CHECK(!marcher::mandelbulb_integer_power(1.0f));
}
