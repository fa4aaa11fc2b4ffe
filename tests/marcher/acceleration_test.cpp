// The march's accelerations (march.h over-relaxation, ray_clip.h clipping, bounds.h bounding
// spheres) against closed forms and against plain sphere tracing of the same scene.
#include "marcher/bounds.h"
#include "marcher/march.h"
#include "marcher/node_transform.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <random>
#include <string>

namespace {

marcher::MarchParams plain() {
    marcher::MarchParams mp = marcher::precise_preset();
    mp.omega = 1.0f, mp.bounds = false, mp.clip = false;
    return mp;
}

// n random spheres of radius 0.02 to 0.3 in the box [-2, 2]^2 x [-6, -2], some in CSG groups.
std::string random_spheres(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> xy(-2.0f, 2.0f), z(-6.0f, -2.0f), r(0.02f, 0.3f);
    std::string s = "[";
    for (int i = 0; i < n; ++i) {
        auto sphere = [&] {
            return R"({"type": "sphere", "radius": )" + std::to_string(r(rng)) +
                   R"(, "transform": {"translate": [)" + std::to_string(xy(rng)) + ", " +
                   std::to_string(xy(rng)) + ", " + std::to_string(z(rng)) + "]}}";
        };
        if (i) s += ",";
        if (i % 5 == 4)
            s += R"({"type": "union", "material": "white", "children": [)" + sphere() + "," +
                 sphere() + "," + sphere() + "]}";
        else
            s += sphere().insert(1, R"("material": "white", )");
    }
    return s + "]";
}

} // namespace

TEST_CASE("ray_interval matches the closed-form ball, half-space and cylinder crossings",
          "[clip]") {
    marcher::RayRegions r;
    r.count = 1;
    const marcher::Ray ray{glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f)};
    // ball of radius 1 at z = -5, grown by eps = 0.01: entered at 3.99, left at 6.01
    r.code[0] = {marcher::RegionOp::Ball, glm::vec4(0, 0, -5, 1), {}, 0.0f};
    marcher::Interval iv = marcher::ray_interval(r, 0.01f, ray);
    CHECK_THAT(iv.lo, Catch::Matchers::WithinAbs(3.99, 1e-3));
    CHECK_THAT(iv.hi, Catch::Matchers::WithinAbs(6.01, 1e-3));
    CHECK(iv.lo <= 3.99f); // the slack only ever widens it
    // off-axis by 0.6: half chord sqrt(1 - 0.36) = 0.8
    r.code[0].a = glm::vec4(0.6f, 0.0f, -5.0f, 1.0f);
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK_THAT(iv.lo, Catch::Matchers::WithinAbs(4.2, 1e-3));
    CHECK_THAT(iv.hi, Catch::Matchers::WithinAbs(5.8, 1e-3));
    r.code[0].a = glm::vec4(1.5f, 0.0f, -5.0f, 1.0f);
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK(iv.lo > iv.hi); // missed
    // half-space z >= -3 written as (0, 0, -1) . p <= 3: the ray is inside until t = 3
    r.code[0] = {marcher::RegionOp::HalfSpace, glm::vec4(0, 0, -1, 3), {}, 0.0f};
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK(iv.lo == 0.0f);
    CHECK_THAT(iv.hi, Catch::Matchers::WithinAbs(3.0, 1e-3));
    // z <= -3: entered at t = 3 and never left
    r.code[0].a = glm::vec4(0, 0, 1, -3);
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK_THAT(iv.lo, Catch::Matchers::WithinAbs(3.0, 1e-3));
    CHECK(iv.hi >= 1e29f);
    // cylinder of radius 0.5 along x through (0, 0, -4): crossed from 3.5 to 4.5
    r.code[0] = {marcher::RegionOp::Cylinder, glm::vec4(0, 0, -4, 0.5), glm::vec3(1, 0, 0), 0.0f};
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK_THAT(iv.lo, Catch::Matchers::WithinAbs(3.5, 1e-3));
    CHECK_THAT(iv.hi, Catch::Matchers::WithinAbs(4.5, 1e-3));
    // union and intersection of two balls are the hull and the overlap
    r.count = 3;
    r.code[0] = {marcher::RegionOp::Ball, glm::vec4(0, 0, -5, 1), {}, 0.0f};
    r.code[1] = {marcher::RegionOp::Ball, glm::vec4(0, 0, -10, 1), {}, 0.0f};
    r.code[2] = {marcher::RegionOp::Union, {}, {}, 0.0f};
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK_THAT(iv.lo, Catch::Matchers::WithinAbs(4.0, 1e-3));
    CHECK_THAT(iv.hi, Catch::Matchers::WithinAbs(11.0, 1e-3));
    r.code[2].op = marcher::RegionOp::Intersection;
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK(iv.lo > iv.hi);
}

TEST_CASE("bounding balls hold every point within delta of the node", "[bounds]") {
    // Each node alone as the scene; points where its compiled distance is <= delta must lie
    // within r + delta of the ball's centre.
    const char* nodes[] = {
        R"({"type": "box", "half_extents": [0.3, 0.6, 0.2], "transform": {"rotate": [10, 40, 70], "translate": [0.3, 0.1, -0.2]}})",
        R"({"type": "triangular_prism", "height": 0.9, "length": 0.4, "transform": {"rotate": [30, 0, 10], "scale": 1.3}})",
        R"({"type": "capped_cylinder", "radius": 0.3, "height": 1.4, "transform": {"rotate": [0, 0, 50]}})",
        R"({"type": "pyramid", "base": 1.2, "height": 0.5, "transform": {"translate": [0, -0.3, 0.2]}})",
        R"({"type": "perturbed_sphere", "radius": 0.6, "amplitude": 0.1, "frequency": 8, "phase": 0})",
        R"({"type": "perlin_sphere", "radius": 0.5, "amplitude": 0.1, "frequency": 4, "octaves": 2})",
        R"({"type": "mandelbulb", "power": 8, "iterations": 6, "transform": {"scale": 0.6}})",
        R"({"type": "smooth_union", "k": 0.4, "children": [
             {"type": "sphere", "radius": 0.3, "transform": {"translate": [-0.4, 0, 0]}},
             {"type": "sphere", "radius": 0.3, "transform": {"translate": [0.4, 0, 0]}},
             {"type": "sphere", "radius": 0.2, "transform": {"translate": [0, 0.5, 0]}}]})",
        R"({"type": "intersection", "children": [
             {"type": "plane", "normal": [0, 1, 0], "offset": 0.1},
             {"type": "sphere", "radius": 0.7}]})",
        R"({"type": "smooth_difference", "k": 0.2, "children": [
             {"type": "box", "half_extents": [0.5, 0.5, 0.5]},
             {"type": "infinite_cylinder", "radius": 0.3}]})",
    };
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-2.5f, 2.5f);
    for (const char* text : nodes) {
        const std::string surfaces =
            "[" + std::string(text).insert(1, R"("material": "white", )") + "]";
        const scene::Scene s = scene::parse_scene(test::scene_json(surfaces), "test.json");
        const auto ball = marcher::bounding_ball(s.surfaces.at(0), marcher::Xf{});
        REQUIRE(ball);
        const auto prog = marcher::compile(s);
        int near = 0;
        for (int i = 0; i < 20000; ++i) {
            const glm::vec3 p(u(rng), u(rng), u(rng));
            const float d = marcher::evaluate(*prog, p).d;
            for (float delta : {0.0f, 0.05f, 0.3f}) {
                if (d > delta) continue;
                ++near;
                CAPTURE(text, p.x, p.y, p.z, d, delta, ball->r);
                REQUIRE(glm::length(p - ball->c) <= ball->r + delta + 1e-5f);
            }
        }
        CHECK(near > 50); // the test saw the node
    }
}

TEST_CASE("unbounded nodes have no ball; a difference is bounded by its first operand",
          "[bounds]") {
    const auto one = [](const std::string& node) {
        return scene::parse_scene(test::scene_json("[" + node + "]"), "t.json").surfaces.at(0);
    };
    CHECK_FALSE(marcher::bounding_ball(
        one(R"({"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "white"})"), {}));
    CHECK_FALSE(marcher::bounding_ball(one(R"({"type": "union", "material": "white", "children": [
        {"type": "sphere", "radius": 1}, {"type": "infinite_cylinder", "radius": 0.1}]})"),
                                       {}));
    const auto diff = marcher::bounding_ball(one(R"({"type": "difference", "material": "white",
        "children": [{"type": "sphere", "radius": 0.5, "transform": {"translate": [1, 2, 3]}},
                     {"type": "plane", "normal": [0, 1, 0], "offset": 2}]})"),
                                             {});
    REQUIRE(diff);
    CHECK(diff->c == glm::vec3(1, 2, 3));
    CHECK(diff->r == 0.5f);
}

TEST_CASE("bounding spheres skip work but not distance", "[bounds]") {
    const std::string surfaces = random_spheres(40, 7);
    const auto with = test::compile_surfaces(surfaces);
    const auto without = marcher::compile(scene::parse_scene(test::scene_json(surfaces), "t.json"),
                                          {.bounds = false, .clip = false});
    int bounds = 0;
    for (int i = 0; i < with->count; ++i) bounds += with->code[i].op == marcher::Op::Bound;
    CHECK(bounds == 8); // every group of three spheres after the first top-level surface
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (int i = 0; i < 20000; ++i) {
        const glm::vec3 p(u(rng), u(rng), u(rng) - 4.0f);
        const float a = marcher::evaluate(*with, p).d, b = marcher::evaluate(*without, p).d;
        CAPTURE(p.x, p.y, p.z, a, b);
        REQUIRE(a == b);
    }
}

TEST_CASE("relaxed, clipped, bounded marching finds what plain sphere tracing finds",
          "[march][relax]") {
    // Small spheres behind and beside each other: a relaxed step that skipped one would show
    // as a different first hit.
    const auto prog = test::compile_surfaces(random_spheres(60, 1));
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-0.8f, 0.8f);
    int hits = 0;
    double plain_steps = 0, fast_steps = 0;
    for (const float omega : {1.2f, 1.6f, 1.9f}) {
        marcher::MarchParams fast = marcher::precise_preset();
        fast.omega = omega;
        for (int i = 0; i < 4000; ++i) {
            const marcher::Ray ray{glm::vec3(0.0f),
                                   glm::normalize(glm::vec3(u(rng), u(rng), -1.0f))};
            const marcher::Hit a = marcher::march(*prog, plain(), ray);
            const marcher::Hit b = marcher::march(*prog, fast, ray);
            CAPTURE(omega, i, a.hit, b.hit, a.t, b.t, a.leaf, b.leaf);
            REQUIRE(a.hit == b.hit);
            if (!a.hit) continue;
            ++hits;
            REQUIRE(a.leaf == b.leaf);
            REQUIRE(std::abs(a.t - b.t) < 1e-3f * a.t);
            plain_steps += a.steps, fast_steps += b.steps;
        }
    }
    CHECK(hits > 1000);
    CHECK(fast_steps < plain_steps);
}

TEST_CASE("a relaxed step that overshoots a thin wall falls back and hits it", "[march][relax]") {
    // A plate 0.01 thick at z = -3 seen head-on after a long approach past a sphere's side:
    // steps of 1.9 d would cross the plate, so the overlap test must catch it.
    const auto prog = test::compile_surfaces(R"([
      {"type": "box", "half_extents": [2, 2, 0.005], "transform": {"translate": [0, 0, -3]}, "material": "white"},
      {"type": "sphere", "radius": 0.5, "transform": {"translate": [0.6, 0, -1.5]}, "material": "white"}])");
    marcher::MarchParams mp = marcher::precise_preset();
    mp.omega = 1.9f;
    for (const float x : {0.0f, 0.02f, -0.3f}) {
        const marcher::Ray ray{glm::vec3(x, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, -1.0f)};
        const marcher::Hit h = marcher::march(*prog, mp, ray);
        REQUIRE(h.hit);
        CHECK_THAT(h.t, Catch::Matchers::WithinAbs(2.995, 2e-5));
    }
}
