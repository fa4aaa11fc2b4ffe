// Tests of the isosurface mode of reference/povray/sdl_writer.h: the written functions as text
// (folds, transforms, containers, refusals), then what POV-Ray's root finder makes of them
// (povray on PATH; those cases pass with a warning where it is not installed): depths worked
// out by hand, isosurfaces against POV-Ray's own exact objects on analytic scenes, and against
// the marcher where no exact form exists (smooth blends, the perturbed sphere).
#include "reference/common/run_program.h"
#include "reference/povray/render_povray.h"
#include "reference/povray/sdl_writer.h"

#include "experiments/validate/compare.h"
#include "marcher/compile.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"
#include "tests/support/external_program.h"
#include "tests/support/sdl_text.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using reference::povray::PovrayOptions;
using reference::povray::SdlOptions;
using reference::povray::to_sdl;
using reference::povray::Unsupported;
using Geometry = SdlOptions::Geometry;
using test::vector_after;

const std::string kSourceDir = test::kSourceDir;

scene::Scene parse(const std::string& surfaces, int width = 8, int height = 8) {
    return scene::parse_scene(R"({
      "camera": {"lookfrom": [0, 0, 5], "lookat": [0, 0, 0], "vfov": 30},
      "image": {"width": )" + std::to_string(width) +
                                  R"(, "height": )" + std::to_string(height) + R"(},
      "background": {"type": "constant", "color": [0, 0, 0]},
      "materials": {
        "white": {"type": "flat", "color": [1, 1, 1]},
        "grey": {"type": "flat", "color": [0.5, 0.5, 0.5]},
        "n": {"type": "normals"}
      },
      "surfaces": )" + surfaces + "}",
                              "test.json");
}

std::string sdl(const std::string& surfaces, Geometry g = Geometry::Analytic) {
    return to_sdl(parse(surfaces), {.trace_file = "", .geometry = g});
}

bool have_povray() {
    return test::have_program("povray");
}

struct PovRun {
    image::AovImage img;
    double seconds = 0.0;
    std::string log;
};
PovRun render_pov(const scene::Scene& s, Geometry g) {
    PovRun r;
    r.img = image::AovImage(s.image.width, s.image.height, true);
    PovrayOptions opt;
    opt.max_distance = 100.0; // the marcher's t_max, as the validation does
    opt.geometry = g;
    const auto st = reference::povray::render_povray(s, r.img, opt);
    r.seconds = st.seconds, r.log = st.log;
    return r;
}

image::AovImage render_marcher(const scene::Scene& s) {
    image::AovImage img(s.image.width, s.image.height, true);
    marcher::render_cpu(*marcher::compile(s), marcher::precise_preset().march, s.image,
                        image::view_of(img));
    return img;
}

scene::Scene scene_file(const std::string& path, int width) {
    scene::Scene s = scene::load_scene(kSourceDir + "/" + path);
    s.image.height = std::max(1, int(std::lround(double(width) * s.image.height / s.image.width)));
    s.image.width = width, s.image.spp = 1;
    return s;
}

// The text between `open` (after its first occurrence past `from`) and the next `close`.
std::string between(const std::string& text, size_t from, const std::string& open,
                    const std::string& close) {
    const size_t a = text.find(open, from);
    REQUIRE(a != std::string::npos);
    const size_t b = text.find(close, a + open.size());
    REQUIRE(b != std::string::npos);
    return text.substr(a + open.size(), b - a - open.size());
}

// Runs POV-Ray on the scene in isosurface mode (no trace loop) with `probe` appended, where ML_G is
// surface i's isosurface function and ML_Lo, ML_Hi its container's corners; returns the numbers the
// probe writes to "probe.txt".
std::vector<double> run_probe(const scene::Scene& s, size_t i, const std::string& probe) {
    std::string sdl = to_sdl(s, {.trace_file = "", .geometry = Geometry::Isosurface});
    const size_t at = sdl.find("#declare ML_Surface" + std::to_string(i) + " =\n  isosurface");
    REQUIRE(at != std::string::npos);
    const std::string body = between(sdl, at, "function { ", " }\n");
    const std::string box = between(sdl, at, "box { ", " }");
    sdl += "#declare ML_G = function(x, y, z) { " + body +
           " }\n#declare ML_Lo = " + box.substr(0, box.find(">, ") + 1) +
           ";\n#declare ML_Hi = " + box.substr(box.find(">, ") + 3) +
           ";\n#fopen ML_Out \"probe.txt\" write\n" + probe + "#fclose ML_Out\n";
    const test::TempDir dir;
    std::ofstream(dir.file("scene.pov")) << sdl;
    reference::povray::run_povray({.workdir = dir.path().string(),
                                   .scene_file = "scene.pov",
                                   .image_file = "image.png",
                                   .width = 1,
                                   .height = 1},
                                  {});
    std::vector<double> values;
    std::ifstream in(dir.file("probe.txt"));
    for (double v; in >> v;) values.push_back(v);
    return values;
}

// Each surface's function at its points, evaluated by POV-Ray in one run.
std::vector<double> values_at(const scene::Scene& s,
                              const std::vector<std::vector<glm::dvec3>>& points) {
    const std::string sdl = to_sdl(s, {.trace_file = "", .geometry = Geometry::Isosurface});
    std::string probe;
    for (size_t i = 0; i < points.size(); ++i) {
        const size_t at = sdl.find("#declare ML_Surface" + std::to_string(i) + " =\n  isosurface");
        REQUIRE(at != std::string::npos);
        const std::string g = "ML_G" + std::to_string(i);
        probe += "#declare " + g + " = function(x, y, z) { " +
                 between(sdl, at, "function { ", " }\n") + " }\n";
        for (const auto& p : points[i])
            probe += "#write (ML_Out, str(" + g + "(" + std::to_string(p.x) + ", " +
                     std::to_string(p.y) + ", " + std::to_string(p.z) + "), 0, 12), \"\\n\")\n";
    }
    return run_probe(s, 0, probe);
}

// The largest difference quotient of surface i's function that POV-Ray finds at `samples`
// random points of its container, each along its (finite-difference) gradient: a lower
// estimate of the function's Lipschitz constant, which max_gradient must not be below. (This
// POV-Ray build does not print its own "maximum gradient found" warning.)
double max_gradient_found(const scene::Scene& s, size_t i, int samples) {
    const std::vector<double> g = run_probe(s, i, R"(#declare ML_R = seed(7);
#declare ML_H = 1e-5;
#declare ML_Max = 0;
#declare ML_K = 0;
#while (ML_K < )" + std::to_string(samples) + R"()
  #declare ML_P = ML_Lo + <rand(ML_R), rand(ML_R), rand(ML_R)> * (ML_Hi - ML_Lo);
  #declare ML_Gr = <ML_G(ML_P.x + ML_H, ML_P.y, ML_P.z) - ML_G(ML_P.x - ML_H, ML_P.y, ML_P.z),
                    ML_G(ML_P.x, ML_P.y + ML_H, ML_P.z) - ML_G(ML_P.x, ML_P.y - ML_H, ML_P.z),
                    ML_G(ML_P.x, ML_P.y, ML_P.z + ML_H) - ML_G(ML_P.x, ML_P.y, ML_P.z - ML_H)>;
  #if (vlength(ML_Gr) > 0)
    #declare ML_D = ML_H * vnormalize(ML_Gr);
    #declare ML_Q = abs(ML_G(ML_P.x + ML_D.x, ML_P.y + ML_D.y, ML_P.z + ML_D.z) -
                        ML_G(ML_P.x - ML_D.x, ML_P.y - ML_D.y, ML_P.z - ML_D.z)) / (2 * ML_H);
    #declare ML_Max = max(ML_Max, ML_Q);
  #end
  #declare ML_K = ML_K + 1;
#end
#write (ML_Out, str(ML_Max, 0, 12), "\n")
)");
    REQUIRE(g.size() == 1);
    return g[0];
}

// One material for every node (an isosurface has one texture).
void one_material(scene::Node& n) {
    n.material.reset();
    if (auto* csg = std::get_if<scene::Csg>(&n.shape))
        for (auto& c : csg->children) one_material(c);
}

} // namespace

TEST_CASE("sdl isosurface: a smooth blend becomes one isosurface, the rest stays exact",
          "[povray][sdl][isosurface]") {
    const std::string s = sdl(R"([
      {"type": "sphere", "radius": 0.5, "material": "white"},
      {"type": "smooth_union", "k": 0.25, "material": "white", "children": [
        {"type": "sphere", "radius": 1}, {"type": "box", "half_extents": [1, 2, 0.5]}]}])");
    CHECK_THAT(s, Contains("#declare ML_Surface0 =\n  sphere { <0, 0, 0>, 0.5 texture"));
    CHECK_THAT(s, Contains("#declare ML_F1_0 = function(x, y, z) { ML_Len3(x, y, z) - 1 } // "
                           "surfaces[1].children[0]"));
    CHECK_THAT(s, Contains("#declare ML_F1_1 = function(x, y, z) { ML_Box(abs(x) - 1, abs(y) - "
                           "2, abs(z) - 0.5) }"));
    CHECK_THAT(s, Contains("#declare ML_F1_2 = function(x, y, z) { ML_SMin(ML_F1_0(x, y, z), "
                           "ML_F1_1(x, y, z), 0.25) } // surfaces[1]"));
    CHECK_THAT(s, Contains("isosurface {\n    function { ML_F1_2(x, y, z) }"));
    CHECK_THAT(s, Contains("threshold 0"));
    CHECK_THAT(s, Contains("max_gradient 1\n"));
    CHECK_THAT(s, Contains("#declare ML_SMin = function(a, b, k) { min(a, b) - pow(max(k - abs(a "
                           "- b), 0), 2) / (4 * k) }"));
    // Container: the box grown by k/4 for the smooth union, then by 1e-3 of the scene's extent
    // (the diagonal of [-1.0625, 1.0625] x [-2.0625, 2.0625] x [-1.0625, 1.0625]).
    const double extent = 2 * std::sqrt(2 * 1.0625 * 1.0625 + 2.0625 * 2.0625), m = 1e-3 * extent;
    const glm::dvec3 lo = vector_after(s.substr(s.find("isosurface")), "box {");
    CHECK_THAT(lo.x, WithinAbs(-1.0625 - m, 1e-12));
    CHECK_THAT(lo.y, WithinAbs(-2.0625 - m, 1e-12));
    double accuracy = 0;
    REQUIRE(std::sscanf(s.c_str() + s.find("accuracy ") + 9, "%lf", &accuracy) == 1);
    CHECK_THAT(accuracy, WithinAbs(1e-7 * extent, 1e-20));
}

TEST_CASE("sdl isosurface: n-ary folds as the marcher's, transforms as coordinate maps",
          "[povray][sdl][isosurface]") {
    const std::string s = sdl(R"([
      {"type": "difference", "material": "white",
       "transform": {"translate": [1, 2, 3], "scale": 2}, "children": [
        {"type": "box", "half_extents": [1, 1, 1]},
        {"type": "sphere", "radius": 1.25, "transform": {"translate": [0.5, 0, 0]}},
        {"type": "sphere", "radius": 0.5, "transform": {"rotate": [0, 90, 0]}}]},
      {"type": "smooth_difference", "k": 0.5, "material": "white", "children": [
        {"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 0.5},
        {"type": "sphere", "radius": 0.25}]},
      {"type": "smooth_intersection", "k": 0.5, "material": "white", "children": [
        {"type": "sphere", "radius": 1}, {"type": "plane", "normal": [0, 1, 0], "offset": 0.5}]}])",
                              Geometry::Isosurface);
    // Difference: the first minus all the others; world = T S local, local = (p - t) / s.
    CHECK_THAT(s, Contains("{ max(ML_F0_0(x, y, z), -ML_F0_1(x - 0.5, y, z), -ML_F0_2("));
    CHECK_THAT(s, Contains("function { 2 * ML_F0_3(0.5 * x - 0.5, 0.5 * y - 1, 0.5 * z - 1.5) }"));
    // rotate y 90 maps local x to world -z: local = R^T p = (-z, y, x), up to cos 90 ~ 6e-17.
    const size_t r = s.find("-ML_F0_2(");
    REQUIRE(r != std::string::npos);
    const std::string rotated = s.substr(r, s.find(')', r) - r);
    CHECK_THAT(rotated, Contains("* x - z, y, x + "));
    // Smooth ops fold left: ((a - b) - c), each as smax(a, -b).
    CHECK_THAT(s, Contains("ML_SMax(ML_SMax(ML_F1_0(x, y, z), -ML_F1_1(x, y, z), 0.5), "
                           "-ML_F1_2(x, y, z), 0.5)"));
    CHECK_THAT(s, Contains("ML_SMax(ML_F2_0(x, y, z), ML_F2_1(x, y, z), 0.5)"));
    CHECK_THAT(s, Contains("{ y - 0.5 } // surfaces[2].children[1]"));
}

TEST_CASE("sdl isosurface: the perturbed sphere as the marcher's displaced bound",
          "[povray][sdl][isosurface]") {
    const std::string s = sdl(R"([{"type": "perturbed_sphere", "radius": 1, "amplitude": 0.25,
                                   "frequency": 4, "phase": 0.5, "material": "white"}])");
    // reach |A| = 0.25, Lipschitz 1 + |A| f = 2: the value is d / 2 near the shell, and the
    // function 1-Lipschitz, so max_gradient 1 bounds it.
    CHECK_THAT(s, Contains("ML_Displaced(ML_Len3(x, y, z) - 1.25, 0.25, (ML_Len3(x, y, z) - 1 + "
                           "0.25 * sin(0.5 + 4 * x) * sin(0.5 + 4 * y) * sin(0.5 + 4 * z)) / 2)"));
    CHECK_THAT(s, Contains("max_gradient 1\n"));
    const glm::dvec3 lo = vector_after(s.substr(s.find("isosurface")), "box {");
    CHECK(lo.x < -1.25);
    CHECK(lo.x > -1.26);
}

TEST_CASE("sdl isosurface: refusals name the node", "[povray][sdl][isosurface]") {
    const auto refused = [](const std::string& surfaces, Geometry g, const std::string& what) {
        CAPTURE(surfaces);
        CHECK_THROWS_MATCHES(sdl(surfaces, g), Unsupported, Catch::Matchers::Message(what));
    };
    refused(R"([{"type": "perlin_sphere", "radius": 1, "material": "white"}])",
            Geometry::Isosurface,
            "surfaces[0]: perlin_sphere has no POV-Ray isosurface function (only exact objects, "
            "smooth CSG, the perturbed sphere and function surfaces are written)");
    refused(R"([{"type": "smooth_union", "k": 0.2, "material": "white", "children": [
                  {"type": "sphere", "radius": 1}, {"type": "mandelbulb"}]}])",
            Geometry::Analytic,
            "surfaces[0].children[1]: mandelbulb has no POV-Ray isosurface function (only exact "
            "objects, smooth CSG, the perturbed sphere and function surfaces are written)");
    refused(R"([{"type": "smooth_union", "k": 0.2, "material": "white", "children": [
                  {"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 1,
                   "material": "grey"}]}])",
            Geometry::Analytic,
            "surfaces[0].children[1]: material \"grey\" differs from \"white\" of "
            "surfaces[0].children[0], but an isosurface has one texture");
    // The normals material works on isosurfaces too: world axes, as the isosurface is in world
    // coordinates.
    CHECK_THAT(sdl(R"([{"type": "perturbed_sphere", "radius": 1, "material": "n"}])"),
               Contains("slope { <1, 0, 0> } color_map { ML_SlopeR }") &&
                   Contains("texture { ML_Material"));
    // Hard CSG of two materials stays exact in the analytic mode.
    CHECK_THAT(sdl(R"([{"type": "union", "material": "white", "children": [
                         {"type": "sphere", "radius": 1},
                         {"type": "sphere", "radius": 1, "material": "grey"}]}])"),
               Contains("union {") && !Contains("isosurface"));
}

TEST_CASE("povray isosurface functions: values at points worked out by hand",
          "[povray][isosurface][external]") {
    if (!have_povray()) return;
    std::string surfaces;
    std::vector<std::vector<glm::dvec3>> points;
    std::vector<double> want;
    const auto add = [&](const std::string& surface, const std::vector<glm::dvec3>& p,
                         const std::vector<double>& w) {
        surfaces += (surfaces.empty() ? "" : ",\n") + surface;
        points.push_back(p);
        want.insert(want.end(), w.begin(), w.end());
    };
    const double r2 = std::sqrt(2.0);
    // Pyramid, base 2 and height 1 (side normals (1, 1, 0) / sqrt 2): above the apex, below
    // the base, nearest a base edge, on a side face's centre line, inside, and over the edge
    // of the -z face (folded onto the +x face, whose plane it projects onto at (1, 0, 0.5)).
    add(R"({"type": "pyramid", "base": 2, "height": 1, "material": "white"})",
        {{0, 2, 0}, {0, -1, 0}, {2, 0.5, 0}, {1.5, 1, 0}, {0, 0.25, 0}, {0.5, 0.5, -1.5}},
        {1, 1, std::sqrt(1.25), 1.5 / r2, -0.25, 1 / r2});
    // Prism of altitude 1.5 (inradius 0.5, base at y = -0.5, apex (0, 1)), length 2.
    add(R"({"type": "triangular_prism", "height": 1.5, "length": 2, "material": "white"})",
        {{0, -1, 0}, {0, 2, 0}, {0, 0, 0}, {0, 0, 1.5}, {0, 0.2, 0.9}}, {0.5, 1, -0.5, 0.5, -0.1});
    // Box and capped cylinder; the box scaled and moved (s f((p - t) / s): x in [-1, 3],
    // y and z in [-1, 1]).
    add(R"({"type": "box", "half_extents": [1, 0.5, 0.5], "material": "white",
              "transform": {"translate": [1, 0, 0], "scale": 2}})",
        {{1, 0, 0}, {5, 2, 0}, {1, 3, 0}}, {-1, std::sqrt(5.0), 2});
    add(R"({"type": "capped_cylinder", "radius": 0.5, "height": 2, "material": "white"})",
        {{0, 0, 0}, {1.5, 0, 0}, {1.5, 2, 0}}, {-0.5, 1, std::sqrt(2.0)});
    // Smooth union of spheres at x = +-1, radius 0.5, k = 1: at the origin a = b = 0.5, so
    // 0.5 - 1/4; at (1, 0, 0) a = -0.5, b = 1.5, h = 0: -0.5.
    add(R"({"type": "smooth_union", "k": 1, "material": "white", "children": [
               {"type": "sphere", "radius": 0.5, "transform": {"translate": [-1, 0, 0]}},
               {"type": "sphere", "radius": 0.5, "transform": {"translate": [1, 0, 0]}}]})",
        {{0, 0, 0}, {1, 0, 0}}, {0.25, -0.5});
    // Perturbed sphere r 1, A 0.5, f 2 (L = 2): at (0.5, 0.5, 0.5) d = sqrt(0.75) - 1 +
    // 0.5 sin(1)^3, near regime: d / 2; at 3 along x, far (>= reach): 3 - 1.5.
    add(R"({"type": "perturbed_sphere", "radius": 1, "amplitude": 0.5, "frequency": 2,
              "material": "white"})",
        {{0.5, 0.5, 0.5}, {3, 0, 0}},
        {(std::sqrt(0.75) - 1 + 0.5 * std::pow(std::sin(1.0), 3)) / 2, 1.5});
    const std::vector<double> got = values_at(parse("[" + surfaces + "]"), points);
    REQUIRE(got.size() == want.size());
    for (size_t i = 0; i < got.size(); ++i) {
        CAPTURE(i, got[i], want[i]);
        CHECK_THAT(got[i], WithinAbs(want[i], 1e-6));
    }
}

TEST_CASE("povray isosurface: depths on rays worked out by hand",
          "[povray][isosurface][external]") {
    if (!have_povray()) return;
    // Camera at z = 5 looking down -z: the centre pixel of a 1 x 1 image is the ray along -z.
    SECTION("smooth union of two spheres: on the symmetry plane smin = a - k/4") {
        // Spheres of radius 0.45 at x = +-0.35, k = 0.6: on x = 0 the surface is where the
        // distance to either centre is 0.45 + 0.15, so it meets the axis at z = sqrt(0.6^2 -
        // 0.35^2).
        const scene::Scene s = parse(R"([{"type": "smooth_union", "k": 0.6, "material": "white",
          "children": [{"type": "sphere", "radius": 0.45, "transform": {"translate": [-0.35, 0, 0]}},
                       {"type": "sphere", "radius": 0.45, "transform": {"translate": [0.35, 0, 0]}}]}])",
                                     1, 1);
        const PovRun r = render_pov(s, Geometry::Analytic);
        REQUIRE(r.img.mask[0] == 1.0f);
        CHECK_THAT(r.img.z[0], WithinAbs(5.0 - std::sqrt(0.36 - 0.35 * 0.35), 2e-6));
        CHECK_THAT(r.img.normal[2], WithinAbs(1.0, 1e-5));
    }
    SECTION("perturbed sphere: along -z the sine product is sin(0) = 0 at x = y = 0") {
        const scene::Scene s = parse(R"([{"type": "perturbed_sphere", "radius": 1, "amplitude": 0.2,
          "frequency": 7, "material": "white"}])",
                                     1, 1);
        const PovRun r = render_pov(s, Geometry::Analytic);
        REQUIRE(r.img.mask[0] == 1.0f);
        CHECK_THAT(r.img.z[0], WithinAbs(4.0, 2e-6));
    }
}

TEST_CASE("povray isosurfaces agree with POV-Ray's exact objects on analytic scenes",
          "[povray][isosurface][external]") {
    if (!have_povray()) return;
    for (const char* name : {"primitives", "csg", "boxes"}) {
        scene::Scene s = scene_file(std::string("scenes/") + name + ".json", 96);
        for (auto& n : s.surfaces) // csg.json blends two materials per surface
            if (std::holds_alternative<scene::Csg>(n.shape)) one_material(n), n.material = 0;
        const PovRun exact = render_pov(s, Geometry::Analytic);
        const PovRun iso = render_pov(s, Geometry::Isosurface);
        const validate::Comparison c =
            validate::compare(iso.img, exact.img, validate::scene_extent(s));
        CAPTURE(name, c.only_a, c.only_b, c.both, c.dz_relative.p99, c.dz.max, c.normal_deg.p99,
                iso.seconds, exact.seconds);
        CHECK(c.both > 0);
        CHECK(c.mask_disagreement_percent() <= 0.5);
        CHECK(c.dz_relative.p99 <= 1e-5);
    }
}

TEST_CASE("povray isosurfaces agree with the marcher where no exact form exists",
          "[povray][isosurface][external]") {
    if (!have_povray()) return;
    // teaser.json without its cloud sphere: a perturbed sphere, and nested smooth difference
    // and intersection of rotated cylinders.
    for (const char* path :
         {"scenes/smooth.json", "scenes/teaser.json", "tests/data/perturbed.json"}) {
        scene::Scene s = scene_file(path, 96);
        if (std::string(path) == "scenes/teaser.json") s.surfaces.pop_back();
        const PovRun pov = render_pov(s, Geometry::Analytic);
        const image::AovImage mar = render_marcher(s);
        const validate::Comparison c = validate::compare(pov.img, mar, validate::scene_extent(s));
        CAPTURE(path, c.only_a, c.only_b, c.both, c.dz_relative.p99, c.dz.max, c.normal_deg.p99,
                c.psnr, pov.seconds);
        CHECK(c.both > 0);
        CHECK(c.mask_disagreement_percent() <= 0.5);
        CHECK(c.dz_relative.p99 <= 1e-4);
    }
}

TEST_CASE("povray isosurface functions stay within max_gradient 1",
          "[povray][isosurface][external]") {
    if (!have_povray()) return;
    // The perturbed sphere (whose raw d has gradients up to 1 + |A| f = 2.2 here) and the
    // widest smooth union of smooth.json.
    for (const auto& [path, surface] : {std::pair{"tests/data/perturbed.json", size_t(0)},
                                        std::pair{"scenes/smooth.json", size_t(3)}}) {
        const double g = max_gradient_found(scene_file(path, 8), surface, 4000);
        CAPTURE(path, surface, g);
        CHECK(g <= 1.0 + 1e-6);
        CHECK(g >= 0.9); // the probe finds the steep places
    }
}
