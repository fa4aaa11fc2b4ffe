// experiments/validate/compare.h: statistics on synthetic images with known answers.
#include "experiments/validate/compare.h"
#include "experiments/validate/report.h"
#include "scenes/loader.h"

#include <catch2/catch.hpp>

#include <cmath>

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// A w x h image where every pixel hits at depth 2 facing +z, in mid grey.
image::AovImage flat_hits(int w, int h) {
    image::AovImage img(w, h, true);
    for (size_t i = 0; i < img.pixels(); ++i) {
        img.rgb[3 * i] = img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = 0.5f;
        img.z[i] = 2.0f, img.mask[i] = 1.0f, img.normal[3 * i + 2] = 1.0f, img.id[i] = 0.0f;
    }
    return img;
}

} // namespace

TEST_CASE("spread gives median, nearest-rank p99 and max", "[validate]") {
    std::vector<double> v;
    for (int i = 1; i <= 200; ++i) v.push_back(i);
    const auto s = validate::spread(v);
    CHECK(s.median == 100.5);
    CHECK(s.p99 == 198.0); // ceil(0.99 * 200) = 198th value
    CHECK(s.max == 200.0);
    CHECK(validate::spread({}).max == 0.0);
    CHECK(validate::spread({7.0}).p99 == 7.0);
}

TEST_CASE("identical renders compare as equal", "[validate]") {
    const auto a = flat_hits(10, 10);
    const auto c = validate::compare(a, a, 1.0);
    CHECK(c.only_a == 0);
    CHECK(c.only_b == 0);
    CHECK(c.both == 100);
    CHECK(c.dz.max == 0.0);
    CHECK(c.normal_deg.max == 0.0);
    CHECK(std::isinf(c.psnr));
}

TEST_CASE("mask, depth, normal and colour differences are counted exactly", "[validate]") {
    auto a = flat_hits(10, 10), b = flat_hits(10, 10);
    // 3 pixels only in a, 2 only in b.
    for (int i : {0, 1, 2}) b.mask[size_t(i)] = 0.0f;
    for (int i : {3, 4}) a.mask[size_t(i)] = 0.0f;
    // Depth: pixel 10 off by 0.5, the rest of the common hits (95 - 1) exact.
    b.z[10] = 2.5f;
    // Normal: pixel 20 tilted by 30 degrees.
    b.normal[3 * 20 + 1] = std::sin(glm::radians(30.0f)),
                      b.normal[3 * 20 + 2] = std::cos(glm::radians(30.0f));
    // Colour: every channel off by 0.1 in a -> MSE 0.01 -> PSNR 20 dB.
    for (float& v : b.rgb) v += 0.1f;
    const auto c = validate::compare(a, b, 4.0);
    CHECK(c.only_a == 3);
    CHECK(c.only_b == 2);
    CHECK(c.both == 95);
    CHECK_THAT(c.mask_disagreement_percent(), WithinAbs(5.0, 1e-12));
    CHECK(c.dz.max == 0.5);
    CHECK(c.dz.median == 0.0);
    CHECK(c.dz_relative.max == 0.125);
    CHECK_THAT(c.normal_deg.max, WithinAbs(30.0, 1e-4));
    CHECK_THAT(c.psnr, WithinAbs(20.0, 1e-3));
}

TEST_CASE("both hits on different surfaces are counted apart, out of the depth statistics",
          "[validate]") {
    // a sees surface 0 everywhere at depth 2 facing +z. b: pixel 0 missed (one-sided), pixels
    // 10..14 on surface 1 at depth 5 facing +x (another surface behind: 90 degrees, |dZ| 3),
    // pixel 20 on surface 0 but 0.25 deeper. So 99 common hits, 5 on different surfaces, and
    // over the 94 on the same surface the only depth error is pixel 20's.
    auto a = flat_hits(10, 10), b = flat_hits(10, 10);
    b.mask[0] = 0.0f;
    for (size_t i = 10; i < 15; ++i) {
        b.id[i] = 1.0f, b.z[i] = 5.0f;
        b.normal[3 * i] = 1.0f, b.normal[3 * i + 2] = 0.0f;
    }
    b.z[20] = 2.25f;
    const auto c = validate::compare(a, b, 2.0);
    CHECK(c.only_a == 1);
    CHECK(c.only_b == 0);
    CHECK(c.both == 99);
    CHECK(c.different_surface == 5);
    CHECK(c.same_surface() == 94);
    CHECK_THAT(c.different_surface_percent(), WithinAbs(5.0, 1e-12));
    CHECK_THAT(c.mask_disagreement_percent(), WithinAbs(1.0, 1e-12)); // the mask is not the id
    CHECK(c.dz.max == 0.25);                                          // not 3: those are apart
    CHECK(c.dz_relative.max == 0.125);
    CHECK(c.normal_deg.max == 0.0); // not 90
    const auto j = c.to_json();
    CHECK(j.at("different_surface") == 5);
    CHECK(j.at("same_surface_hits") == 94);

    // --max-id-percent judges them; the mask limit does not see them.
    validate::Thresholds t;
    t.max_id_percent = 4.0;
    t.max_mask_percent = 1.0;
    CHECK(t.judging(c) == std::vector<std::string>{"max_mask_percent", "max_id_percent"});
    const auto f = t.failures(c);
    REQUIRE(f.size() == 1);
    CHECK(f[0] == "different-surface hits 5 % > 4 %");
    t.max_id_percent = 5.0;
    CHECK(t.failures(c).empty());
}

TEST_CASE("scene extent is the diagonal of the bounded primitives' box", "[validate]") {
    // A unit sphere at the origin and a box of half extents 1 at x = 4: the box spans
    // [-1, 5] x [-1, 1] x [-1, 1]; the plane is unbounded and ignored.
    const auto s =
        scene::parse_scene(R"({"camera": {"lookfrom": [0,0,5], "lookat": [0,0,0], "vfov": 40},
        "image": {"width": 8, "height": 8}, "materials": {"m": {"type": "normals"}},
        "surfaces": [{"type": "sphere", "radius": 1, "material": "m"},
                     {"type": "box", "half_extents": [1, 1, 1], "material": "m", "transform": {"translate": [4, 0, 0]}},
                     {"type": "plane", "material": "m"}]})",
                           "extent.json");
    CHECK_THAT(validate::scene_extent(s), WithinRel(std::sqrt(36.0 + 4.0 + 4.0), 1e-12));

    // Inside CSG: an infinite cylinder cut by a box counts by the box alone; a difference's
    // subtracted sphere (radius 0.5 at y = 3, scaled by 2 with its parent) counts too.
    const auto csg = scene::parse_scene(
        R"({"camera": {"lookfrom": [0,0,9], "lookat": [0,0,0], "vfov": 40},
        "image": {"width": 8, "height": 8}, "materials": {"m": {"type": "normals"}},
        "surfaces": [{"type": "intersection", "material": "m", "children": [
                        {"type": "infinite_cylinder", "radius": 0.5},
                        {"type": "box", "half_extents": [1, 1, 1]}]},
                     {"type": "difference", "material": "m", "transform": {"scale": 2},
                      "children": [{"type": "box", "half_extents": [0.5, 0.5, 0.5]},
                                   {"type": "sphere", "radius": 0.5, "transform": {"translate": [0, 1.5, 0]}}]},
                     {"type": "infinite_cylinder", "radius": 1, "material": "m"}]})",
        "extent_csg.json");
    // Boxes [-1, 1]^3, [-1, 1]^3 (the scaled box) and [-1, 1] x [2, 4] x [-1, 1] (the sphere):
    // [-1, 1] x [-1, 4] x [-1, 1].
    CHECK_THAT(validate::scene_extent(csg), WithinRel(std::sqrt(4.0 + 25.0 + 4.0), 1e-12));

    // Unbounded surfaces alone: extent 1.
    const auto planes = scene::parse_scene(
        R"({"camera": {"lookfrom": [0,1,5], "lookat": [0,0,0], "vfov": 40},
        "image": {"width": 8, "height": 8}, "materials": {"m": {"type": "normals"}},
        "surfaces": [{"type": "plane", "material": "m"}, {"type": "infinite_cylinder", "radius": 1, "material": "m"}]})",
        "extent_planes.json");
    CHECK(validate::scene_extent(planes) == 1.0);
}

TEST_CASE("a tessellated renderer's depth bound counts the common hits it explains", "[validate]") {
    auto a = flat_hits(10, 10), b = flat_hits(10, 10);
    b.mask[0] = 0.0f; // 99 common hits
    std::vector<float> bound(b.pixels(), 0.01f);
    for (int i = 1; i <= 4; ++i) b.z[size_t(i)] = 2.02f;       // beyond the bound
    for (int i = 5; i <= 9; ++i) b.z[size_t(i)] = 2.0095f;     // within it
    const std::vector<float> tessellation(b.pixels(), 0.004f); // its part of the bound
    const auto c = validate::compare(a, b, 2.0, bound, tessellation);
    REQUIRE(c.within_bound_percent);
    CHECK_THAT(*c.within_bound_percent, WithinAbs(100.0 * 95.0 / 99.0, 1e-9));
    CHECK_THAT(c.bound_relative.p99, WithinRel(0.005, 1e-6));
    CHECK_THAT(c.tessellation_relative.p99, WithinRel(0.002, 1e-6));
    CHECK_FALSE(validate::compare(a, b, 2.0).within_bound_percent); // exact renderers: none
    CHECK_THROWS_AS(validate::compare(a, b, 2.0, std::vector<float>(3)), std::invalid_argument);

    // The thresholds judge such a pair by mask and bound only: its dZ is the meshes'.
    validate::Thresholds t;
    t.max_dz_p99_relative = 1e-6;
    t.min_within_bound_percent = 99.0;
    const auto f = t.failures(c);
    REQUIRE(f.size() == 1);
    CHECK(f[0] == "same-surface hits within the tessellation bound 95.96 % < 99 %");
    t.min_within_bound_percent = 95.0;
    CHECK(t.failures(c).empty());
    CHECK(t.failures(validate::compare(a, b, 2.0)).size() == 1); // exact: the dZ limit applies
}

TEST_CASE("with no common hits, depth and normal statistics are absent, not zero", "[validate]") {
    // Everything behind the camera: both renderers miss every pixel.
    image::AovImage a(4, 4, true), b(4, 4, true);
    const auto c = validate::compare(a, b, 1.0);
    CHECK(c.both == 0);
    CHECK_FALSE(c.measured());
    const auto j = c.to_json();
    CHECK(j.at("dz").is_null());
    CHECK(j.at("dz_relative").is_null());
    CHECK(j.at("normal_deg").is_null());
    CHECK(j.at("common_hits") == 0);

    // Blender's pair with no same-surface hits: no in-bound share (not 100 %), still tessellated.
    const std::vector<float> bound(b.pixels(), 0.01f);
    const auto meshes = validate::compare(a, b, 1.0, bound, bound);
    CHECK(meshes.tessellated);
    CHECK_FALSE(meshes.within_bound_percent);
    CHECK(meshes.to_json().at("within_bound_percent").is_null());
    CHECK(meshes.to_json().at("bound_relative").is_null());

    // The floors judge nothing there: no limit applies, none fails.
    const auto t = validate::Thresholds::floors();
    CHECK(t.judging(c).empty());
    CHECK(t.failures(c).empty());
    CHECK(validate::judge_pair("marcher", "embree", c, t).verdict() ==
          "not judged (no common hits)");

    // One renderer hits where the other does not: the mask limit fails it, and so judges it.
    const auto hits = flat_hits(4, 4);
    const auto one_sided = validate::compare(hits, b, 1.0);
    CHECK(one_sided.both == 0);
    const auto p = validate::judge_pair("marcher", "embree", one_sided, t);
    CHECK(p.judged_by == std::vector<std::string>{"max_mask_percent"});
    CHECK(p.verdict() == "fail");
    REQUIRE(p.failures.size() == 1);
    CHECK(p.failures[0] == "mask disagreement 100 % > 0.1 %");
    validate::Thresholds loose;
    loose.max_mask_percent = 100.0; // met, but over no common hit: not a pass
    CHECK(validate::judge_pair("marcher", "embree", one_sided, loose).verdict() ==
          "not judged (no common hits)");
}

TEST_CASE("less the shift its ray's rounding explains, a's depths on a grazing plane are within "
          "float spacings of b's",
          "[validate]") {
    // 100 pixels of a ground plane y = 0 seen from y = 2 at elevations of 2 to 4 milliradians
    // (t in [512, 1024): one float spacing, 2^-14). b holds each double ray's exact depth
    // rounded to float; a holds the exact depth of that ray perturbed by a few float ulps, as
    // the marcher's float ray is, rounded to float. So a is exact on its own ray.
    const int n = 100;
    image::AovImage a = flat_hits(n, 1), b = flat_hits(n, 1);
    std::vector<validate::RayRounding> rounding(static_cast<size_t>(n));
    const glm::dvec3 origin(0.0, 2.0, 0.0), up(0.0, 1.0, 0.0);
    const auto depth = [&](glm::dvec3 o, glm::dvec3 d) {
        return -glm::dot(up, o) / glm::dot(up, d);
    };
    for (int i = 0; i < n; ++i) {
        validate::RayRounding& r = rounding[size_t(i)];
        const double elevation = 0.0021 + 0.0017 * i / n;
        r.dir = glm::normalize(glm::dvec3(1.0, -elevation, 0.1 * i / n));
        r.delta_origin = {1e-7, (i % 3 - 1) * 2e-7, 0.0};
        r.delta_dir = {2e-8, (i % 2 ? 1.0 : -1.0) * 1.5e-8, -1e-8};
        b.z[size_t(i)] = float(depth(origin, r.dir));
        a.z[size_t(i)] = float(depth(origin + r.delta_origin, r.dir + r.delta_dir));
        for (image::AovImage* img : {&a, &b}) {
            img->normal[3 * size_t(i) + 1] = 1.0f, img->normal[3 * size_t(i) + 2] = 0.0f;
        }
    }
    const double spacing = 0x1p-14, extent = 4.0;
    const auto c = validate::compare(a, b, extent, {}, {}, rounding);
    CAPTURE(c.dz.median, c.dz.max, c.dz_ulps.median, c.dz_ulps.max);
    REQUIRE(c.ray_measured());
    CHECK(c.ray_shifted == n);
    CHECK(c.dz.median > 20.0 * spacing); // raw: tens of spacings apart
    // Less the shift: the two roundings to float alone, half a spacing each.
    CHECK(c.dz_ulps.max <= 1.0 + 1e-3);
    CHECK(c.dz_ray_relative.max <= (1.0 + 1e-3) * spacing / extent);
    const auto j = c.to_json();
    CHECK(j.at("ray_rounding") == true);
    CHECK(j.at("dz_ulps").at("p99") == c.dz_ulps.p99);
    CHECK(j.at("dz_ray_relative").at("max") == c.dz_ray_relative.max);

    // A marcher that is off on its own ray shows: two pixels 8 spacings deeper than exact set
    // the p99 (the 99th of 100 values), and --max-dz-ulps-p99 judges it.
    a.z[10] += float(8.0 * spacing), a.z[70] += float(8.0 * spacing);
    const auto off = validate::compare(a, b, extent, {}, {}, rounding);
    CHECK(off.dz_ulps.p99 >= 7.0);
    CHECK(off.dz_ulps.p99 <= 9.0);
    validate::Thresholds t;
    t.max_dz_ulps_p99 = 4.0;
    CHECK(t.judging(off) == std::vector<std::string>{"max_dz_ulps_p99"});
    const auto f = t.failures(off);
    REQUIRE(f.size() == 1);
    CHECK_THAT(f[0], Catch::Matchers::StartsWith("p99 |dZ - ray shift| ") &&
                         Catch::Matchers::EndsWith(" ulps > 4 ulps"));
    t.max_dz_ulps_p99 = 10.0;
    CHECK(t.failures(off).empty());

    // Without the rounding (a pair of references): absent, and not judged by that limit.
    const auto plain = validate::compare(a, b, extent);
    CHECK_FALSE(plain.ray_rounding);
    CHECK(plain.to_json().at("dz_ulps").is_null());
    CHECK(plain.to_json().at("dz_ray_relative").is_null());
    CHECK(t.judging(plain).empty());

    // A hit whose normal from b is zero has no shift and is left out; a rounding of another
    // size is refused.
    b.normal[3 * 5 + 1] = 0.0f;
    CHECK(validate::compare(a, b, extent, {}, {}, rounding).ray_shifted == n - 1);
    CHECK_THROWS_AS(validate::compare(a, b, extent, {}, {}, {validate::RayRounding{}}),
                    std::invalid_argument);
}
