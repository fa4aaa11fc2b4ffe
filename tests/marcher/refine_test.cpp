// marcher/refine.h and the march's reach: refined hits against closed-form ray intersections,
// the bracket that keeps a hit on its own surface, hits at any float distance (no t_max), and
// the footprint's growing threshold.
#include "marcher/pixel.h"
#include "marcher/preset.h"
#include "tests/support/ray_sphere.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace {

// The float spacing at x.
double ulp(double x) {
    const float f = float(x);
    return double(std::nextafter(f, INFINITY)) - double(f);
}

const char* kSphere =
    R"([{"type": "sphere", "radius": 0.5, "transform": {"translate": [0.2, -0.1, -2]}, "material": "white"}])";

marcher::Ray ray_from(glm::dvec3 o, glm::dvec3 d) {
    return {glm::vec3(o), glm::normalize(glm::vec3(d))};
}

} // namespace

TEST_CASE("refined sphere hits lie at the analytic depth to float precision", "[refine]") {
    const auto prog = test::compile_surfaces(kSphere);
    const glm::dvec3 c(0.2, -0.1, -2.0);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    const marcher::MarchParams mp = marcher::precise_preset().march;
    REQUIRE(mp.refine);
    marcher::MarchParams plain = mp;
    plain.refine = false;
    int hits = 0;
    double worst_ulps = 0.0, worst_plain = 0.0, worst_deg = 0.0;
    for (int i = 0; i < 2000; ++i) {
        const marcher::Ray ray = ray_from({0, 0, 0}, {u(rng), u(rng), -1.0});
        const glm::dvec3 d(ray.dir);
        const double t_true = test::ray_sphere(glm::dvec3(0.0), d, c, 0.5);
        if (t_true < 0.0) continue;
        const glm::dvec3 n_true = glm::normalize(t_true * d - c);
        const double cos_theta = std::abs(glm::dot(n_true, d));
        if (cos_theta < 0.05) continue; // beyond max_steps this close to the silhouette
        const marcher::Trace tr = marcher::trace(*prog, mp, ray);
        const marcher::Trace tp = marcher::trace(*prog, plain, ray);
        CAPTURE(d.x, d.y, d.z, t_true, tr.t, cos_theta);
        REQUIRE(tr.hit);
        ++hits;
        // The float point o + t d and |p - c| - r each round by about an ulp of t, a few in
        // all: the zero the SDF has in float lies within those of the true one, and along the
        // ray that is 1 / cos theta of it. Refinement must reach that (8 ulps; the worst seen
        // is 5.6); the march alone stops up to eps / cos theta short.
        const double err = std::abs(double(tr.t) - t_true) / ulp(t_true) * cos_theta;
        CHECK(err <= 8.0);
        worst_ulps = std::max(worst_ulps, err);
        worst_plain = std::max(worst_plain, std::abs(double(tp.t) - t_true));
        // The normal is the exact gradient at the point reported: the sphere's radial direction
        // there, to float rounding (1e-5 degrees is 1.7e-7 rad). atan2 of |cross| and dot:
        // acos would turn the float normal's length error (~6e-8) into 0.02 degrees.
        const glm::dvec3 p = glm::dvec3(ray.origin) + double(tr.t) * glm::dvec3(ray.dir);
        const glm::dvec3 n = glm::normalize(glm::dvec3(tr.normal)), n_at = glm::normalize(p - c);
        const double deg =
            glm::degrees(std::atan2(glm::length(glm::cross(n, n_at)), glm::dot(n, n_at)));
        CHECK(deg < 1e-5);
        worst_deg = std::max(worst_deg, deg);
    }
    CHECK(hits > 500);
    // the comparison that shows what refinement buys
    CHECK(worst_plain > 100.0 * worst_ulps * ulp(2.0));
    WARN("refined: worst " << worst_ulps << " ulp * cos theta, normal " << worst_deg
                           << " deg; unrefined worst |dt| " << worst_plain);
}

TEST_CASE("refinement finds a thin box's front face, never its back or the floor behind",
          "[refine]") {
    // A sheet 2e-4 thick (its faces z = -2 +- 1e-4) in front of a floor plane z = -3.
    const auto prog = test::compile_surfaces(
        R"([{"type": "box", "half_extents": [20, 20, 0.0001], "transform": {"translate": [0, 0, -2]}, "material": "white"},
            {"type": "plane", "normal": [0, 0, 1], "offset": -3, "material": "white"}])");
    const marcher::MarchParams mp = marcher::precise_preset().march;
    for (const double slope : {0.0, 0.3, 0.9, 2.0, 4.0, 20.0}) {
        const marcher::Ray ray = ray_from({0, 0, 0}, {slope * 0.2, slope * 0.1, -1.0});
        const glm::dvec3 d(ray.dir);
        const double t_front = (2.0 - 1e-4) / -d.z; // z = -2 + 1e-4
        const marcher::Trace tr = marcher::trace(*prog, mp, ray);
        CAPTURE(slope, t_front, tr.t);
        REQUIRE(tr.hit);
        CHECK(tr.leaf == 0);
        CHECK(std::abs(double(tr.t) - t_front) <= 4.0 * ulp(t_front) / std::abs(d.z));
        CHECK(tr.normal.z == Approx(1.0f).margin(1e-6));
    }
}

TEST_CASE("a ray grazing a sphere within eps keeps the march's hit on that sphere", "[refine]") {
    // Passes 0.5e-5 outside a sphere of radius 0.5 centred on (0, 0, -2); a floor z = -4 lies
    // behind, far beyond the refinement's window (2 eps / cos theta, about 0.02 here). The march
    // counts the near miss as a hit (d < eps); there is no zero crossing to refine to, so the
    // march's t must stand.
    const auto prog = test::compile_surfaces(
        R"([{"type": "sphere", "radius": 0.5, "transform": {"translate": [0, 0, -2]}, "material": "white"},
            {"type": "plane", "normal": [0, 0, 1], "offset": -4, "material": "white"}])");
    const double miss = 0.5 + 0.5e-5, sin_a = miss / 2.0;
    const glm::dvec3 d(sin_a, 0.0, -std::sqrt(1.0 - sin_a * sin_a));
    const marcher::Ray ray = ray_from({0, 0, 0}, d);
    const double t_tangent = std::sqrt(4.0 - miss * miss);
    const marcher::MarchParams mp = marcher::precise_preset().march;
    const marcher::Hit h = marcher::march(*prog, mp, ray);
    const marcher::Trace tr = marcher::trace(*prog, mp, ray);
    CAPTURE(h.hit, h.t, tr.t, t_tangent);
    if (!h.hit) return; // the march stepped past the near miss: nothing to refine (checked below)
    CHECK(tr.leaf == 0);
    CHECK(std::abs(double(tr.t) - t_tangent) < 0.01);
    CHECK(tr.t == h.t); // no crossing was bracketed, so the march's t stands
}

TEST_CASE("without a t_max, a far ground plane is hit at its analytic depth", "[refine][t_max]") {
    // A camera h above the plane y = 0 looking down at 1 in 10 meets it at t = 10 h. At
    // h = 1e5 the float spacing of t (0.125) is far above eps: the march accepts the hit
    // where a step can no longer move t, and refinement converges to the float nearest.
    const auto prog = test::compile_surfaces(
        R"([{"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "white"}])");
    const marcher::MarchParams mp = marcher::precise_preset().march;
    REQUIRE(std::isinf(mp.t_max));
    for (const double h : {10.0, 1e3, 1e5}) {
        const glm::dvec3 d(std::sqrt(0.99), -0.1, 0.0);
        const marcher::Ray ray = ray_from({0, h, 0}, d);
        const double t_true = double(ray.origin.y) / -double(ray.dir.y);
        const marcher::Trace tr = marcher::trace(*prog, mp, ray);
        CAPTURE(h, t_true, tr.t, tr.steps);
        REQUIRE(tr.hit);
        CHECK(std::abs(double(tr.t) - t_true) <= 2.0 * ulp(t_true));
        CHECK(tr.normal == glm::vec3(0.0f, 1.0f, 0.0f));

        marcher::MarchParams capped = mp;
        capped.t_max = float(0.5 * t_true); // an explicit t_max still cuts the ray off
        CHECK_FALSE(marcher::trace(*prog, capped, ray).hit);
    }
}

TEST_CASE("the footprint threshold grows with distance and stops rays sooner", "[footprint]") {
    marcher::MarchParams mp = marcher::precise_preset().march;
    CHECK(mp.eps_at(1e6f) == mp.eps); // off by default
    mp.footprint = 2.0f;
    mp.pixel_angle = 1e-6f;
    CHECK(mp.eps_at(1.0f) == mp.eps);
    CHECK(mp.eps_at(100.0f) == Approx(2e-4f));
    mp.pixel_angle = 1e-3f;

    // A floor approached at a shallow angle: with the footprint the march stops where d
    // drops below 2 t theta, in fewer steps, and still within that of the surface.
    const auto prog = test::compile_surfaces(
        R"([{"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "white"}])");
    const marcher::Ray ray = ray_from({0, 10, 0}, {1.0, -0.1, 0.0});
    mp.refine = false;
    marcher::MarchParams fixed = mp;
    fixed.footprint = 0.0f;
    const marcher::Hit a = marcher::march(*prog, fixed, ray), b = marcher::march(*prog, mp, ray);
    REQUIRE(a.hit);
    REQUIRE(b.hit);
    CHECK(b.steps < a.steps);
    CHECK(b.d < mp.eps_at(b.t));
    CHECK(b.d >= 0.0f);
    // the camera's own pixel angle: 2 tan(vfov / 2) / height at the image centre
    const marcher::Camera cam = marcher::make_camera(
        marcher::make_camera_pose({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90.0f), 200, 100);
    CHECK(cam.pixel_angle() == Approx(0.02f));
}

TEST_CASE("an estimate's hits are not refined: the march's t stands", "[refine][estimate]") {
    // The Mandelbulb's estimator is flat near its zero, so refined hits would move with where
    // the march stopped (refine.h); the normal is still its exact gradient there.
    const auto prog = test::compile_surfaces(
        R"([{"type": "mandelbulb", "power": 8, "iterations": 6, "bailout": 2, "transform": {"translate": [0, 0, -3]}, "material": "white"}])");
    REQUIRE_FALSE(prog->all_bounds);
    const marcher::MarchParams mp = marcher::precise_preset().march;
    int hits = 0;
    for (int i = -5; i <= 5; ++i) {
        const marcher::Ray ray = ray_from({0, 0, 0}, {0.05 * i, 0.03 * i, -1.0});
        const marcher::Hit h = marcher::march(*prog, mp, ray);
        const marcher::Trace tr = marcher::trace(*prog, mp, ray);
        CHECK(tr.hit == h.hit);
        if (!h.hit) continue;
        ++hits;
        CHECK(tr.t == h.t);
        const glm::vec3 g = marcher::evaluate_with_gradient(*prog, ray.origin + h.t * ray.dir).grad;
        CHECK(tr.normal == marcher::unit_normal(g));
    }
    CHECK(hits > 5);
}

TEST_CASE("a refined hit on a kink of the SDF still has its surface's normal", "[refine]") {
    // Outside the pyramid its faces are unsigned triangle distances, |x| with a zero gradient
    // at x = 0: where the refined zero is exactly there, the normal comes from the last point
    // outside. Every hit must have a unit normal facing the camera.
    const auto prog = test::compile_surfaces(
        R"([{"type": "pyramid", "base": 1.2, "height": 1, "transform": {"translate": [0, -0.5, -3], "rotate": [0, 20, 0]}, "material": "white"}])");
    const marcher::MarchParams mp = marcher::precise_preset().march;
    int hits = 0;
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j < 64; ++j) {
            const marcher::Ray ray =
                ray_from({0, 0, 0}, {(i - 32) / 160.0, (j - 32) / 160.0, -1.0});
            const marcher::Trace tr = marcher::trace(*prog, mp, ray);
            if (!tr.hit) continue;
            ++hits;
            CAPTURE(i, j, tr.t, tr.normal.x, tr.normal.y, tr.normal.z);
            CHECK(glm::length(tr.normal) == Approx(1.0f).margin(1e-6));
            CHECK(glm::dot(tr.normal, ray.dir) < 0.0f);
        }
    CHECK(hits > 500);
}

TEST_CASE("refinement does not pass through a bump to the surface behind it", "[refine]") {
    // A Perlin-displaced sphere marched with eps 1e-3: the march stops at t = 2.85874, 0.027
    // before the ray enters a bump at t = 2.88596; the Newton step from there, 60 safe steps
    // long, landed inside the sphere again behind the bump (t = 3.015) before the probes.
    const auto prog = test::compile_surfaces(
        R"([{"type": "perlin_sphere", "radius": 1, "amplitude": 0.3, "frequency": 8, "octaves": 6, "material": "white"}])");
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.eps = 1e-3f;
    const marcher::Ray ray{{-0x1.5ed46cp+0f, 0x1.155cap+1f, 0x1.830f42p+1f},
                           {0x1.5462f4p-2f, -0x1.2fe3bep-1f, -0x1.7745bap-1f}};
    const marcher::Hit h = marcher::march(*prog, mp, ray);
    REQUIRE(h.hit);
    const marcher::Trace tr = marcher::trace(*prog, mp, ray);
    CAPTURE(h.t, tr.t);
    // the first crossing: no point between the hit and the refined t is inside
    for (int k = 1; k < 64; ++k) {
        const float m = h.t + (tr.t - h.t) * float(k) / 64.0f;
        CHECK(marcher::evaluate(*prog, ray.origin + m * ray.dir).d > 0.0f);
    }
    // the bump's entry, or (its entry lying at the window's edge) the march's own t
    CHECK((tr.t == h.t || std::abs(tr.t - 2.88596f) < 1e-4f));
}

TEST_CASE("a march hit exactly on a kink (d == 0) takes its normal from just before it",
          "[refine]") {
    // A scaled pyramid, whose faces are unsigned distances outside it: this ray's march lands
    // on d == 0 exactly, where |x| has no gradient.
    const auto prog = test::compile_surfaces(
        R"([{"type": "pyramid", "base": 1.2, "height": 1, "transform": {"translate": [-0.8, -0.5, 0], "rotate": [0, 20, 0], "scale": 1.7}, "material": "white"}])");
    const marcher::Ray ray{{0x1.3c175p+0f, 0x1.6e74b8p+1f, 0x1.e681p+1f},
                           {-0x1.82f13ap-2f, -0x1.1054d8p-1f, -0x1.84017cp-1f}};
    for (const bool refine : {true, false}) {
        marcher::MarchParams mp = marcher::precise_preset().march;
        mp.refine = refine;
        const marcher::Trace tr = marcher::trace(*prog, mp, ray);
        CAPTURE(refine, tr.t, tr.normal.x, tr.normal.y, tr.normal.z);
        REQUIRE(tr.hit);
        CHECK(glm::length(tr.normal) == Approx(1.0f).margin(1e-6));
        CHECK(glm::dot(tr.normal, ray.dir) < 0.0f);
    }
}
