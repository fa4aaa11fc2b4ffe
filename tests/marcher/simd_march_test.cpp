// marcher/simd_march.h: the march state in SIMD lanes takes march()'s steps bit for bit, for
// every point tracer and the march parameters that change a step, on every Highway target
// this CPU runs, with lanes retired and refilled at different times (camera rays that hit, miss
// or run out of steps, and random rays from inside and outside the surfaces).
#include "marcher/march.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "marcher/simd_eval.h"
#include "marcher/simd_march.h"
#include "marcher/trace_batch.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"
#include "tests/support/simd_targets.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

// The rays of a 24x16 frame at 2 samples per pixel, and 300 from random origins in the
// scene's neighbourhood in random directions.
std::vector<marcher::Ray> rays_for(const marcher::Program& prog) {
    const marcher::Frame f = marcher::make_frame(prog, {24, 16, 2, 5});
    std::vector<marcher::Ray> rays;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 24; ++x)
            for (int s = 0; s < 2; ++s) rays.push_back(marcher::pixel_ray(f, x, y, s));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-3.0f, 3.0f);
    for (int i = 0; i < 300; ++i) {
        const glm::vec3 dir(u(rng), u(rng), u(rng));
        if (glm::length(dir) < 1e-3f) continue;
        rays.push_back({glm::vec3(u(rng), u(rng), u(rng) - 2.0f), glm::normalize(dir)});
    }
    return rays;
}

// The rays marched through the lanes as trace_batch.cpp marches them (full batches, refilled
// as lanes leave), with distances from eval_batch.h; returns the rays whose Hit or step count
// differs from march()'s.
int lanes_against_march(const marcher::Program& prog, const marcher::MarchParams& mp,
                        const std::vector<marcher::Ray>& rays) {
    const int n = int(rays.size());
    std::vector<marcher::Trace> out(rays.size());
    std::vector<marcher::Hit> hits(rays.size());
    marcher::MarchLanes lanes;
    marcher::PointBatch pts;
    float d[marcher::kBatch] = {};
    int leaf[marcher::kBatch] = {};
    int next = 0;
    while (true) {
        for (; lanes.active < marcher::kBatch && next < n; ++next) {
            const marcher::MarchState start(prog, mp, rays[size_t(next)]);
            if (start.running(mp)) lanes.push(next, rays[size_t(next)], start);
        }
        if (lanes.active == 0) break;
        marcher::simd_march_points(lanes, pts);
        marcher::evaluate_batch(prog, pts, lanes.active, d, leaf);
        marcher::simd_march_step(prog, mp, lanes, d, leaf, out.data(), hits.data());
    }
    int bad = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const marcher::Hit h = marcher::march(prog, mp, rays[i]);
        const marcher::Trace& tr = out[i];
        bool ok = tr.hit == h.hit && tr.steps == h.steps;
        if (ok && h.hit) {
            const marcher::Hit& g = hits[i];
            ok = test::same_bits(g.t, h.t) && g.steps == h.steps && g.leaf == h.leaf &&
                 test::same_bits(g.d, h.d) && test::same_bits(g.t_out, h.t_out) &&
                 test::same_bits(g.d_out, h.d_out);
        }
        if (!ok && ++bad <= 3) {
            CAPTURE(i, tr.hit, h.hit, tr.steps, h.steps, hits[i].t, h.t);
            FAIL_CHECK("the lanes' march differs from march()");
        }
    }
    return bad;
}

struct Setting {
    std::string name;
    marcher::MarchParams mp;
    std::string control = "relaxed (precise)"; // the setting its steps must differ from
};

std::vector<Setting> settings() {
    const marcher::MarchParams precise = marcher::precise_preset().march;
    std::vector<Setting> out;
    auto add = [&](std::string name, auto change) {
        Setting s{std::move(name), precise};
        change(s.mp);
        out.push_back(s);
    };
    using marcher::Tracer;
    add("relaxed (precise)", [](marcher::MarchParams&) {});
    add("paper preset", [](marcher::MarchParams& mp) { mp = marcher::paper_preset().march; });
    add("sphere", [](marcher::MarchParams& mp) { mp.tracer.kind = Tracer::Sphere; });
    add("sphere, factor 0.5", [](marcher::MarchParams& mp) {
        mp.tracer.kind = Tracer::Sphere, mp.tracer.sphere_factor = 0.5f;
    });
    add("enhanced", [](marcher::MarchParams& mp) { mp.tracer.kind = Tracer::Enhanced; });
    add("auto", [](marcher::MarchParams& mp) { mp.tracer.kind = Tracer::AutoRelaxed; });
    add("min step, t_max", [](marcher::MarchParams& mp) { mp.min_step = 2e-3f, mp.t_max = 6.0f; });
    add("footprint", [](marcher::MarchParams& mp) { mp.footprint = 2.0f, mp.pixel_angle = 3e-3f; });
    add("max 7 steps", [](marcher::MarchParams& mp) { mp.max_steps = 7; });
    add("omega 1.9, no overstep check",
        [](marcher::MarchParams& mp) { mp.omega = 1.9f, mp.tracer.check_overstep = false; });
    add("t_max 5.55", [](marcher::MarchParams& mp) { mp.t_max = 5.55f; });
    add("t_max 5.55, no end rule",
        [](marcher::MarchParams& mp) { mp.t_max = 5.55f, mp.tracer.check_end = false; });
    out.back().control = "t_max 5.55";
    // the rules that bound a step, crossed with the tracers whose steps they bound (for
    // coverage; the control cases above show each rule moves the steps)
    for (const auto& [tracer, label] :
         {std::pair{Tracer::Sphere, "sphere"}, std::pair{Tracer::Enhanced, "enhanced"},
          std::pair{Tracer::AutoRelaxed, "auto"}}) {
        const std::string t = label;
        const Tracer kind = tracer; // a structured binding cannot be captured (clang 14)
        add(t + ", min step", [&](marcher::MarchParams& mp) {
            mp.tracer.kind = kind, mp.min_step = 2e-3f, mp.tracer.sphere_factor = 0.5f;
        });
        add(t + ", t_max 5.55, no end rule", [&](marcher::MarchParams& mp) {
            mp.tracer.kind = kind, mp.t_max = 5.55f, mp.tracer.check_end = false;
        });
        add(t + ", no overstep check", [&](marcher::MarchParams& mp) {
            mp.tracer.kind = kind, mp.tracer.check_overstep = false;
        });
        for (int k = 0; k < 3; ++k) out[out.size() - 1 - size_t(k)].control.clear();
    }
    return out;
}

} // namespace

TEST_CASE("the lanes' march equals march() bit for bit on every target, tracer and setting",
          "[simd][march]") {
    test::SimdTargetGuard guard;
    marcher::simd_force_target(""); // listed before any is forced: a forced one lists itself
    const std::vector<std::string> targets = marcher::simd_available_targets();
    REQUIRE(!targets.empty());
    const std::string dir = std::string(test::kSourceDir) + "/scenes/";
    // an exact scene, CSG with a plane to the horizon, a displaced sphere (no exact bound
    // everywhere), the Mandelbulb (an estimate: plain steps) and a function surface
    for (const char* name :
         {"spheres", "csg", "boxes", "displacement", "mandelbulb", "functions"}) {
        const scene::Scene scn = scene::load_scene(dir + name + ".json");
        for (const bool bounds : {true, false}) {
            marcher::CompileOptions co = marcher::precise_preset().compile;
            co.bounds = co.clip = bounds;
            const auto prog = marcher::compile(scn, co);
            const std::vector<marcher::Ray> rays = rays_for(*prog);
            for (const Setting& s : settings())
                for (const std::string& target : targets) {
                    REQUIRE(marcher::simd_force_target(target));
                    CAPTURE(name, bounds, s.name, target);
                    CHECK(lanes_against_march(*prog, s.mp, rays) == 0);
                }
        }
    }
}

TEST_CASE("the lanes' march follows every rule: a changed parameter changes its steps",
          "[simd][march][negative]") {
    // The comparison above is only as strong as march()'s sensitivity to the rules it checks:
    // each of these settings changes the steps of the same rays, so a lane rule that ignored it
    // would fail there.
    // a sphere, a floor and a wall just before t_max = 5.55 (where steps on trust along the
    // floor would end past it but for the end rule)
    const auto prog = test::compile_surfaces(R"([
      {"type": "sphere", "radius": 0.5, "material": "phong", "transform": {"translate": [0, 0, -2]}},
      {"type": "plane", "normal": [0, 1, 0], "offset": -0.5, "material": "phong"},
      {"type": "box", "half_extents": [10, 10, 0.5], "transform": {"translate": [0, 0, -6]}, "material": "phong"}])");
    const std::vector<marcher::Ray> rays = rays_for(*prog);
    const auto steps = [&](const marcher::MarchParams& mp) {
        std::int64_t total = 0;
        for (const marcher::Ray& r : rays) total += marcher::march(*prog, mp, r).steps;
        return total;
    };
    for (const Setting& s : settings()) {
        if (s.control.empty() || s.control == s.name) continue;
        for (const Setting& c : settings())
            if (c.name == s.control) {
                CAPTURE(s.name, c.name);
                CHECK(steps(s.mp) != steps(c.mp));
            }
    }
}

TEST_CASE("the lanes do not take segment tracing, whose evaluation has no batched form",
          "[simd][march]") {
    const auto prog = test::compile_surfaces(
        R"([{"type": "sphere", "radius": 0.5, "material": "phong", "transform": {"translate": [0, 0, -2]}}])");
    marcher::MarchParams mp = marcher::precise_preset().march;
    CHECK(marcher::simd_march_covers(*prog, mp));
    mp.tracer.kind = marcher::Tracer::Segment;
    CHECK(!marcher::simd_march_covers(*prog, mp));
}

TEST_CASE("scripted distances: NaN, infinities, -0, inside, unresolvable steps, on every lane",
          "[simd][march]") {
    // Each lane is fed its own sequence of distances (the SDF replaced by a script), and its
    // march is compared with MarchState::step fed the same sequence: every branch of the step
    // rule, in every lane position, whatever distances the scenes happen to produce.
    test::SimdTargetGuard guard;
    marcher::simd_force_target("");
    const std::vector<std::string> targets = marcher::simd_available_targets();
    const float nan = NAN, inf = INFINITY;
    const std::vector<std::vector<float>> scripts = {
        {0.5f, 0.4f, 0.3f, 1e-6f},         // approach, hit
        {0.5f, 0.6f, -1e-3f, 0.2f, 1e-6f}, // relaxed step lands inside: undone
        {0.5f, nan, 0.2f},                 // NaN: no hit, t becomes NaN, the ray stops
        {0.5f, inf},                       // infinite distance: t leaves the interval
        {-0.0f},                           // -0 at the start: a hit
        {0.3f, -inf},                      // -inf: inside
        {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, // parallel: runs out of steps
        {0.5f, 0.45f, 0.5f, 0.2f, 0.9f, 0.01f, 1e-4f, 1e-6f},
    };
    for (const bool far : {false, true}) { // far: t = 1e7, where t + 1e-3 == t
        const marcher::Interval clip =
            far ? marcher::Interval{1e7f, 1e8f} : marcher::Interval{0.0f, 100.0f};
        const auto prog =
            test::compile_surfaces(R"([{"type": "sphere", "radius": 0.5, "material": "phong"}])");
        for (const Setting& st : settings()) {
            marcher::MarchParams mp = st.mp;
            mp.max_steps = 6;
            const auto distance = [&](int ray, int step) {
                const std::vector<float>& sc = scripts[size_t(ray) % scripts.size()];
                const float d = sc[std::min(size_t(step), sc.size() - 1)];
                return far && ray % 3 == 0 ? d * 1e-4f : d;
            };
            // the reference: MarchState::step on each script
            const int rays = 3 * int(scripts.size()) + 5; // every script in several lanes
            std::vector<marcher::Hit> want(static_cast<size_t>(rays));
            std::vector<int> want_steps(static_cast<size_t>(rays));
            for (int r = 0; r < rays; ++r) {
                marcher::MarchState s(*prog, mp, clip);
                want[size_t(r)] = {false, 0.0f, 0, -1, 0.0f, 0.0f, 0.0f};
                while (s.running(mp)) {
                    const float d = distance(r, s.steps);
                    if (s.step(mp, d)) {
                        want[size_t(r)] = {true, s.t, s.steps, 7, d, s.t_prev, s.d_prev};
                        break;
                    }
                }
                want_steps[size_t(r)] = s.steps;
            }
            for (const std::string& target : targets) {
                REQUIRE(marcher::simd_force_target(target));
                marcher::MarchLanes lanes;
                const marcher::Ray ray{glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, -1.0f)};
                for (int r = 0; r < rays; ++r) {
                    const marcher::MarchState start(*prog, mp, clip);
                    if (start.running(mp)) lanes.push(r, ray, start); // as trace_batch does
                }
                std::vector<marcher::Trace> out(static_cast<size_t>(rays));
                std::vector<marcher::Hit> hits(static_cast<size_t>(rays));
                float d[marcher::kBatch] = {};
                int leaf[marcher::kBatch];
                std::fill(leaf, leaf + marcher::kBatch, 7);
                while (lanes.active > 0) {
                    for (int i = 0; i < lanes.active; ++i)
                        d[i] = distance(lanes.ray[i], lanes.steps[i]);
                    marcher::simd_march_step(*prog, mp, lanes, d, leaf, out.data(), hits.data());
                }
                int bad = 0;
                for (int r = 0; r < rays; ++r) {
                    const marcher::Hit& w = want[size_t(r)];
                    const marcher::Hit& g = hits[size_t(r)];
                    bool ok = out[size_t(r)].hit == w.hit &&
                              out[size_t(r)].steps == want_steps[size_t(r)];
                    if (ok && w.hit)
                        ok = test::same_bits(g.t, w.t) && g.steps == w.steps && g.leaf == w.leaf &&
                             test::same_bits(g.d, w.d) && test::same_bits(g.t_out, w.t_out) &&
                             test::same_bits(g.d_out, w.d_out);
                    if (!ok && ++bad <= 3) {
                        CAPTURE(target, st.name, far, r, out[size_t(r)].steps,
                                want_steps[size_t(r)]);
                        FAIL_CHECK("scripted lane differs from MarchState::step");
                    }
                }
                CHECK(bad == 0);
            }
        }
    }
}

TEST_CASE("a hierarchy's program marches the same with the lanes as without, visits included",
          "[simd][march][bvh]") {
    // 12 top-level spheres: a BvhUnion (distances by eval_batch.h, which counts the hierarchy's
    // visits) and the clipping regions' hierarchy fallback; trace_batch with the lanes (every
    // target) against trace_batch without them (MARCHLAB_SIMD off), every Trace field.
    test::SimdTargetGuard guard;
    std::string surfaces = "[";
    for (int i = 0; i < 12; ++i)
        surfaces +=
            std::string(i ? "," : "") +
            R"({"type": "sphere", "radius": 0.3, "material": "phong", "transform": {"translate": [)" +
            std::to_string(0.8 * (i % 4) - 1.2) + ", " + std::to_string(0.8 * (i / 4) - 0.8) +
            ", " + std::to_string(-2.0 - 0.3 * (i % 3)) + "]}}";
    surfaces += "]";
    const auto prog = test::compile_surfaces(surfaces);
    bool has_bvh = false;
    for (int c = 0; c < prog->count; ++c)
        has_bvh = has_bvh || prog->code[c].op == marcher::Op::BvhUnion;
    REQUIRE(has_bvh);
    const std::vector<marcher::Ray> rays = rays_for(*prog);
    const int n = int(rays.size());
    const marcher::MarchParams mp = marcher::precise_preset().march;
    std::vector<marcher::Trace> base(rays.size()), lanes(rays.size());
    marcher::set_simd_enabled(false);
    marcher::trace_batch(*prog, mp, rays.data(), n, base.data());
    marcher::set_simd_enabled(true);
    marcher::simd_force_target("");
    std::int64_t visits = 0;
    for (const marcher::Trace& t : base) visits += t.bvh_visits;
    CHECK(visits > 0);
    for (const std::string& target : marcher::simd_available_targets()) {
        REQUIRE(marcher::simd_force_target(target));
        marcher::trace_batch(*prog, mp, rays.data(), n, lanes.data());
        int bad = 0;
        for (size_t i = 0; i < rays.size(); ++i) {
            const marcher::Trace &a = base[i], &b = lanes[i];
            const bool ok =
                a.hit == b.hit && test::same_bits(a.t, b.t) && a.steps == b.steps &&
                a.bvh_visits == b.bvh_visits && a.leaf == b.leaf &&
                test::same_bits(a.normal.x, b.normal.x) &&
                test::same_bits(a.normal.y, b.normal.y) &&
                test::same_bits(a.normal.z, b.normal.z) && test::same_bits(a.color.x, b.color.x) &&
                test::same_bits(a.color.y, b.color.y) && test::same_bits(a.color.z, b.color.z);
            if (!ok && ++bad <= 3) {
                CAPTURE(target, i, a.steps, b.steps, a.bvh_visits, b.bvh_visits, a.t, b.t);
                FAIL_CHECK("trace_batch with the lanes differs");
            }
        }
        CHECK(bad == 0);
    }
}
