// experiments/validate/ray_rounding.h: the first-order depth shift against exact intersections
// of perturbed rays (a plane and a sphere, solved in double by hand), float spacings against
// std::nextafter, and the per-pixel rounding against what the marcher renders: its depths on a
// grazing ground plane are those of the ray that the rounding describes, not of the double ray.
#include "experiments/validate/ray_rounding.h"

#include "image/aov_image.h"
#include "marcher/compile.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using Catch::Matchers::WithinRel;

namespace {

// The depth at which the ray o + t d meets the plane n . p = k (d need not be unit).
double plane_depth(glm::dvec3 o, glm::dvec3 d, glm::dvec3 n, double k) {
    return (k - glm::dot(n, o)) / glm::dot(n, d);
}

// The nearer root of |o + t d - c| = r (d need not be unit).
double sphere_depth(glm::dvec3 o, glm::dvec3 d, glm::dvec3 c, double r) {
    const glm::dvec3 oc = o - c;
    const double a = glm::dot(d, d), b = glm::dot(oc, d), q = glm::dot(oc, oc) - r * r;
    return (-b - std::sqrt(b * b - a * q)) / a;
}

} // namespace

TEST_CASE("depth shift is the first-order change of a plane hit under a perturbed ray",
          "[validate]") {
    // A tilted plane met at grazing incidence (n . dir about -0.0024) 450 units away; the ray
    // moved by a few float ulps, as rounding to float moves it.
    const glm::dvec3 n = glm::normalize(glm::dvec3(0.2, 1.0, -0.1));
    const double k = 0.25;
    const glm::dvec3 o(0.3, 1.5, 2.0);
    validate::RayRounding r;
    r.dir = glm::normalize(glm::dvec3(1.0, -0.1975, 0.05));
    r.delta_origin = {1e-7, -2e-7, 5e-8};
    r.delta_dir = {3e-8, 6e-8, -4e-8};
    const double facing = glm::dot(n, r.dir), t = plane_depth(o, r.dir, n, k);
    CAPTURE(facing, t);
    REQUIRE(std::abs(facing) < 0.01);
    REQUIRE(t > 100.0);

    const double exact =
        plane_depth(o + r.delta_origin, r.dir + r.delta_dir, n, k) - t; // the true change
    const auto shift = validate::depth_shift(r, n, t);
    REQUIRE(shift);
    CAPTURE(exact, *shift);
    // Hundreds of float spacings at t: the rounding matters...
    CHECK(std::abs(exact) > 100.0 * validate::float_spacing(t));
    // ...and the first order leaves the second: the relative change of n . dir.
    const double second_order = std::abs(glm::dot(n, r.delta_dir) / facing);
    CHECK(std::abs(exact - *shift) <= 2.0 * second_order * std::abs(exact));
    CHECK_THAT(*shift, WithinRel(exact, 1e-4));

    // The normal's length and sign do not matter.
    const auto flipped = validate::depth_shift(r, -3.0 * n, t);
    REQUIRE(flipped);
    CHECK_THAT(*flipped, WithinRel(*shift, 1e-12));

    // No first-order answer for a zero normal or a ray along the surface.
    CHECK_FALSE(validate::depth_shift(r, glm::dvec3(0.0), t));
    validate::RayRounding along = r;
    along.dir = {1.0, 0.0, 0.0};
    CHECK_FALSE(validate::depth_shift(along, {0.0, 1.0, 0.0}, t));
}

TEST_CASE("depth shift on a sphere is its tangent plane's, to first order", "[validate]") {
    // A sphere of radius 2 at (0, 0, -10), met off-centre (n . dir about -0.3).
    const glm::dvec3 c(0.0, 0.0, -10.0), o(0.0);
    const double radius = 2.0;
    validate::RayRounding r;
    r.dir = glm::normalize(glm::dvec3(0.18, 0.02, -1.0));
    r.delta_origin = {-4e-8, 1e-7, 0.0};
    r.delta_dir = {-5e-8, 2e-8, 3e-8};
    const double t = sphere_depth(o, r.dir, c, radius);
    const glm::dvec3 n = (o + t * r.dir - c) / radius;
    CAPTURE(t, glm::dot(n, r.dir));
    REQUIRE(std::abs(glm::dot(n, r.dir)) < 0.5);

    const double exact = sphere_depth(o + r.delta_origin, r.dir + r.delta_dir, c, radius) - t;
    const auto shift = validate::depth_shift(r, n, t);
    REQUIRE(shift);
    CAPTURE(exact, *shift);
    CHECK_THAT(*shift, WithinRel(exact, 1e-4));
}

TEST_CASE("float spacing is the distance to the next float up, within the binade", "[validate]") {
    for (const float z : {1.0f, 0.75f, 3.0f, 1e4f, 523.25f, 1e-3f, 1e10f}) {
        CAPTURE(z);
        CHECK(validate::float_spacing(z) == double(std::nextafter(z, 2.0f * z) - z));
        CHECK(validate::float_spacing(-z) == validate::float_spacing(z));
    }
    CHECK(validate::float_spacing(1e4) == 0x1p-10);  // 1e4 in [2^13, 2^14)
    CHECK(validate::float_spacing(0.0) == 0x1p-149); // guarded: the subnormals' spacing
    CHECK(validate::float_spacing(1e-40) == 0x1p-149);
}

TEST_CASE("ray rounding describes the ray the marcher renders, not the double one", "[validate]") {
    // A ground plane seen from 1 above, looking 1.15 degrees down: the rows just below the
    // horizon meet it hundreds of units away, at a few milliradians.
    const auto s = scene::parse_scene(
        R"({"camera": {"lookfrom": [0, 1, 0], "lookat": [100, -1, 0], "vfov": 10},
        "image": {"width": 64, "height": 32}, "background": {"type": "sky"},
        "materials": {"m": {"type": "normals"}},
        "surfaces": [{"type": "plane", "normal": [0, 1, 0], "offset": 0, "material": "m"}]})",
        "grazing.json");
    const int w = 64, h = 32;
    const auto rounding = validate::ray_rounding(s, w, h);
    REQUIRE(rounding.size() == size_t(w * h));

    const marcher::Preset preset = marcher::precise_preset();
    const auto prog = marcher::compile(s, preset.compile);
    image::AovImage img(w, h, true);
    marcher::render_cpu(*prog, preset.march, {w, h, 1, 0}, image::view_of(img));

    const glm::dvec3 origin(0.0, 1.0, 0.0), up(0.0, 1.0, 0.0);
    double own_worst = 0.0, double_worst = 0.0, rounded_worst = 0.0;
    int hits = 0;
    for (size_t i = 0; i < rounding.size(); ++i) {
        const validate::RayRounding& r = rounding[i];
        // The float ray it describes: float components, unit to float precision.
        const glm::dvec3 dir = r.dir + r.delta_dir;
        for (int c = 0; c < 3; ++c) CHECK(dir[c] == double(float(dir[c])));
        CHECK(std::abs(glm::length(dir) - 1.0) < 3e-7);
        CHECK(glm::length(r.delta_origin) == 0.0); // the scene's lookfrom is a float already
        if (img.mask[i] < 0.5f) continue;
        ++hits;
        const double z = img.z[i], spacing = validate::float_spacing(z);
        const double own = plane_depth(origin + r.delta_origin, dir, up, 0.0);
        const double exact = plane_depth(origin, r.dir, up, 0.0);
        // The double ray's own rounding to float, which a careless rounding would describe.
        const glm::dvec3 rounded(glm::vec3(r.dir));
        own_worst = std::max(own_worst, std::abs(z - own) / spacing);
        double_worst = std::max(double_worst, std::abs(z - exact) / spacing);
        rounded_worst =
            std::max(rounded_worst, std::abs(z - plane_depth(origin, rounded, up, 0.0)) / spacing);
    }
    CAPTURE(hits, own_worst, double_worst, rounded_worst);
    REQUIRE(hits > w * h / 4);
    CHECK(own_worst <= 2.0);     // the marcher is float-exact on the ray described
    CHECK(double_worst >= 20.0); // and the rounding is what separates it from the double ray
    CHECK(rounded_worst >= 5.0); // which is not merely the double ray rounded to float
}
