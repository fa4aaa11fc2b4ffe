// The march's accelerations (march.h over-relaxation, ray_clip.h clipping, bounds.h bounding
// spheres) against closed forms and against plain sphere tracing of the same scene.
#include "marcher/bounds.h"
#include "marcher/march.h"
#include "marcher/node_transform.h"
#include "marcher/preset.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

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
    const auto with = marcher::compile(desc);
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
    std::vector<std::unique_ptr<marcher::Program>> sabotaged;
    std::vector<std::vector<SphereDesc>> before; // spheres of the surfaces before each group
    for (size_t k = 0; k < bounds.size(); ++k) {
        const int b = bounds[k];
        REQUIRE(with->code[b].skip == 5); // three leaves and two unions
        auto bad = std::make_unique<marcher::Program>(*with);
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
    auto bad = std::make_unique<marcher::Program>(*prog);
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
