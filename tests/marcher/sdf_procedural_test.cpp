// marcher/sdf_procedural.h: displaced spheres and the Mandelbulb estimator.
#include "marcher/render_cpu.h"
#include "marcher/sdf_procedural.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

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
    marcher::FrameView a{96, 48, rgb_a.data()}, b{96, 48, rgb_b.data()};
    a.mask = mask_a.data(), b.mask = mask_b.data();
    marcher::MarchParams mp = marcher::precise_preset();
    mp.max_steps = 4000; // half steps need about twice as many
    marcher::render_cpu(*full, mp, a);
    marcher::render_cpu(*halved, mp, b);
    int hits = 0, differ = 0;
    for (size_t i = 0; i < mask_a.size(); ++i)
        hits += mask_a[i] > 0.5f, differ += mask_a[i] != mask_b[i];
    CHECK(hits > 250);
    CHECK(differ == 0);
}

TEST_CASE("the Mandelbulb estimator: positive outside, decreasing toward the set, zero inside",
          "[procedural]") {
    // Far outside, the estimate is positive and close to the distance to the set (radius ~1.1).
    for (float r : {3.0f, 5.0f, 10.0f}) {
        const float d = marcher::sdMandelbulb(
            glm::vec3(0.3f, 0.2f, 1.0f) * (r / glm::length(glm::vec3(0.3f, 0.2f, 1.0f))), 8, 10, 2);
        CAPTURE(r, d);
        CHECK(d > 0.0f);
        CHECK(d < r);
    }
    // Along a ray toward the origin, the estimate decreases while it stays outside.
    float previous = 1e9f;
    for (float r = 4.0f; r > 1.3f; r -= 0.1f) {
        const float d =
            marcher::sdMandelbulb(glm::normalize(glm::vec3(0.4f, -0.3f, 0.8f)) * r, 8, 10, 2);
        CAPTURE(r, d);
        CHECK(d < previous);
        previous = d;
    }
    // The origin and points near it never escape: inside the set.
    CHECK(marcher::sdMandelbulb(glm::vec3(0.0f), 8, 10, 2) <= 0.0f);
    CHECK(marcher::sdMandelbulb(glm::vec3(0.1f, -0.05f, 0.08f), 8, 10, 2) <= 0.0f);
}
