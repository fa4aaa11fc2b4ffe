// The march's accelerations (march.h over-relaxation, ray_clip.h clipping, bounds.h bounding
// spheres) against closed forms and against plain sphere tracing of the same scene.
#include "marcher/bounds.h"
#include "marcher/march.h"
#include "marcher/node_transform.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace {

// Plain sphere tracing: no relaxation, and a program compiled with neither bounds nor clipping.
marcher::MarchParams plain() {
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.omega = 1.0f;
    return mp;
}
constexpr marcher::CompileOptions kPlain{.bounds = false, .clip = false};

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

// The scene's spheres in world space (double), from the scene description: leaves of hard
// unions, placed by translations only (what random_spheres writes).
struct SphereDesc {
    glm::dvec3 c;
    double r;
};
void collect_spheres(const scene::Node& n, glm::dvec3 offset, std::vector<SphereDesc>& out) {
    REQUIRE(n.transform.scale == 1.0f);
    REQUIRE(n.transform.rotate_deg == glm::vec3(0.0f));
    const glm::dvec3 at = offset + glm::dvec3(n.transform.translate);
    if (const auto* sp = std::get_if<scene::Sphere>(&n.shape)) {
        out.push_back({at, double(sp->radius)});
        return;
    }
    const auto& csg = std::get<scene::Csg>(n.shape);
    REQUIRE(csg.op == scene::CsgOp::Union);
    REQUIRE_FALSE(csg.smooth);
    for (const scene::Node& child : csg.children) collect_spheres(child, at, out);
}
std::vector<SphereDesc> scene_spheres(const scene::Scene& s) {
    std::vector<SphereDesc> out;
    for (const scene::Node& n : s.surfaces) collect_spheres(n, glm::dvec3(0.0), out);
    return out;
}

// The t at which o + t dir first enters the sphere of radius rr about c, if it does. dir is a
// float ray's direction, unit only to float rounding, and t is measured along it as the march
// measures it, so |dir| is kept in the quadratic: a relative 1e-7 in |dir| moves the
// unit-direction formula's h^2 = |c - o|^2 - (dir . (c - o))^2 by ~1e-5 at |c - o| = 6.
std::optional<double> entry(glm::dvec3 o, glm::dvec3 dir, glm::dvec3 c, double rr) {
    const double a = glm::dot(dir, dir), along = glm::dot(c - o, dir);
    const double disc = along * along - a * (glm::dot(c - o, c - o) - rr * rr);
    if (disc <= 0.0) return std::nullopt;
    return (along - std::sqrt(disc)) / a;
}

} // namespace

TEST_CASE("ray_interval matches the closed-form ball, half-space and cylinder crossings",
          "[clip]") {
    // The documented widening (ray_clip.h): a ball or cylinder of radius r grown by delta is
    // met as one of radius R = r + delta + 1e-5 (r + delta + |w|), w the origin's offset from
    // the centre (for a cylinder: perpendicular to the axis); a half-space m . p <= rhs as
    // m . p <= rhs + delta + 1e-5 (|rhs| + |m . o| + delta). The crossings below are those of
    // the widened shapes in closed form (double). Tolerance 2e-6: every input is an exact
    // float, and the float code rounds a handful of products and one square root of values
    // below 12, each by half an ulp (<= 5e-7).
    using Catch::Matchers::WithinAbs;
    const double tol = 2e-6;
    const auto widened = [](double r, double delta, double w) {
        return r + delta + 1e-5 * (r + delta + w);
    };
    marcher::RayRegions r;
    r.count = 1;
    const marcher::Ray ray{glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f)};
    // ball of radius 1 at z = -5, grown by eps = 0.01: entered near 3.99, left near 6.01
    r.code[0] = {marcher::RegionOp::Ball, glm::vec4(0, 0, -5, 1), {}, 0.0f};
    marcher::Interval iv = marcher::ray_interval(r, 0.01f, ray);
    double R = widened(1.0, double(0.01f), 5.0);
    CHECK_THAT(iv.lo, WithinAbs(5.0 - R, tol));
    CHECK_THAT(iv.hi, WithinAbs(5.0 + R, tol));
    CHECK(iv.lo <= 3.99f); // the slack only ever widens it...
    CHECK(iv.hi >= 6.01f);
    CHECK(iv.lo >= 3.99f - 1e-4f); // ...and only by float-rounding amounts
    // off-axis by 0.6: half chord sqrt(R^2 - 0.36), about 0.8
    r.code[0].a = glm::vec4(0.6f, 0.0f, -5.0f, 1.0f);
    iv = marcher::ray_interval(r, 0.0f, ray);
    R = widened(1.0, 0.0, std::sqrt(double(0.6f) * double(0.6f) + 25.0));
    double half = std::sqrt(R * R - double(0.6f) * double(0.6f));
    CHECK_THAT(iv.lo, WithinAbs(5.0 - half, tol));
    CHECK_THAT(iv.hi, WithinAbs(5.0 + half, tol));
    r.code[0].a = glm::vec4(1.5f, 0.0f, -5.0f, 1.0f);
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK(iv.lo > iv.hi); // missed
    // half-space z >= -3 written as (0, 0, -1) . p <= 3: the ray is inside until t = 3 (+ 3e-5)
    r.code[0] = {marcher::RegionOp::HalfSpace, glm::vec4(0, 0, -1, 3), {}, 0.0f};
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK(iv.lo == 0.0f);
    CHECK_THAT(iv.hi, WithinAbs(3.0 + 1e-5 * 3.0, tol));
    // z <= -3: entered at t = 3 (- 3e-5) and never left
    r.code[0].a = glm::vec4(0, 0, 1, -3);
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK_THAT(iv.lo, WithinAbs(3.0 - 1e-5 * 3.0, tol));
    CHECK(iv.hi >= 1e29f);
    // cylinder of radius 0.5 along x through (0, 0, -4): crossed from about 3.5 to 4.5
    r.code[0] = {marcher::RegionOp::Cylinder, glm::vec4(0, 0, -4, 0.5), glm::vec3(1, 0, 0), 0.0f};
    iv = marcher::ray_interval(r, 0.0f, ray);
    R = widened(0.5, 0.0, 4.0);
    CHECK_THAT(iv.lo, WithinAbs(4.0 - R, tol));
    CHECK_THAT(iv.hi, WithinAbs(4.0 + R, tol));
    // union and intersection of two balls are the hull and the overlap
    r.count = 3;
    r.code[0] = {marcher::RegionOp::Ball, glm::vec4(0, 0, -5, 1), {}, 0.0f};
    r.code[1] = {marcher::RegionOp::Ball, glm::vec4(0, 0, -10, 1), {}, 0.0f};
    r.code[2] = {marcher::RegionOp::Union, {}, {}, 0.0f};
    iv = marcher::ray_interval(r, 0.0f, ray);
    CHECK_THAT(iv.lo, WithinAbs(5.0 - widened(1.0, 0.0, 5.0), tol));
    CHECK_THAT(iv.hi, WithinAbs(10.0 + widened(1.0, 0.0, 10.0), tol));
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
    const scene::Scene desc = scene::parse_scene(test::scene_json(surfaces), "t.json");
    // The fold of Bounds (the hierarchy, bvh_test.cpp, would take these 40 surfaces).
    const auto with = marcher::compile(desc, {.bounds = true, .bvh = false, .clip = true});
    const auto without = marcher::compile(desc, kPlain);
    std::vector<int> bounds;
    for (int i = 0; i < with->count; ++i)
        if (with->code[i].op == marcher::Op::Bound) bounds.push_back(i);
    CHECK(bounds.size() == 8); // every group of three spheres after the first top-level surface

    // Each Bound, once its guarded subtree is sabotaged (radii 1000: its spheres' values drop
    // to about -1000), still gives the intact program's value where it skips, and the
    // sabotaged value where it does not. Whether it must skip follows from the documented rule
    // (program.h, eval.h): skip where the point is farther from the ball than max(0, the
    // union's value so far), the union so far being that of the top-level surfaces before the
    // group; the surfaces are i = 0..39, the groups i = 4, 9, ... (bound k guards surface
    // 5k + 4), and the union so far is computed here in double from the scene description.
    // Within 1e-4 of the threshold (float rounding) either outcome is accepted.
    std::vector<std::unique_ptr<marcher::CompiledProgram>> sabotaged;
    std::vector<std::vector<SphereDesc>> before; // spheres of the surfaces before each group
    for (size_t k = 0; k < bounds.size(); ++k) {
        const int b = bounds[k];
        REQUIRE(with->code[b].skip == 5); // three leaves and two unions
        auto bad = std::make_unique<marcher::CompiledProgram>(*with);
        for (int i = b + 1; i <= b + bad->code[b].skip; ++i)
            if (bad->code[i].op == marcher::Op::Sphere) bad->code[i].param.x = 1000.0f;
        sabotaged.push_back(std::move(bad));
        before.emplace_back();
        for (size_t i = 0; i < 5 * k + 4; ++i)
            collect_spheres(desc.surfaces[i], glm::dvec3(0.0), before.back());
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    long must_skip = 0, must_not = 0;
    for (int i = 0; i < 20000; ++i) {
        const glm::vec3 p(u(rng), u(rng), u(rng) - 4.0f);
        const float a = marcher::evaluate(*with, p).d, b = marcher::evaluate(*without, p).d;
        CAPTURE(p.x, p.y, p.z, a, b);
        REQUIRE(a == b);
        for (size_t k = 0; k < bounds.size(); ++k) {
            double so_far = 1e30;
            for (const SphereDesc& sp : before[k])
                so_far = std::min(so_far, glm::length(glm::dvec3(p) - sp.c) - sp.r);
            const marcher::Instr& in = with->code[bounds[k]];
            const double to_ball =
                glm::length(glm::dvec3(p) - glm::dvec3(glm::vec3(in.param))) - double(in.param.w);
            const float bad = marcher::evaluate(*sabotaged[k], p).d;
            CAPTURE(k, to_ball, so_far, bad);
            if (to_ball > std::max(so_far, 0.0) + 1e-4) {
                ++must_skip;
                REQUIRE(marcher::bound_skips(marcher::bound_distance(in, p), float(so_far)));
                REQUIRE(bad == a); // the guarded leaves were not evaluated
            } else if (to_ball < std::max(so_far, 0.0) - 1e-4) {
                ++must_not;
                REQUIRE(bad < -900.0f); // evaluated, and it shows
            }
        }
    }
    CAPTURE(must_skip, must_not);
    CHECK(must_skip > 30000); // both outcomes are well represented (of 160000 pairs)
    CHECK(must_not > 30000);
}

TEST_CASE("a far group is skipped, a near one evaluated", "[bounds]") {
    // Surface 0: a sphere of radius 0.5 at (0, 0, -3); surface 1: three spheres of radius 0.3
    // about (10, 0, -3), all within 0.9 of (10, 0.1, -3).
    const auto prog = test::compile_surfaces(R"([
      {"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [0, 0, -3]}},
      {"type": "union", "material": "white", "children": [
        {"type": "sphere", "radius": 0.3, "transform": {"translate": [9.5, 0, -3]}},
        {"type": "sphere", "radius": 0.3, "transform": {"translate": [10.5, 0, -3]}},
        {"type": "sphere", "radius": 0.3, "transform": {"translate": [10, 0.5, -3]}}]}])");
    int b = -1;
    for (int i = 0; i < prog->count; ++i)
        if (prog->code[i].op == marcher::Op::Bound) b = i;
    REQUIRE(b >= 0);
    const marcher::Instr& in = prog->code[b];
    const glm::dvec3 centres[3] = {{9.5, 0, -3}, {10.5, 0, -3}, {10, 0.5, -3}};
    for (const glm::dvec3& c : centres) // the ball holds the group...
        CHECK(glm::length(c - glm::dvec3(glm::vec3(in.param))) + 0.3 <= in.param.w + 1e-5);
    CHECK(in.param.w <= 1.2f); // ...and is not absurdly large
    auto bad = std::make_unique<marcher::CompiledProgram>(*prog);
    for (int k = b + 1; k <= b + in.skip; ++k) bad->code[k].param.x = 1000.0f; // sphere radii
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 2000; ++i) {
        // Within 1.8 of surface 0's centre: the union so far is <= 1.3, the ball >= 7 away.
        const glm::vec3 q(u(rng), u(rng), u(rng));
        const glm::vec3 p = glm::vec3(0, 0, -3) + q;
        const double so_far = glm::length(glm::dvec3(q)) - 0.5;
        CAPTURE(p.x, p.y, p.z, so_far);
        REQUIRE(marcher::bound_skips(marcher::bound_distance(in, p), float(so_far)));
        CHECK_THAT(marcher::evaluate(*bad, p).d, Catch::Matchers::WithinAbs(so_far, 1e-6));
        // Near the group the guard must let the (sabotaged) subtree through.
        const glm::vec3 near = glm::vec3(10, 0.1f, -3) + 0.5f * q;
        REQUIRE(marcher::evaluate(*bad, near).d < -900.0f);
    }
}

TEST_CASE("relaxed, clipped, bounded marching finds what plain sphere tracing finds",
          "[march][relax]") {
    // Small spheres behind and beside each other: a relaxed step that skipped one would show
    // as a different first hit. Every hit, relaxed or plain, is checked against the analytic
    // first intersection of the ray with the scene's spheres (double, from the scene
    // description): the hit point must lie outside the surface it stops at, before any
    // sphere's entry (nothing skipped, nothing entered), and no more than eps / |cos theta|
    // in front of it (d < eps accepted: along a ray meeting the surface at angle theta to the
    // normal, the eps shell is eps (1 + eps / 2r) / |cos theta| deep). Float slack nu = 2e-6
    // of distance: the hit point t * dir (|p| < 7) and p - centre round by <= 2.5e-7 a
    // component each, the length by an ulp of <= 0.3: under 1e-6 of SDF error in all; it
    // enters the depth as nu / |cos theta| too.
    const std::string surfaces = random_spheres(60, 1);
    const scene::Scene desc = scene::parse_scene(test::scene_json(surfaces), "t.json");
    const std::vector<SphereDesc> spheres = scene_spheres(desc);
    REQUIRE(spheres.size() == 60 + 2 * 12);
    const auto prog = marcher::compile(desc);
    const auto plain_prog = marcher::compile(desc, kPlain);
    const double nu = 2e-6;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-0.8f, 0.8f);
    int hits = 0, grazing = 0;
    double plain_steps = 0, fast_steps = 0, worst_front = 0.0, worst_behind = -1.0;
    const auto check_depth = [&](const marcher::Ray& ray, float t, float eps) {
        const glm::dvec3 o(ray.origin), dir(ray.dir);
        const glm::dvec3 p = o + double(t) * dir;
        // the sphere it stopped at: the nearest surface to the hit point
        size_t s = 0;
        for (size_t k = 1; k < spheres.size(); ++k)
            if (glm::length(p - spheres[k].c) - spheres[k].r <
                glm::length(p - spheres[s].c) - spheres[s].r)
                s = k;
        const SphereDesc& sp = spheres[s];
        const double gap = glm::length(p - sp.c) - sp.r;
        CAPTURE(t, s, gap);
        CHECK(gap < eps + nu); // within the eps shell
        CHECK(gap > -nu);      // outside the surface
        // nothing skipped: no sphere is entered before t
        for (const SphereDesc& k : spheres) {
            if (const auto in = entry(o, dir, k.c, k.r - nu)) CHECK(t <= *in);
        }
        const auto t_in = entry(o, dir, sp.c, sp.r);
        if (!t_in) { // the ray passes within eps of the sphere without meeting it
            ++grazing;
            return;
        }
        const glm::dvec3 n = glm::normalize(o + *t_in * dir - sp.c);
        const double cos_theta = std::abs(glm::dot(n, glm::normalize(dir)));
        const double front = (*t_in - t) * cos_theta; // how far in front, along the normal
        CAPTURE(*t_in, cos_theta, front);
        CHECK(front <= (eps + nu) * (1.0 + eps / sp.r));
        CHECK(front >= -nu);
        worst_front = std::max(worst_front, front);
        worst_behind = std::max(worst_behind, -front);
    };
    for (const float omega : {1.2f, 1.6f, 1.9f}) {
        marcher::MarchParams fast = marcher::precise_preset().march;
        fast.omega = omega;
        for (int i = 0; i < 4000; ++i) {
            const marcher::Ray ray{glm::vec3(0.0f),
                                   glm::normalize(glm::vec3(u(rng), u(rng), -1.0f))};
            const marcher::Hit a = marcher::march(*plain_prog, plain(), ray);
            const marcher::Hit b = marcher::march(*prog, fast, ray);
            CAPTURE(omega, i, a.hit, b.hit, a.t, b.t, a.leaf, b.leaf);
            REQUIRE(a.hit == b.hit);
            if (!a.hit) {
                // a miss: the ray comes nowhere near a sphere (beyond eps and rounding)
                for (const SphereDesc& k : spheres)
                    CHECK_FALSE(entry(glm::dvec3(ray.origin), glm::dvec3(ray.dir), k.c,
                                      k.r + fast.eps - nu));
                continue;
            }
            ++hits;
            // the same sphere (leaf indices differ: the bounded program has Bound instructions)
            const marcher::Instr &la = plain_prog->code[a.leaf], &lb = prog->code[b.leaf];
            REQUIRE(la.param == lb.param);
            REQUIRE(la.xf.origin == lb.xf.origin);
            check_depth(ray, a.t, plain().eps);
            check_depth(ray, b.t, fast.eps);
            plain_steps += a.steps, fast_steps += b.steps;
        }
    }
    CAPTURE(hits, grazing, worst_front, worst_behind);
    CHECK(hits > 1000);
    CHECK(fast_steps < plain_steps);
    CHECK(worst_front > 0.1 * 1e-5); // the check is not vacuous: hits do stop short
}

TEST_CASE("a relaxed step that overshoots a thin wall falls back and hits it", "[march][relax]") {
    // A plate 0.01 thick at z = -3 seen head-on after a long approach past a sphere's side:
    // steps of 1.9 d would cross the plate, so the overlap test must catch it.
    const auto prog = test::compile_surfaces(R"([
      {"type": "box", "half_extents": [2, 2, 0.005], "transform": {"translate": [0, 0, -3]}, "material": "white"},
      {"type": "sphere", "radius": 0.5, "transform": {"translate": [0.6, 0, -1.5]}, "material": "white"}])");
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.omega = 1.9f;
    for (const float x : {0.0f, 0.02f, -0.3f}) {
        const marcher::Ray ray{glm::vec3(x, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, -1.0f)};
        const marcher::Hit h = marcher::march(*prog, mp, ray);
        REQUIRE(h.hit);
        CHECK_THAT(h.t, Catch::Matchers::WithinAbs(2.995, 2e-5));
    }
}

namespace {

// --- The Mandelbulb against the accelerations ---

// The pixel-centre depth and mask of a render (spp 1), and what it cost.
struct Depths {
    int width = 0, height = 0;
    std::vector<float> z, mask, steps;
    double seconds = 0.0, mean_steps = 0.0;
};

Depths render_depths(const marcher::Program& prog, const marcher::MarchParams& mp,
                     scene::ImageSettings s) {
    s.spp = 1;
    Depths d;
    d.width = s.width, d.height = s.height;
    const size_t n = size_t(s.width) * size_t(s.height);
    std::vector<float> rgb(3 * n), normal(3 * n), id(n);
    d.z.resize(n), d.mask.resize(n), d.steps.resize(n);
    const image::View v{s.width,       s.height,      rgb.data(),     d.z.data(),
                        normal.data(), d.mask.data(), d.steps.data(), id.data()};
    const marcher::RenderStats st = marcher::render_cpu(prog, mp, s, v);
    d.seconds = st.seconds, d.mean_steps = st.mean_steps();
    return d;
}

// How two renders of one view differ: pixels hit in one and not the other, and the relative
// depth difference |za - zb| / zb of the pixels both hit.
struct DepthDiff {
    long mask = 0, common = 0, over = 0;
    double max_rel = 0.0, p99_rel = 0.0;
};

DepthDiff compare(const Depths& a, const Depths& b) {
    DepthDiff out;
    std::vector<double> rel;
    for (size_t i = 0; i < a.z.size(); ++i) {
        if ((a.mask[i] > 0.5f) != (b.mask[i] > 0.5f)) ++out.mask;
        if (a.mask[i] < 0.5f || b.mask[i] < 0.5f) continue;
        rel.push_back(std::abs(double(a.z[i]) - double(b.z[i])) / double(b.z[i]));
        out.over += rel.back() > 1e-4;
    }
    out.common = long(rel.size());
    if (!rel.empty()) {
        std::sort(rel.begin(), rel.end());
        out.max_rel = rel.back();
        out.p99_rel = rel[std::min(rel.size() - 1, size_t(0.99 * double(rel.size())))];
    }
    return out;
}

// The program with the Mandelbulb leaves' step factor replaced.
std::unique_ptr<marcher::CompiledProgram> with_step_factor(const marcher::CompiledProgram& prog,
                                                           float k) {
    auto out = std::make_unique<marcher::CompiledProgram>(prog);
    for (int i = 0; i < out->count; ++i)
        if (out->code[i].op == marcher::Op::Mandelbulb) out->code[i].inv_lipschitz = k;
    return out;
}

} // namespace

TEST_CASE("an estimate leaf is stepped by a factor below 1 and never over-relaxed",
          "[march][relax][estimate]") {
    const char* bulb =
        R"({"type": "mandelbulb", "power": 8, "iterations": 6, "material": "white"})";
    const char* ball =
        R"({"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [2, 0, 0]}})";
    const auto bounds_only = test::compile_surfaces("[" + std::string(ball) + "]");
    CHECK(bounds_only->all_bounds);
    const auto mixed = test::compile_surfaces("[" + std::string(ball) + "," + bulb + "]");
    CHECK_FALSE(mixed->all_bounds);
    int estimates = 0;
    for (int i = 0; i < mixed->count; ++i) {
        const marcher::Instr& in = mixed->code[i];
        if (in.op == marcher::Op::Sphere) CHECK(in.inv_lipschitz == 1.0f);
        if (in.op != marcher::Op::Mandelbulb) continue;
        ++estimates;
        CHECK(in.inv_lipschitz > 0.0f);
        CHECK(in.inv_lipschitz < 1.0f);
        // the leaf's value is the estimator times the factor (eval.h)
        const glm::vec3 p(0.3f, 0.9f, -0.2f);
        CHECK(marcher::eval_primitive<marcher::Op::Mandelbulb>(*mixed, in, p) ==
              marcher::sdMandelbulb(p, 8.0f, 6, 2.0f) * in.inv_lipschitz);
    }
    CHECK(estimates == 1);
}

TEST_CASE("the Mandelbulb's hits do not depend on the accelerations", "[march][relax][estimate]") {
    // scenes/mandelbulb.json at 96 x 48, pixel centres. The truth is plain sphere tracing of
    // the program compiled with neither bounds nor clipping, at omega 1.
    // - omega: the Program is not all_bounds (an estimate leaf), so the march runs at omega 1
    //   whatever the parameters ask: depth, mask and steps are bit-identical.
    // - clipping starts the march where the ray enters the bulbs' balls (grown by eps) instead
    //   of at t = 0, and bounding spheres replace the far bulb's value by the union's so far
    //   where its ball is farther: both change the points the march visits, not the surface it
    //   converges to. Each march stops at the first visited point with d < eps, so two hits
    //   of one surface lie within the eps shell along the ray, |dt| <= eps_DE / (k |g.dir|)
    //   (eps_DE = eps / k the estimator's threshold, g its gradient, k the step factor): at
    //   depth ~6.5 that is < 1e-5 relative except on grazing rays and thin features. Measured
    //   (this image, and results/validation/mandelbulb_step_factor.md at 720 x 360): p99 of
    //   the common hits within 1e-5 relative, at most 6 of them (0.5 %) beyond 1e-4, none
    //   beyond 1 %, at most one mask pixel. The few that move are rays past thin features,
    //   where the estimator over-states the distance (sdfcheck: the factor times it exceeds
    //   the true distance at 0.5 % of the points) and a step from another point lands beyond.
    scene::Scene scene =
        scene::load_scene(std::string(test::kSourceDir) + "/scenes/mandelbulb.json");
    scene.image.width = 96, scene.image.height = 48;
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.omega = 1.0f;
    const Depths truth = render_depths(*marcher::compile(scene, kPlain), mp, scene.image);
    long hits = 0;
    for (float m : truth.mask) hits += m > 0.5f;
    REQUIRE(hits > 1000); // the bulbs fill a good part of the frame
    for (const bool bounds : {false, true})
        for (const bool clip : {false, true}) {
            const auto prog = marcher::compile(scene, {.bounds = bounds, .clip = clip});
            REQUIRE_FALSE(prog->all_bounds);
            CHECK(prog->options.bounds == bounds);
            CHECK(prog->options.clip == clip);
            mp.omega = 1.0f;
            const Depths plain_omega = render_depths(*prog, mp, scene.image);
            mp.omega = 1.6f;
            const Depths relaxed = render_depths(*prog, mp, scene.image);
            CAPTURE(bounds, clip);
            CHECK(relaxed.z == plain_omega.z);
            CHECK(relaxed.mask == plain_omega.mask);
            CHECK(relaxed.steps == plain_omega.steps);
            const DepthDiff d = compare(relaxed, truth);
            CAPTURE(d.mask, d.common, d.max_rel, d.p99_rel);
            if (!bounds && !clip) {
                CHECK(relaxed.z == truth.z); // the same program, marched alike
                CHECK(d.mask == 0);
                continue;
            }
            CHECK(d.mask <= 1);
            CHECK(d.p99_rel <= 1e-5);
            CHECK(d.over <= 6); // of ~1300 common hits, beyond 1e-4 relative (measured: 4)
            CHECK(d.max_rel <= 1e-2);
        }
}

// The measurement behind compile.cpp's step factor (experiments/validate/
// mandelbulb_step_factor.sh runs it and writes results/validation/mandelbulb_step_factor.md):
// for each factor k, the render with k against the render with k / 2. The halved run keeps
// the estimator's hit threshold (eps / k, since the leaf's value is k times the estimator) by
// halving eps too, and has 100 times the step cap, so that it differs by its steps alone:
// what it changes is what the longer steps got wrong. Prints markdown table rows.
TEST_CASE("the Mandelbulb's step factor, measured", "[.step_factor]") {
    scene::Scene bulbs =
        scene::load_scene(std::string(test::kSourceDir) + "/scenes/mandelbulb.json");
    scene::Scene close = bulbs; // one bulb from above, near and grazing
    close.camera = {{-0.5f, 1.6f, 2.0f}, {-1.3f, 0.1f, 0.0f}, {0.0f, 1.0f, 0.0f}, 25.0f};
    close.image.width = 240, close.image.height = 160;
    const struct {
        const char* name;
        const scene::Scene& scene;
    } views[] = {
        {"scenes/mandelbulb.json, 720 x 360", bulbs},
        {"close-up (lookfrom (-0.5, 1.6, 2), lookat (-1.3, 0.1, 0), vfov 25), 240 x 160", close}};
    const marcher::MarchParams preset = marcher::precise_preset().march;
    const auto shipped = marcher::compile(bulbs);
    float chosen = 0.0f;
    for (int i = 0; i < shipped->count; ++i)
        if (shipped->code[i].op == marcher::Op::Mandelbulb) chosen = shipped->code[i].inv_lipschitz;
    REQUIRE(chosen > 0.0f);
    const auto pct = [](long n, long of) { return 100.0 * double(n) / double(std::max(of, 1L)); };
    for (const auto& v : views) {
        const auto prog = marcher::compile(v.scene);
        const long pixels = long(v.scene.image.width) * v.scene.image.height;
        // Before: the estimator unscaled and over-relaxed, against omega 1.
        {
            auto relaxed = with_step_factor(*prog, 1.0f);
            relaxed->all_bounds = true;
            const Depths a = render_depths(*relaxed, preset, v.scene.image);
            relaxed->all_bounds = false;
            const Depths b = render_depths(*relaxed, preset, v.scene.image);
            const DepthDiff d = compare(a, b);
            std::printf("| %s | 1, omega %.2g vs 1 (before) | %.1f | %.2f | - | %ld (%.4f %%) | "
                        "%ld | %.2e | %.2e | %ld (%.3f %%) |\n",
                        v.name, preset.omega, a.mean_steps, a.seconds, d.mask, pct(d.mask, pixels),
                        d.common, d.p99_rel, d.max_rel, d.over, pct(d.over, d.common));
        }
        for (const float k : {1.0f, 0.5f, 0.25f}) {
            const Depths a = render_depths(*with_step_factor(*prog, k), preset, v.scene.image);
            marcher::MarchParams half = preset;
            half.eps *= 0.5f, half.max_steps *= 100;
            const Depths b = render_depths(*with_step_factor(*prog, 0.5f * k), half, v.scene.image);
            long capped = 0;
            for (float n : a.steps) capped += n >= float(preset.max_steps);
            const DepthDiff d = compare(a, b);
            std::printf("| %s | %s%g%s | %.1f | %.2f | %ld | %ld (%.4f %%) | %ld | %.2e | %.2e | "
                        "%ld (%.3f %%) |\n",
                        v.name, k == chosen ? "**" : "", k, k == chosen ? "**" : "", a.mean_steps,
                        a.seconds, capped, d.mask, pct(d.mask, pixels), d.common, d.p99_rel,
                        d.max_rel, d.over, pct(d.over, d.common));
            std::fflush(stdout);
        }
    }
}
