// marcher/simd_clip.h: simd_ray_intervals gives ray_interval's lo and hi bit for bit, on every
// Highway target this CPU runs, for the regions of every shipped scene, for hand-built region
// programs of each op (anchored by closed-form intervals), for a scene clipped through its
// hierarchy (and by the box fallback without one), and for the malformed programs that ray_interval
// answers with [0, kUnbounded); batches of 1 to 64 rays, so that the padded last vector of every
// target is exercised.
#include "marcher/frame.h"
#include "marcher/preset.h"
#include "marcher/ray_clip.h"
#include "marcher/simd_clip.h"
#include "marcher/simd_eval.h"
#include "scenes/loader.h"
#include "tests/support/scene_files.h"
#include "tests/support/scene_text.h"
#include "tests/support/simd_targets.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using glm::vec3;
using marcher::Interval;
using marcher::kUnbounded;
using marcher::Ray;
using marcher::RayRegions;
using marcher::RegionInstr;
using marcher::RegionOp;

constexpr int kSizes[] = {1, 5, 16, 17, 63, 64};

// What the SIMD code is compared with: ray_interval itself, or (for the negative control) a
// deliberately different scalar answer.
using Reference = Interval (*)(const RayRegions&, float, const Ray&, const marcher::BvhNode*,
                               const marcher::BvhItem*);

Interval scalar(const RayRegions& r, float eps, const Ray& ray, const marcher::BvhNode* nodes,
                const marcher::BvhItem* items) {
    return marcher::ray_interval(r, eps, ray, nodes, items);
}

// `rays` in batches of n through simd_ray_intervals on `target`, against `ref`; returns the
// rays whose lo or hi differ in any bit (or that write past n). The first three are reported.
int mismatches(const RayRegions& regions, float eps, const std::vector<Ray>& rays, int n,
               const std::string& target, const marcher::BvhNode* nodes = nullptr,
               const marcher::BvhItem* items = nullptr, Reference ref = scalar,
               bool report = true) {
    REQUIRE(marcher::simd_force_target(target));
    int bad = 0;
    for (size_t first = 0; first < rays.size(); first += size_t(n)) {
        const int count = int(std::min(rays.size() - first, size_t(n)));
        marcher::RayLanes lanes;
        // Lanes past count hold NaNs: simd_clip.h promises not to read them.
        const float nan = std::numeric_limits<float>::quiet_NaN();
        for (float* a : {lanes.ox, lanes.oy, lanes.oz, lanes.dx, lanes.dy, lanes.dz})
            std::fill(a, a + marcher::kBatch, nan);
        for (int i = 0; i < count; ++i) {
            const Ray& r = rays[first + size_t(i)];
            lanes.ox[i] = r.origin.x, lanes.oy[i] = r.origin.y, lanes.oz[i] = r.origin.z;
            lanes.dx[i] = r.dir.x, lanes.dy[i] = r.dir.y, lanes.dz[i] = r.dir.z;
        }
        float lo[marcher::kBatch], hi[marcher::kBatch];
        std::fill(lo, lo + marcher::kBatch, -7.0f);
        std::fill(hi, hi + marcher::kBatch, -7.0f);
        marcher::simd_ray_intervals(regions, eps, lanes, count, lo, hi, nodes, items);
        for (int i = count; i < marcher::kBatch; ++i)
            if (lo[i] != -7.0f || hi[i] != -7.0f) ++bad; // written past n
        for (int i = 0; i < count; ++i) {
            const Ray& r = rays[first + size_t(i)];
            const Interval s = ref(regions, eps, r, nodes, items);
            if (test::same_bits(s.lo, lo[i]) && test::same_bits(s.hi, hi[i])) continue;
            if (++bad <= 3 && report) {
                CAPTURE(target, n, r.origin.x, r.origin.y, r.origin.z, r.dir.x, r.dir.y, r.dir.z,
                        s.lo, lo[i], s.hi, hi[i]);
                CHECK(false);
            }
        }
    }
    return bad;
}

// Every batch size on every target.
void check_everywhere(const RayRegions& regions, float eps, const std::vector<Ray>& rays,
                      const marcher::BvhNode* nodes = nullptr,
                      const marcher::BvhItem* items = nullptr) {
    for (const std::string& target : marcher::simd_available_targets())
        for (const int n : kSizes) {
            CAPTURE(target, n, eps);
            CHECK(mismatches(regions, eps, rays, n, target, nodes, items) == 0);
        }
}

vec3 random_dir(std::mt19937& rng) {
    std::normal_distribution<float> g;
    for (;;) {
        const vec3 d(g(rng), g(rng), g(rng));
        if (glm::dot(d, d) > 1e-6f) return glm::normalize(d);
    }
}

// Rays that take every branch of ray_clip.h against `regions`: random origins in a box of half
// size `half` in random directions; origins inside (and on) each Ball; directions along the
// axes and in the coordinate planes (components exactly 0, for a Box's parallel slabs);
// directions parallel to each HalfSpace's plane (exactly, where its normal is an axis); the
// zero direction and a tiny one (within_radius's a <= 1e-12).
std::vector<Ray> probe_rays(const RayRegions& regions, float half, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-half, half), unit(-1.0f, 1.0f);
    std::vector<Ray> rays;
    const auto origin = [&] { return vec3(u(rng), u(rng), u(rng)); };
    for (int i = 0; i < 300; ++i) rays.push_back({origin(), random_dir(rng)});
    const vec3 axes[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 60; ++i) {
        const vec3 o = i % 3 ? origin() : vec3(0.0f);
        const vec3 a = axes[i % 3] * (i % 2 ? 1.0f : -1.0f);
        rays.push_back({o, a});
        vec3 plane = random_dir(rng);
        plane[i % 3] = 0.0f; // in a coordinate plane
        if (glm::dot(plane, plane) > 1e-6f) rays.push_back({o, glm::normalize(plane)});
    }
    for (int i = 0; i < 12; ++i) {
        rays.push_back({origin(), vec3(0.0f)});
        rays.push_back({origin(), vec3(1e-7f, 0.0f, 0.0f)});
        rays.push_back({origin(), vec3(0.0f, -0.0f, 0.0f)});
    }
    for (int k = 0; k < regions.count; ++k) {
        const RegionInstr& in = regions.code[k];
        const vec3 c(in.a);
        if (in.op == RegionOp::Ball)
            for (int i = 0; i < 20; ++i) {
                const vec3 o = i == 0 ? c : c + in.a.w * vec3(unit(rng), unit(rng), unit(rng));
                rays.push_back({o, random_dir(rng)});
            }
        if (in.op == RegionOp::HalfSpace)
            for (int i = 0; i < 20; ++i) {
                const vec3 along = glm::cross(c, random_dir(rng));
                if (!(glm::dot(along, along) > 1e-6f)) continue;
                rays.push_back({origin(), glm::normalize(along)});
                // On the plane, just inside and just outside, heading along it.
                const vec3 on = c * in.a.w;
                rays.push_back({on + c * (float(i % 3) - 1.0f) * 1e-6f, glm::normalize(along)});
            }
    }
    return rays;
}

// The centre ray of every pixel of a w x h frame of the program's camera, and a jittered one.
std::vector<Ray> camera_rays(const marcher::Program& prog, int w, int h) {
    const marcher::Frame frame = marcher::make_frame(prog, {w, h, 1, 0});
    std::vector<Ray> rays;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            rays.push_back(frame.camera.ray(float(x) + 0.5f, float(y) + 0.5f));
            rays.push_back(frame.camera.ray(float(x) + 0.13f, float(y) + 0.71f));
        }
    return rays;
}

RegionInstr leaf(RegionOp op, glm::vec4 a, vec3 axis = vec3(0.0f), float inflate = 0.0f) {
    RegionInstr in;
    in.op = op, in.a = a, in.axis = axis, in.inflate = inflate;
    return in;
}

RayRegions program(std::initializer_list<RegionInstr> code) {
    RayRegions r;
    for (const RegionInstr& in : code) r.code[r.count++] = in;
    return r;
}

RegionInstr op(RegionOp o) {
    return leaf(o, glm::vec4(0.0f));
}

// The SIMD answer for one ray on the CPU's best target.
Interval simd_one(const RayRegions& regions, float eps, const Ray& r) {
    marcher::RayLanes lanes;
    lanes.ox[0] = r.origin.x, lanes.oy[0] = r.origin.y, lanes.oz[0] = r.origin.z;
    lanes.dx[0] = r.dir.x, lanes.dy[0] = r.dir.y, lanes.dz[0] = r.dir.z;
    float lo = 0.0f, hi = 0.0f;
    marcher::simd_ray_intervals(regions, eps, lanes, 1, &lo, &hi);
    return {lo, hi};
}

bool empty(Interval t) {
    return t.lo > t.hi;
}

// The shipped scenes' regions, compiled as the CLI does.
struct ShippedScene {
    std::string name;
    std::unique_ptr<marcher::CompiledProgram> prog;
};

std::vector<ShippedScene> shipped_scenes() {
    std::vector<ShippedScene> out;
    for (const auto& file : test::json_files_in(std::filesystem::path(test::kSourceDir) / "scenes"))
        out.push_back(
            {file.filename().string(), marcher::compile(scene::load_scene(file.string()))});
    return out;
}

} // namespace

TEST_CASE("SIMD clipping equals ray_interval on every shipped scene", "[simd][clip]") {
    test::SimdTargetGuard guard;
    const auto scenes = shipped_scenes();
    REQUIRE(scenes.size() >= 10);
    int clipped = 0;
    for (const ShippedScene& s : scenes) {
        CAPTURE(s.name, s.prog->regions.count);
        clipped += s.prog->regions.count > 0;
        std::vector<Ray> rays = camera_rays(*s.prog, 24, 16);
        const std::vector<Ray> probes = probe_rays(s.prog->regions, 12.0f, 7);
        rays.insert(rays.end(), probes.begin(), probes.end());
        for (const float eps : {marcher::precise_preset().march.eps, 1e-3f})
            check_everywhere(s.prog->regions, eps, rays, s.prog->bvh_nodes, s.prog->bvh_items);
    }
    CHECK(clipped >= 8); // the scenes clip (the others compare the count == 0 answer)
}

TEST_CASE("SIMD clipping of each region op, anchored in closed form", "[simd][clip]") {
    test::SimdTargetGuard guard;
    const Ray down_z{vec3(0.0f), vec3(0, 0, -1)};
    // A unit ball 5 down the ray: [4, 6], widened by the relative slack 1e-5 (1 + 5).
    const RayRegions ball = program({leaf(RegionOp::Ball, {0, 0, -5, 1})});
    const Interval b = simd_one(ball, 0.0f, down_z);
    CHECK_THAT(b.lo, Catch::Matchers::WithinAbs(4.0, 1e-4));
    CHECK_THAT(b.hi, Catch::Matchers::WithinAbs(6.0, 1e-4));
    CHECK(b.lo < 4.0f);
    CHECK(b.hi > 6.0f);
    CHECK(empty(simd_one(ball, 0.0f, {vec3(0.0f), vec3(0, 1, 0)}))); // missed
    // Inside it: from t = 0 (the max(lo, 0)) to about 1.
    const Interval in = simd_one(ball, 0.0f, {vec3(0, 0, -5), vec3(1, 0, 0)});
    CHECK(in.lo == 0.0f);
    CHECK_THAT(in.hi, Catch::Matchers::WithinAbs(1.0, 1e-4));
    // Zero direction: everything inside the ball, nothing outside.
    CHECK(simd_one(ball, 0.0f, {vec3(0, 0, -5), vec3(0.0f)}).hi == kUnbounded);
    CHECK(empty(simd_one(ball, 0.0f, {vec3(0.0f), vec3(0.0f)})));
    // inflate and eps grow it: radius 1.5.
    const RayRegions grown = program({leaf(RegionOp::Ball, {0, 0, -5, 1}, vec3(0.0f), 0.25f)});
    CHECK_THAT(simd_one(grown, 0.25f, down_z).lo, Catch::Matchers::WithinAbs(3.5, 1e-4));

    // A cube [-1, 1]^3 at z = -5; a ray parallel to its x slabs outside them misses.
    const RayRegions box = program({leaf(RegionOp::Box, {-1, -1, -6, 0}, vec3(1, 1, -4))});
    const Interval x = simd_one(box, 0.0f, down_z);
    CHECK_THAT(x.lo, Catch::Matchers::WithinAbs(4.0, 1e-3));
    CHECK_THAT(x.hi, Catch::Matchers::WithinAbs(6.0, 1e-3));
    CHECK(empty(simd_one(box, 0.0f, {vec3(2, 0, 0), vec3(0, 0, -1)})));

    // The half-space y <= 0 from y = 1: entered at 1 going down, never going up; a ray along
    // it clips nothing below the plane and everything above.
    const RayRegions below = program({leaf(RegionOp::HalfSpace, {0, 1, 0, 0})});
    const Interval h = simd_one(below, 0.0f, {vec3(0, 1, 0), vec3(0, -1, 0)});
    CHECK_THAT(h.lo, Catch::Matchers::WithinAbs(1.0, 1e-4));
    CHECK(h.hi == kUnbounded);
    CHECK(empty(simd_one(below, 0.0f, {vec3(0, 1, 0), vec3(0, 1, 0)}))); // only behind: t < 0
    CHECK(simd_one(below, 0.0f, {vec3(0, -1, 0), vec3(1, 0, 0)}).hi == kUnbounded);
    CHECK(empty(simd_one(below, 0.0f, {vec3(0, 1, 0), vec3(1, 0, 0)})));

    // A unit cylinder around the y axis, seen from x = 5: [4, 6]; along its axis outside it,
    // nothing.
    const RayRegions cyl = program({leaf(RegionOp::Cylinder, {0, 0, 0, 1}, vec3(0, 1, 0))});
    const Interval c = simd_one(cyl, 0.0f, {vec3(5, 0, 0), vec3(-1, 0, 0)});
    CHECK_THAT(c.lo, Catch::Matchers::WithinAbs(4.0, 1e-4));
    CHECK_THAT(c.hi, Catch::Matchers::WithinAbs(6.0, 1e-4));
    CHECK(empty(simd_one(cyl, 0.0f, {vec3(5, 0, 0), vec3(0, 1, 0)})));

    // Unions are hulls, an empty operand left out; intersections meet.
    const RegionInstr near = leaf(RegionOp::Ball, {0, 0, -5, 1});
    const RegionInstr far = leaf(RegionOp::Ball, {0, 0, -20, 1});
    const RegionInstr aside = leaf(RegionOp::Ball, {9, 0, -5, 1});
    const Interval hull = simd_one(program({near, far, op(RegionOp::Union)}), 0.0f, down_z);
    CHECK_THAT(hull.lo, Catch::Matchers::WithinAbs(4.0, 1e-3));
    CHECK_THAT(hull.hi, Catch::Matchers::WithinAbs(21.0, 1e-3));
    const Interval one = simd_one(program({aside, near, op(RegionOp::Union)}), 0.0f, down_z);
    CHECK_THAT(one.lo, Catch::Matchers::WithinAbs(4.0, 1e-4));
    CHECK_THAT(one.hi, Catch::Matchers::WithinAbs(6.0, 1e-4));
    CHECK(empty(simd_one(program({near, far, op(RegionOp::Intersection)}), 0.0f, down_z)));
    const Interval both = simd_one(program({near, below.code[0], op(RegionOp::Intersection)}), 0.0f,
                                   {vec3(0, 1, -5), vec3(0, -1, 0)});
    CHECK_THAT(both.lo, Catch::Matchers::WithinAbs(1.0, 1e-4));
    CHECK_THAT(both.hi, Catch::Matchers::WithinAbs(2.0, 1e-4));

    // And every program above and deeper combinations, bit for bit on many rays.
    const RegionInstr box0 = box.code[0], cyl0 = leaf(RegionOp::Cylinder, {1, 0, -3, 0.5f},
                                                      glm::normalize(vec3(1, 2, 0.5f)), 0.1f);
    const RegionInstr tilted =
        leaf(RegionOp::HalfSpace, glm::vec4(glm::normalize(vec3(1, 1, 0)), -0.5f), vec3(0), 0.2f);
    const RegionInstr U = op(RegionOp::Union), I = op(RegionOp::Intersection);
    const RayRegions programs[] = {
        ball,
        grown,
        box,
        below,
        cyl,
        program({cyl0}),
        program({tilted}),
        program({near, far, U}),
        program({aside, near, U}),
        program({near, aside, U}), // the empty operand second
        program({aside, aside, U}),
        program({near, far, I}),
        program({near, below.code[0], I}),
        program({near, far, U, box0, I, cyl0, tilted, I, U}),
        program({box0, near, aside, far, U, U, I, below.code[0], U}),
        program({near, near, near, U, U}),
    };
    for (const RayRegions& p : programs) {
        const std::vector<Ray> rays = probe_rays(p, 8.0f, 3);
        for (const float eps : {0.0f, 1e-5f, 0.05f}) check_everywhere(p, eps, rays);
    }
}

TEST_CASE("SIMD clipping answers ray_interval's uniform cases", "[simd][clip]") {
    test::SimdTargetGuard guard;
    const RegionInstr ball = leaf(RegionOp::Ball, {0, 0, -5, 1});
    const RegionInstr U = op(RegionOp::Union);
    RegionInstr hierarchy = op(RegionOp::Hierarchy);
    const RayRegions cases[] = {
        RayRegions{},       // count 0: no clipping
        program({U}),       // a union without operands
        program({ball, U}), // with one
        program({ball, op(RegionOp::Intersection)}),
        program({ball, hierarchy, U}),     // a hierarchy, and none given
        program({ball, ball, U, U, ball}), // short after a first full union
    };
    const std::vector<Ray> rays = probe_rays(program({ball}), 8.0f, 5);
    for (const RayRegions& p : cases) {
        check_everywhere(p, 1e-5f, rays);
        const Interval t = simd_one(p, 1e-5f, {vec3(0.0f), vec3(0, 0, -1)});
        CHECK(t.lo == 0.0f);
        CHECK(t.hi == kUnbounded);
    }
}

TEST_CASE("SIMD clipping through the top-level hierarchy, or the box fallback, equals the scalar",
          "[simd][clip][bvh]") {
    test::SimdTargetGuard guard;
    // 80 spheres of random radii in a slab, a plane below and an infinite cylinder: too many
    // for the region program, so the regions are the hierarchy's balls joined with the plane's
    // half-space and the cylinder's own region (ray_clip.h).
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> xz(-10.0f, 10.0f), y(-1.0f, 1.0f), r(0.1f, 0.6f);
    std::string surfaces = R"([{"type": "plane", "normal": [0, 1, 0], "offset": -3, )"
                           R"("material": "white"}, {"type": "infinite_cylinder", )"
                           R"("radius": 0.5, "material": "white", "transform": )"
                           R"({"translate": [12, 0, 0]}})";
    for (int i = 0; i < 80; ++i)
        surfaces += R"(, {"type": "sphere", "radius": )" + std::to_string(r(rng)) +
                    R"(, "material": "white", "transform": {"translate": [)" +
                    std::to_string(xz(rng)) + ", " + std::to_string(y(rng)) + ", " +
                    std::to_string(xz(rng)) + "]}}";
    std::string text = test::scene_json(surfaces + "]");
    const std::string from = R"("lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90)";
    text.replace(text.find(from), from.size(),
                 R"("lookfrom": [0, 12, 20], "lookat": [0, 0, 0], "vfov": 60)");
    const auto prog = test::compile_text(text);
    REQUIRE(prog->options.clip);
    int hierarchies = 0, cylinders = 0;
    for (int i = 0; i < prog->regions.count; ++i) {
        hierarchies += prog->regions.code[i].op == RegionOp::Hierarchy;
        cylinders += prog->regions.code[i].op == RegionOp::Cylinder;
    }
    REQUIRE(hierarchies == 1);
    REQUIRE(cylinders == 1);
    std::vector<Ray> rays = camera_rays(*prog, 32, 24);
    const std::vector<Ray> probes = probe_rays(prog->regions, 12.0f, 9);
    rays.insert(rays.end(), probes.begin(), probes.end());
    // Rays aimed at the balls, from inside some of them too.
    for (int i = 0; i < prog->bvh_item_count; ++i) {
        const glm::vec4 b = prog->bvh_items[i].ball;
        if (!std::isfinite(b.w)) continue;
        const vec3 o(xz(rng), 4.0f, xz(rng));
        rays.push_back({o, glm::normalize(vec3(b) - o)});
        rays.push_back({vec3(b), random_dir(rng)});
    }
    int met = 0;
    for (const Ray& ray : rays)
        met += !empty(
            marcher::ray_interval(prog->regions, 1e-5f, ray, prog->bvh_nodes, prog->bvh_items));
    CHECK(met > int(rays.size()) / 4); // not only misses
    for (const float eps : {1e-5f, 0.02f})
        check_everywhere(prog->regions, eps, rays, prog->bvh_nodes, prog->bvh_items);
    // Without the hierarchy, the fallback is the box around the balls (a Box region).
    const auto boxed = marcher::compile(scene::parse_scene(text, "test.json"), {.bvh = false});
    REQUIRE(boxed->options.clip);
    int boxes = 0;
    for (int i = 0; i < boxed->regions.count; ++i)
        boxes += boxed->regions.code[i].op == RegionOp::Box;
    REQUIRE(boxes == 1);
    check_everywhere(boxed->regions, 1e-5f, rays);
}

// A negative control: the comparison is not vacuous. Against a reference whose balls are one
// ulp larger (as a changed rounding slack would move them, or less), it finds differences on
// every target, where ray_interval itself gives none.
TEST_CASE("the SIMD clipping comparison sees a one-ulp change", "[simd][clip]") {
    test::SimdTargetGuard guard;
    const Reference nudged = [](const RayRegions& r, float eps, const Ray& ray,
                                const marcher::BvhNode* nodes, const marcher::BvhItem* items) {
        RayRegions wider = r;
        for (int i = 0; i < wider.count; ++i)
            if (wider.code[i].op == RegionOp::Ball)
                wider.code[i].a.w = std::nextafter(wider.code[i].a.w, 1e30f);
        return marcher::ray_interval(wider, eps, ray, nodes, items);
    };
    const auto s = marcher::compile(scene::load_scene(
        (std::filesystem::path(test::kSourceDir) / "scenes/spheres.json").string()));
    REQUIRE(s->regions.count > 0);
    const std::vector<Ray> rays = camera_rays(*s, 24, 16);
    for (const std::string& target : marcher::simd_available_targets()) {
        CAPTURE(target);
        const int wrong = mismatches(s->regions, 1e-5f, rays, 64, target, s->bvh_nodes,
                                     s->bvh_items, nudged, false);
        CHECK(wrong > int(rays.size()) / 100);
        CHECK(mismatches(s->regions, 1e-5f, rays, 64, target, s->bvh_nodes, s->bvh_items) == 0);
    }
}
