// marcher/cloud.h: cloud materials through the renderer.
#include "marcher/cloud.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using Catch::Matchers::WithinAbs;

namespace {

std::string cloud_scene(const std::string& material) {
    return R"({
      "camera": {"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60},
      "image": {"width": 40, "height": 40, "spp": 1},
      "background": {"type": "constant", "color": [0, 0, 1]},
      "materials": {"c": )" +
           material + R"(},
      "surfaces": [{"type": "sphere", "radius": 0.8, "material": "c", "transform": {"translate": [0, 0, -3]}}]})";
}

} // namespace

TEST_CASE("a depth-marched cloud never exceeds its step limit", "[cloud]") {
    const auto prog = test::compile_text(cloud_scene(
        R"({"type": "perlin_cloud_3d", "color": [1, 1, 1], "depth": 1.0, "steps": 20, "cutoff": 0.4})"));
    std::vector<float> rgb(3 * 1600), steps(1600), mask(1600);
    image::View v{40, 40, rgb.data()};
    v.steps = steps.data(), v.mask = mask.data();
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.max_steps = 200;
    marcher::render_cpu(*prog, mp, {40, 40}, v);
    int hits = 0;
    for (size_t i = 0; i < steps.size(); ++i) {
        CAPTURE(i, steps[i]);
        CHECK(steps[i] <= float(mp.max_steps + 20));
        if (mask[i] > 0.5f) {
            ++hits;
            CHECK(steps[i] > 20.0f); // the 20 texture samples are counted
        }
    }
    CHECK(hits > 100);
}

TEST_CASE("clouds blend their colour over the background by T in [0, 1]", "[cloud]") {
    const char* materials[] = {
        R"({"type": "perlin_cloud_2d", "color": [1, 0, 0]})",
        R"({"type": "gardner_cloud_2d", "color": [1, 0, 0]})",
        R"({"type": "gardner_cloud_3d", "color": [1, 0, 0], "depth": 0.5, "steps": 8})",
        R"({"type": "perlin_cloud_3d", "color": [1, 0, 0], "depth": 0.5, "steps": 8, "cutoff": 0.45})"};
    for (const char* m : materials) {
        const auto prog = test::compile_text(cloud_scene(m));
        std::vector<float> rgb(3 * 1600), mask(1600);
        image::View v{40, 40, rgb.data()};
        v.mask = mask.data();
        marcher::render_cpu(*prog, marcher::precise_preset().march, {40, 40}, v);
        float lo = 1.0f, hi = 0.0f;
        int hits = 0;
        for (size_t i = 0; i < mask.size(); ++i) {
            if (mask[i] < 0.5f) continue;
            ++hits;
            const float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
            CAPTURE(m, i, r, g, b);
            // lerp(blue, red, T) = (T, 0, 1 - T): T in [0, 1] iff both r and b are.
            CHECK(r >= 0.0f);
            CHECK(r <= 1.0f);
            CHECK(b >= 0.0f);
            CHECK(b <= 1.0f);
            CHECK(std::abs(r + b - 1.0f) < 1e-5f);
            CHECK(g == 0.0f);
            lo = std::min(lo, r), hi = std::max(hi, r);
        }
        CAPTURE(m, lo, hi);
        CHECK(hits > 100);
        CHECK(hi - lo > 0.1f); // a texture, not a constant
    }
}

namespace {

// T of a point for the material, written from the documentation: Perlin clouds take
// (fbm(scale p, octaves, lacunarity 2, gain 1/2) + 1) / 2 (scene_desc.h), Gardner clouds
// gardner(scale p) with the material's parameters.
double texture_at(const marcher::Material& m, const marcher::PerlinTable& table, glm::vec3 p) {
    const glm::vec3 q = m.scale * p;
    if (m.kind == marcher::MaterialKind::PerlinCloud)
        return std::clamp(0.5 * (double(marcher::fbm(table, q, m.octaves, 2.0f, 0.5f)) + 1.0), 0.0,
                          1.0);
    marcher::GardnerParams g;
    g.n = m.terms, g.fx = m.fx, g.fy = m.fy, g.c = m.c, g.t0 = m.t0;
    return marcher::gardner(g, q);
}

// The depth march as documented (cloud.h, scene_desc.h): `steps` steps of dt = depth / steps
// along the ray; samples below the cutoff dropped, the rest summed times dt, divided by the
// depth. Summed in double. The documentation does not say where in its step a sample lies;
// `at` places it at (i + at) dt from the hit: 1/2 (the step's middle) is what cloud_value
// does, 0 and 1 (the step's ends) are the alternatives the test shows to differ.
struct Marched {
    double value;
    int below, above; // samples dropped and kept
};
Marched marched_ref(const marcher::Material& m, const marcher::PerlinTable& table, glm::vec3 p,
                    glm::vec3 dir, float at = 0.5f) {
    const float dt = m.march_depth / float(m.march_steps);
    double sum = 0.0;
    int below = 0, above = 0;
    for (int i = 0; i < m.march_steps; ++i) {
        // The sample point in float, as a float renderer must form it: p + s dir.
        const double t = texture_at(m, table, p + ((float(i) + at) * dt) * dir);
        if (t < m.cutoff) {
            ++below;
            continue;
        }
        ++above;
        sum += t * double(dt);
    }
    return {sum / double(m.march_depth), below, above};
}

} // namespace

TEST_CASE("cloud_value is the documented average over midpoint samples above the cutoff",
          "[cloud]") {
    const marcher::PerlinTable table = marcher::make_perlin_table(0);
    marcher::Material perlin;
    perlin.kind = marcher::MaterialKind::PerlinCloud;
    perlin.scale = 4.0f, perlin.octaves = 4;
    marcher::Material gardner;
    gardner.kind = marcher::MaterialKind::GardnerCloud;
    gardner.scale = 4.0f, gardner.terms = 6, gardner.t0 = 0.5f;

    // Surface-mapped (march_steps = 0): T at the hit point, one texture sample counted.
    for (const marcher::Material& base : {perlin, gardner}) {
        marcher::Material m = base;
        m.march_steps = 0;
        for (const glm::vec3 p : {glm::vec3(0.25f, 0.5f, -2.2f), glm::vec3(-0.3f, 0.1f, -2.6f)}) {
            int steps = 5;
            const float got = marcher::cloud_value(m, table, p, glm::vec3(0, 0, -1), steps);
            CAPTURE(int(m.kind), p.x, p.y, p.z, got);
            CHECK_THAT(got, WithinAbs(texture_at(m, table, p), 1e-6));
            CHECK(steps == 6);
        }
    }

    // Depth-marched. Each case's cutoff sits among its samples' values, so the cutoff drops
    // some and keeps others (checked), and the midpoint sum differs from the start- and
    // end-point sums by far more than the tolerance (checked): a march that sampled the step
    // ends, ignored the cutoff, or divided by anything but the depth would fail. Tolerance
    // 1e-6: the samples are the same float texture values, so only the float summation (at
    // most 24 terms of size <= dt, each rounding by <= 2^-24 of the partial sum <= 1) differs.
    struct Case {
        const marcher::Material* base;
        int steps;
        float depth, cutoff;
        glm::vec3 p, dir;
    };
    const glm::vec3 oblique = glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f));
    const Case cases[] = {
        {&perlin, 8, 0.5f, 0.5f, glm::vec3(0.25f, 0.5f, -2.2f), glm::vec3(0, 0, -1)},
        {&perlin, 20, 1.0f, 0.45f, glm::vec3(-0.4f, 0.3f, -2.3f), oblique},
        {&perlin, 13, 0.7f, 0.55f, glm::vec3(0.1f, -0.6f, -2.4f), oblique},
        {&gardner, 8, 0.5f, 0.3f, glm::vec3(0.25f, 0.5f, -2.2f), glm::vec3(0, 0, -1)},
        {&gardner, 24, 0.9f, 0.35f, glm::vec3(-0.4f, 0.3f, -2.3f), oblique},
    };
    for (const Case& c : cases) {
        marcher::Material m = *c.base;
        m.march_steps = c.steps, m.march_depth = c.depth, m.cutoff = c.cutoff;
        int steps = 3;
        const float got = marcher::cloud_value(m, table, c.p, c.dir, steps);
        const Marched want = marched_ref(m, table, c.p, c.dir);
        const double at_start = marched_ref(m, table, c.p, c.dir, 0.0f).value;
        const double at_end = marched_ref(m, table, c.p, c.dir, 1.0f).value;
        CAPTURE(int(m.kind), c.steps, c.depth, c.cutoff, got, want.value, want.below, want.above,
                at_start, at_end);
        CHECK_THAT(got, WithinAbs(want.value, 1e-6));
        CHECK(steps == 3 + c.steps); // every sample counted, kept or not
        CHECK(want.below > 0);       // the cutoff matters here...
        CHECK(want.above > 0);       // ...and something is left
        CHECK(std::abs(want.value - at_start) > 1e-4);
        CHECK(std::abs(want.value - at_end) > 1e-4);
    }
}
