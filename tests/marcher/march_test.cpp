// marcher/march.h: sphere tracing against analytic ray-sphere intersections.
#include "marcher/eval_batch.h"
#include "marcher/march.h"
#include "marcher/preset.h"
#include "tests/support/ray_sphere.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using Catch::Matchers::WithinAbs;

namespace {

const char* kSphere =
    R"([{"type": "sphere", "radius": 0.5, "transform": {"translate": [0.2, -0.1, -2]}, "material": "white"}])";

} // namespace

TEST_CASE("march hits a sphere at the analytic depth within eps / |cos theta|", "[march]") {
    const auto prog = test::compile_surfaces(kSphere);
    const glm::dvec3 c(0.2, -0.1, -2.0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    const marcher::MarchParams mp = marcher::precise_preset().march;
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
        const glm::dvec3 d = glm::normalize(glm::dvec3(u(rng), u(rng), -1.0));
        const double t_true = test::ray_sphere(glm::dvec3(0.0), d, c, 0.5);
        const marcher::Hit h = marcher::march(*prog, mp, {glm::vec3(0.0f), glm::vec3(d)});
        CAPTURE(d.x, d.y, d.z, t_true, h.t, h.steps);
        if (t_true < 0.0) {
            // A miss may still pass within eps of the silhouette; it must not hit far from it.
            if (h.hit) CHECK(glm::length(glm::dvec3(h.t) * d - c) - 0.5 < 1e-4);
            continue;
        }
        // Rays this close to the silhouette need more than max_steps; none are drawn here.
        const glm::dvec3 n = glm::normalize(t_true * d - c);
        const double cos_theta = std::abs(glm::dot(n, d));
        if (cos_theta < 0.05) continue;
        REQUIRE(h.hit);
        ++hits;
        // The exact SDF never oversteps (min step 0): the hit is in front of the surface.
        CHECK(h.t <= t_true + 1e-6);
        CHECK(t_true - h.t <= mp.eps / cos_theta + 1e-6);
    }
    CHECK(hits > 500);
}

TEST_CASE("paper preset overshoots into the surface by at most the minimum step", "[march]") {
    const auto prog = test::compile_surfaces(kSphere);
    const marcher::MarchParams mp = marcher::paper_preset().march;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.15, 0.15);
    for (int i = 0; i < 500; ++i) {
        const glm::dvec3 d = glm::normalize(glm::dvec3(0.2 + u(rng), -0.1 + u(rng), -2.0));
        const double t_true =
            test::ray_sphere(glm::dvec3(0.0), d, glm::dvec3(0.2, -0.1, -2.0), 0.5);
        REQUIRE(t_true > 0.0);
        const marcher::Hit h = marcher::march(*prog, mp, {glm::vec3(0.0f), glm::vec3(d)});
        CAPTURE(t_true, h.t);
        REQUIRE(h.hit);
        CHECK(h.t >= t_true - 1e-5);
        CHECK(h.t <= t_true + mp.min_step + 1e-5);
    }
}

TEST_CASE("march misses rays that leave the scene and stops at max_steps", "[march]") {
    const auto prog = test::compile_surfaces(kSphere);
    marcher::MarchParams mp = marcher::precise_preset().march;
    const marcher::Ray away{glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f)};
    const marcher::Hit clipped = marcher::march(*prog, mp, away);
    CHECK_FALSE(clipped.hit);
    CHECK(clipped.steps == 0); // the ray never meets the sphere's bounding region

    const auto unclipped = marcher::compile(scene::parse_scene(test::scene_json(kSphere), "t.json"),
                                            {.bounds = true, .clip = false});
    CHECK_FALSE(unclipped->options.clip);
    const marcher::Hit miss = marcher::march(*unclipped, mp, away);
    CHECK_FALSE(miss.hit);
    CHECK(miss.t >= mp.t_max);

    mp.max_steps = 1;
    const marcher::Ray toward{glm::vec3(0.0f), glm::normalize(glm::vec3(0.2f, -0.1f, -2.0f))};
    const marcher::Hit capped = marcher::march(*prog, mp, toward);
    CHECK_FALSE(capped.hit);
    CHECK(capped.steps == 1);
}

TEST_CASE("estimate_normal matches the sphere's radial direction", "[march]") {
    const auto prog = test::compile_surfaces(kSphere);
    const glm::vec3 c(0.2f, -0.1f, -2.0f);
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    for (int i = 0; i < 200; ++i) {
        const glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
        const glm::vec3 p = c + 0.5f * n;
        const glm::vec3 est = marcher::estimate_normal(*prog, p, 1e-4f);
        CAPTURE(n.x, n.y, n.z, est.x, est.y, est.z);
        // Float rounding of d near |p| = 2 (an ulp, 2.4e-7) over the 2h = 2e-4 baseline bounds
        // the error at about 1.2e-3 rad = 0.07 degrees, whatever the compiler contracts.
        CHECK(glm::dot(est, n) > std::cos(glm::radians(0.1f)));
    }
}

TEST_CASE("the batched interpreter equals the scalar one bit for bit", "[march][batch]") {
    const auto prog = test::compile_surfaces(R"([
      {"type": "smooth_union", "k": 0.3, "material": "white", "children": [
        {"type": "sphere", "radius": 0.5},
        {"type": "box", "half_extents": [0.3, 0.4, 0.5], "transform": {"rotate": [10, 20, 30], "translate": [0.5, 0, 0]}},
        {"type": "difference", "children": [
          {"type": "capped_cylinder", "radius": 0.4, "height": 1.0},
          {"type": "triangular_prism", "height": 0.5, "length": 2.0, "transform": {"scale": 0.7}}]}]},
      {"type": "smooth_intersection", "k": 0.1, "material": "n", "children": [
        {"type": "pyramid", "base": 1.0, "height": 1.2},
        {"type": "infinite_cylinder", "radius": 0.45}], "transform": {"translate": [-1, 0, -1]}},
      {"type": "smooth_difference", "k": 0.2, "material": "phong", "children": [
        {"type": "plane", "normal": [0, 1, 0], "offset": -1},
        {"type": "sphere", "radius": 0.8, "transform": {"translate": [0, -1, 0]}}]}
    ])");
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    marcher::PointBatch pts;
    float d[marcher::kBatch];
    int leaf[marcher::kBatch];
    for (int round = 0; round < 50; ++round) {
        const int n = 1 + round % marcher::kBatch;
        for (int i = 0; i < n; ++i) pts.x[i] = u(rng), pts.y[i] = u(rng), pts.z[i] = u(rng);
        marcher::evaluate_batch(*prog, pts, n, d, leaf);
        for (int i = 0; i < n; ++i) {
            const marcher::Sample s =
                marcher::evaluate(*prog, glm::vec3(pts.x[i], pts.y[i], pts.z[i]));
            CAPTURE(round, i, s.d, d[i]);
            REQUIRE(s.d == d[i]);
            REQUIRE(s.leaf == leaf[i]);
        }
    }
}
