// Tests of function surfaces in the POV-Ray writer: reference/povray/expression_writer.h's SDL
// for each function of the expression language, the function leaf of isosurface_writer.h (the
// marcher's ball logic, the expression declared once), the refusals (noise, "auto"), then what
// POV-Ray makes of that text (povray on PATH; those cases pass with a warning where it is not
// installed): values at points worked out by hand, isosurface hits against POV-Ray's own exact
// sphere and box, against the marcher where no exact form exists, and the gradient bound.
#include "reference/povray/expression_writer.h"
#include "reference/povray/render_povray.h"
#include "reference/povray/sdl_writer.h"

#include "experiments/validate/compare.h"
#include "marcher/compile.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/expression_parser.h"
#include "scenes/loader.h"
#include "tests/support/external_program.h"
#include "tests/support/sdl_text.h"
#include "tests/support/temp_dir.h"

#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using reference::povray::expression_body;
using reference::povray::expression_helpers;
using reference::povray::Unsupported;
using Geometry = reference::povray::SdlOptions::Geometry;

// A scene of the given surfaces: camera on +z at 4 looking at the origin, vfov 40, one flat
// material.
scene::Scene scene_of(const std::string& surfaces, int width, int height) {
    return scene::parse_scene(R"({
      "camera": {"lookfrom": [0, 0, 4], "lookat": [0, 0, 0], "vfov": 40},
      "image": {"width": )" + std::to_string(width) +
                                  R"(, "height": )" + std::to_string(height) + R"(},
      "background": {"type": "constant", "color": [0, 0, 0]},
      "materials": {"white": {"type": "flat", "color": [1, 1, 1]},
                    "grey": {"type": "flat", "color": [0.5, 0.5, 0.5]}},
      "surfaces": [)" + surfaces + "]}",
                              "function.json");
}

std::string sdl(const std::string& surfaces, Geometry g = Geometry::Analytic) {
    return reference::povray::to_sdl(scene_of(surfaces, 8, 8), {.trace_file = "", .geometry = g});
}

// A function surface's JSON: sdf, Lipschitz bound (a number, or "\"auto\""), bound radius and
// the rest of the object (transform, material).
std::string function(const std::string& sdf, const std::string& lipschitz, double radius,
                     const std::string& rest = R"("material": "white")") {
    return R"({"type": "function", "sdf": ")" + sdf + R"(", "lipschitz": )" + lipschitz +
           R"(, "bound": {"radius": )" + std::to_string(radius) + "}, " + rest + "}";
}

bool have_povray() {
    return test::have_program("povray");
}

// Runs POV-Ray on `sdl`, which writes numbers to the file ML_Out ("out.txt"), one a line, and
// returns them (strtod's reading, so "nan" and "inf" come back as themselves).
std::vector<double> povray_numbers(const std::string& sdl) {
    const test::TempDir dir;
    std::ofstream(dir.file("probe.pov")) << "#version 3.7;\n#fopen ML_Out \"out.txt\" write\n"
                                         << sdl << "#fclose ML_Out\n";
    reference::povray::run_povray({.workdir = dir.path().string(),
                                   .scene_file = "probe.pov",
                                   .image_file = "probe.png",
                                   .width = 1,
                                   .height = 1},
                                  {});
    std::vector<double> out;
    std::ifstream in(dir.file("out.txt"));
    for (std::string word; in >> word;) out.push_back(std::strtod(word.c_str(), nullptr));
    return out;
}

// "#write" of g(p) with 17 decimals.
std::string write_value(const std::string& g, glm::dvec3 p) {
    const auto n = [](double v) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        return std::string(buf);
    };
    return "#write (ML_Out, str(" + g + "(" + n(p.x) + ", " + n(p.y) + ", " + n(p.z) +
           "), 0, 17), \"\\n\")\n";
}

image::AovImage render_pov(const scene::Scene& s) {
    image::AovImage img(s.image.width, s.image.height, true);
    reference::povray::PovrayOptions opt;
    opt.max_distance = 100.0; // the marcher's t_max, as the validation does
    reference::povray::render_povray(s, img, opt);
    return img;
}

image::AovImage render_marcher(const scene::Scene& s) {
    image::AovImage img(s.image.width, s.image.height, true);
    marcher::render_cpu(*marcher::compile(s), marcher::precise_preset().march, s.image,
                        image::view_of(img));
    return img;
}

} // namespace

TEST_CASE("povray expression: each function and operator as SDL", "[povray][sdl][function]") {
    struct Case {
        const char* sdf;
        const char* pov;
    };
    const std::vector<Case> cases = {
        {"x", "x"},
        {"1.5", "1.5"},
        {"0.1", "0.10000000149011612"}, // the float, exactly
        {"-x", "(-x)"},
        {"x + y - z", "((x + y) - z)"},
        {"2 * x / y", "((2 * x) / y)"},
        {"-x ^ 2", "(-pow(x, 2))"},
        {"pow(x, y)", "pow(x, y)"},
        {"sqrt(x)", "sqrt(max(x, 0))"},
        {"abs(x)", "abs(x)"},
        {"min(x, y)", "(-max(-x, -y))"},
        {"min(-x, 1)", "(-max(-(-x), -1))"},
        {"max(x, y)", "max(x, y)"},
        {"clamp(x, y, z)", "(-max(-max(x, y), -z))"},
        {"mix(x, y, z)", "ML_XMix(x, y, z)"},
        {"sin(x)", "sin(x)"},
        {"cos(x)", "cos(x)"},
        {"tan(x)", "tan(x)"},
        {"asin(x)", "asin((-max(-max(x, -1), -1)))"},
        {"acos(x)", "acos((-max(-max(x, -1), -1)))"},
        {"atan(x)", "atan(x)"},
        {"atan2(y, x)", "atan2(y, x)"},
        {"exp(x)", "exp(x)"},
        {"log(x)", "ln(max(x, 1.1754943508222875e-38))"},
        {"floor(x)", "floor(x)"},
        {"fract(x)", "ML_XFract(x)"},
        {"mod(x, y)", "ML_XMod(x, y)"},
        {"sign(x)", "ML_XSign(x)"},
        {"step(x, y)", "select(y - x, 0, 1)"},
        {"smoothstep(x, y, z)", "ML_XSmoothstep(x, y, z)"},
        {"length(x, y)", "ML_XLength2(x, y)"},
        {"length(x, y, z)", "ML_XLength3(x, y, z)"},
        {"max(length(x, z) - 1, abs(y))", "max((ML_XLength2(x, z) - 1), abs(y))"},
    };
    std::set<std::string> called;
    for (const Case& c : cases) {
        CAPTURE(c.sdf);
        const scene::Expression e = scene::parse_expression(c.sdf);
        CHECK(expression_body(e, "p") == c.pov);
        for (const auto& n : e.nodes)
            if (n.kind == scene::ExprKind::Call)
                called.insert(std::string(scene::function_info(n.function).name));
    }
    // Every function of the language but noise has its case (a new one must get one).
    for (const auto& f : scene::function_table()) {
        CAPTURE(f.name);
        CHECK(called.count(std::string(f.name)) == (f.function != scene::Function::Noise));
    }
    // Each helper the text calls is declared.
    for (const char* h : {"ML_XMix", "ML_XFract", "ML_XMod", "ML_XSign", "ML_XSmoothstep",
                          "ML_XHermite", "ML_XLength2", "ML_XLength3"})
        CHECK_THAT(std::string(expression_helpers()),
                   Contains("#declare " + std::string(h) + " = function("));
}

TEST_CASE("sdl function surface: the expression declared once, the leaf as the marcher's ball",
          "[povray][sdl][isosurface][function]") {
    // A torus (R 1.25, L 2) moved, and a sphere as a function inside a smooth union.
    const std::string s = sdl(
        function("length(length(x, z) - 0.5, y) - 0.25", "2", 1.25,
                 R"("material": "white", "transform": {"translate": [1, 0, 0]})") +
        R"(, {"type": "smooth_union", "k": 0.25, "material": "white", "children": [
              {"type": "box", "half_extents": [0.5, 0.5, 0.5]}, )" +
        function("length(x, y, z) - 0.5", "1", 0.75, R"("transform": {"translate": [0, 1, 0]})") +
        "]}");
    CHECK_THAT(s, Contains("#declare ML_E0_0 = function(x, y, z) { (ML_XLength2((ML_XLength2(x, "
                           "z) - 0.5), y) - 0.25) } // surfaces[0]: length(length(x, z) - 0.5, "
                           "y) - 0.25\n"));
    // far = len - R beyond 0.1 R (0.1f * 1.25f rounds to 0.125), max(far, f(R p / len) / L
    // (1 - far 10 / R)) in the shell (10 / 1.25f is 8), f(p) / L inside.
    CHECK_THAT(s, Contains("#declare ML_B0_0 = function(x, y, z, len) { select(0.125 - (len - "
                           "1.25), (len - 1.25), select(1.25 - len, max((len - 1.25), ML_E0_0(x "
                           "* (1.25 / len), y * (1.25 / len), z * (1.25 / len)) / 2 * (1 - (len "
                           "- 1.25) * 8)), ML_E0_0(x, y, z) / 2)) }\n"));
    CHECK_THAT(s, Contains("#declare ML_F0_0 = function(x, y, z) { ML_B0_0(x, y, z, ML_Len3(x, y, "
                           "z)) } // surfaces[0]\n"));
    CHECK_THAT(s, Contains("function { ML_F0_0(x - 1, y, z) }"));
    // In the blend: the leaf's names carry its ML_F index, and the parent calls it as any leaf.
    CHECK_THAT(s,
               Contains("#declare ML_E1_1 = function(x, y, z) { (ML_XLength3(x, y, z) - 0.5) }"));
    CHECK_THAT(s, Contains("ML_SMin(ML_F1_0(x, y, z), ML_F1_1(x, y - 1, z), 0.25)"));
    CHECK_THAT(s, Contains("max_gradient 1\n"));
    // The helpers once, before the first isosurface.
    const size_t helper = s.find("#declare ML_XMix = ");
    REQUIRE(helper != std::string::npos);
    CHECK(s.find("#declare ML_XMix = ", helper + 1) == std::string::npos);
    CHECK(helper < s.find("#declare ML_E0_0"));
    // Containers: the ball's cube, moved, and grown by 1e-3 of the scene's extent, the diagonal
    // of [-0.8125, 2.25] x [-1.25, 1.8125] x [-1.25, 1.25]: the torus's cube and, in the blend,
    // the second ball's cube grown by k/4 = 0.0625 and moved up by 1.
    const double extent = std::sqrt(2 * 3.0625 * 3.0625 + 2.5 * 2.5), m = 1e-3 * extent;
    const glm::dvec3 lo = test::vector_after(s.substr(s.find("isosurface {")), "box {");
    CHECK_THAT(lo.x, WithinAbs(1 - 1.25 - m, 1e-12));
    CHECK_THAT(lo.z, WithinAbs(-1.25 - m, 1e-12));
    // In the isosurface mode too, beside exact leaves.
    CHECK_THAT(sdl(function("x", "1", 1), Geometry::Isosurface),
               Contains("#declare ML_E0_0 = function(x, y, z) { x } // surfaces[0]: x\n"));
}

TEST_CASE("sdl function surface: noise and \"auto\" refused, naming the node and the column",
          "[povray][sdl][isosurface][function]") {
    const auto refused = [](const std::string& surfaces, const std::string& what) {
        CAPTURE(surfaces);
        for (const Geometry g : {Geometry::Analytic, Geometry::Isosurface})
            CHECK_THROWS_MATCHES(sdl(surfaces, g), Unsupported, Catch::Matchers::Message(what));
    };
    refused(function("length(x, y, z) - 1 + 0.1 * noise(x, y, z)", "1.5", 1.2),
            "surfaces[0]: sdf column 29: noise(x, y, z) has no POV-Ray counterpart (it is the "
            "scene's Perlin noise; POV-Ray's f_noise3d is a different noise)");
    refused(R"({"type": "union", "material": "white", "children": [
              {"type": "sphere", "radius": 1}, )" +
                function("length(x, y, z) - 1", "\"auto\"", 1.2, "\"material\": \"white\"") + "]}",
            "surfaces[0].children[1]: \"lipschitz\": \"auto\" must be resolved to the certified "
            "bound before export (the POV-Ray isosurface is f / L and needs the number L)");
    // Two materials in one isosurface, as for any leaf.
    refused(R"({"type": "smooth_union", "k": 0.1, "material": "white", "children": [
              {"type": "sphere", "radius": 1}, )" +
                function("x", "1", 1, "\"material\": \"grey\"") + "]}",
            "surfaces[0].children[1]: material \"grey\" differs from \"white\" of "
            "surfaces[0].children[0], but an isosurface has one texture");
}

TEST_CASE("povray expression: POV-Ray computes each function as the marcher defines it",
          "[povray][function][external]") {
    if (!have_povray()) return;
    const double nan = std::nan(""), inf = HUGE_VAL, pi = std::numbers::pi;
    struct Case {
        const char* sdf;
        glm::dvec3 p;
        double want;
    };
    // Edge cases as marcher/expr_code.h defines them, worked out by hand.
    const std::vector<Case> cases = {
        {"sqrt(x)", {2.25, 0, 0}, 1.5},
        {"sqrt(x)", {-4, 0, 0}, 0},                       // sqrt(max(a, 0))
        {"log(x)", {1, 0, 0}, 0},                         // natural
        {"log(x)", {0, 0, 0}, std::log(double(FLT_MIN))}, // log(max(a, FLT_MIN)), -87.3
        {"log(x)", {-1, 0, 0}, std::log(double(FLT_MIN))},
        {"exp(x)", {1, 0, 0}, std::numbers::e},
        {"asin(x)", {2, 0, 0}, pi / 2}, // clamped to [-1, 1]
        {"acos(x)", {-3, 0, 0}, pi},
        {"atan(x)", {1, 0, 0}, pi / 4},
        {"atan2(y, x)", {-1, 1, 0}, 3 * pi / 4}, // atan2(y, x): the angle of (x, y)
        {"sin(x) + cos(y)", {1, 2, 0}, std::sin(1.0) + std::cos(2.0)},
        {"tan(x)", {1, 0, 0}, std::tan(1.0)},
        {"mod(x, y)", {-1, 3, 0}, 2}, // the sign of b, as GLSL (C's fmod gives -1)
        {"mod(x, y)", {1, -3, 0}, -2},
        {"mod(x, y)", {7.5, 2, 0}, 1.5},
        {"fract(x)", {-0.25, 0, 0}, 0.75},
        {"floor(x)", {-1.5, 0, 0}, -2},
        {"abs(x)", {-2, 0, 0}, 2},
        {"sign(x)", {-2, 0, 0}, -1},
        {"sign(x)", {0, 0, 0}, 0},
        {"sign(x)", {3, 0, 0}, 1},
        {"step(y, x)", {1, 1, 0}, 1}, // x < edge ? 0 : 1
        {"step(y, x)", {0.5, 1, 0}, 0},
        {"smoothstep(0, 2, x)", {0.5, 0, 0}, 0.15625}, // t = 0.25: t^2 (3 - 2t)
        {"smoothstep(0, 2, x)", {3, 0, 0}, 1},
        {"smoothstep(0, 2, x)", {-1, 0, 0}, 0},
        {"clamp(x, -1, 1)", {0.5, 0, 0}, 0.5},
        {"clamp(x, 2, 1)", {5, 0, 0}, 1}, // lo > hi gives hi
        {"clamp(x, 2, 1)", {0, 0, 0}, 1},
        {"mix(x, y, z)", {1, 3, 0.25}, 1.5},
        {"length(x, y)", {3, 4, 0}, 5},
        {"length(x, y, z)", {2, 3, 6}, 7},
        {"min(x, y) + 10 * max(x, y)", {1, 2, 0}, 21},
        {"x ^ y", {2, -1, 0}, 0.5},
        {"pow(x, y)", {-2, 3, 0}, -8},
        {"pow(x, 0.5)", {-2, 0, 0}, nan}, // IEEE
        {"x / y", {1, 0, 0}, inf},
        {"2 - 3 - 4 + 8 / 4 / 2", {0, 0, 0}, -4},
        {"-x ^ 2 + 2 ^ 3 ^ 2", {3, 0, 0}, 503},
        // NaN operands: glm's choices (the first operand of min and max where a comparison
        // fails), sign 0, step 1.
        {"min(x, pow(y, 0.5))", {1, -1, 0}, 1},
        {"min(pow(y, 0.5), x)", {1, -1, 0}, nan},
        {"max(x, pow(y, 0.5))", {1, -1, 0}, 1},
        {"max(pow(y, 0.5), x)", {1, -1, 0}, nan},
        {"clamp(pow(y, 0.5), 0, 1)", {0, -1, 0}, nan},
        {"sign(pow(y, 0.5))", {0, -1, 0}, 0},
        {"step(x, pow(y, 0.5))", {0, -1, 0}, 1},
    };
    std::string probe(expression_helpers());
    for (size_t i = 0; i < cases.size(); ++i) {
        const std::string g = "ML_T" + std::to_string(i);
        probe += "#declare " + g + " = function(x, y, z) { " +
                 expression_body(scene::parse_expression(cases[i].sdf), "p") + " }\n" +
                 write_value(g, cases[i].p);
    }
    const std::vector<double> got = povray_numbers(probe);
    REQUIRE(got.size() == cases.size());
    for (size_t i = 0; i < cases.size(); ++i) {
        CAPTURE(cases[i].sdf, cases[i].p.x, cases[i].p.y, cases[i].p.z, got[i], cases[i].want);
        if (std::isnan(cases[i].want))
            CHECK(std::isnan(got[i]));
        else if (std::isinf(cases[i].want))
            CHECK(got[i] == cases[i].want);
        else
            CHECK_THAT(got[i], WithinAbs(cases[i].want, 1e-13));
    }
}

TEST_CASE("povray function surfaces hit where POV-Ray's exact sphere and box do",
          "[povray][isosurface][function][external]") {
    if (!have_povray()) return;
    // A sphere scaled at the origin (radius 0.75) and a box turned and moved, as primitives
    // (exact POV-Ray objects) and as functions of the same frames. 33 x 25 pixels: the centre
    // one's ray runs down the z axis.
    const std::string sphere_at = R"("material": "white", "transform": {"scale": 1.5})";
    const std::string box_at =
        R"("material": "white", "transform": {"translate": [1.1, 0.2, 0], "rotate": [30, 40, 0]})";
    const scene::Scene exact =
        scene_of(R"({"type": "sphere", "radius": 0.5, )" + sphere_at +
                     R"(}, {"type": "box", "half_extents": [0.4, 0.3, 0.2], )" + box_at + "}",
                 33, 25);
    const scene::Scene fn = scene_of(
        function("length(x, y, z) - 0.5", "1", 0.6, sphere_at) + ", " +
            function("length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
                     "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0)",
                     "1", 0.6, box_at),
        33, 25);
    const image::AovImage want = render_pov(exact), got = render_pov(fn);
    const size_t centre = size_t(12 * 33 + 16);
    REQUIRE(got.mask[centre] == 1.0f);
    CHECK_THAT(got.z[centre], WithinAbs(4.0 - 0.75, 2e-6)); // by hand
    const validate::Comparison c = validate::compare(got, want, validate::scene_extent(fn));
    CAPTURE(c.only_a, c.only_b, c.both, c.dz_relative.p99, c.dz.max, c.normal_deg.p99);
    CHECK(c.both > 100);
    CHECK(c.mask_disagreement_percent() <= 0.5);
    CHECK(c.dz_relative.p99 <= 1e-5);
    for (size_t i = 0; i < got.id.size(); ++i)
        if (got.mask[i] == 1.0f && want.mask[i] == 1.0f) CHECK(got.id[i] == want.id[i]);
}

TEST_CASE("povray function surfaces agree with the marcher where no exact form exists",
          "[povray][isosurface][function][external]") {
    if (!have_povray()) return;
    // The torus and the displaced sphere of tests/data/function_scene.json (declared bounds),
    // and two smooth unions of a box with a sphere function whose blend runs through the
    // ball's shell, where the value is max(|p| - R, f(q) / L (1 - (|p| - R) / 0.1 R)): the
    // blends agree only if the values do (with |p| - R alone there, p99 |dZ| is 1e-2 of the
    // extent). In the first (r 0.4, R 0.44) f(q) / L = 0.04 is below 0.1 R; in the second (r
    // 0.25, R 0.5) it is 0.25, five times 0.1 R, where a value that stepped down to |p| - R at
    // 1.1 R (as the marcher's did before the fade) put a spurious surface into the blend, which
    // POV-Ray's interval test stepped over and the marcher hit.
    const scene::Scene s = scene_of(
        function(
            "length(length(x, z) - 0.6, y) - 0.25", "1", 0.9,
            R"("material": "white", "transform": {"translate": [0.8, 0.5, 0], "rotate": [60, 0, 0]})") +
            ", " +
            function("length(x, y, z) - 0.5 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)", "1.6", 0.55,
                     R"("material": "white", "transform": {"translate": [-0.8, 0.5, 0]})") +
            R"(, {"type": "smooth_union", "k": 0.4, "material": "white",
                  "transform": {"translate": [0, -0.8, 0]}, "children": [
                  {"type": "box", "half_extents": [0.3, 0.3, 0.3], "transform": {"translate": [0.26, 0, 0]}}, )" +
            function("length(x, y, z) - 0.4", "1", 0.44,
                     R"("transform": {"translate": [-0.5, 0, 0]})") +
            "]}" +
            R"(, {"type": "smooth_union", "k": 0.4, "material": "white",
                  "transform": {"translate": [1.1, -0.8, 0]}, "children": [
                  {"type": "box", "half_extents": [0.2, 0.2, 0.2], "transform": {"translate": [0.3, 0, 0]}}, )" +
            function("length(x, y, z) - 0.25", "1", 0.5,
                     R"("transform": {"translate": [-0.2, 0, 0]})") +
            "]}",
        64, 48);
    const image::AovImage pov = render_pov(s), mar = render_marcher(s);
    const validate::Comparison c = validate::compare(pov, mar, validate::scene_extent(s));
    CAPTURE(c.only_a, c.only_b, c.both, c.dz_relative.p99, c.dz.max, c.normal_deg.p99);
    CHECK(c.both > 300);
    CHECK(c.mask_disagreement_percent() <= 0.5);
    CHECK(c.dz_relative.p99 <= 1e-4);
}

TEST_CASE("povray function surfaces stay within max_gradient 1 when L bounds the gradient",
          "[povray][isosurface][function][external]") {
    if (!have_povray()) return;
    // The displaced sphere's f has gradients up to 1 + 0.6 (L = 1.6, a true bound): its leaf
    // function, f / L inside the ball (R = 1.1), at random points there along a difference
    // gradient. (Beyond it the value is |p| - R, or in the shell max(|p| - R, f(q) / L (1 -
    // (|p| - R) / 0.1 R)), which may be steeper but stays below the distance to the surface,
    // all that POV-Ray's interval test needs: isosurface_writer.h.)
    const std::string s =
        sdl(function("length(x, y, z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)", "1.6", 1.1));
    const size_t at = s.find("#declare ML_Surface0");
    REQUIRE(at != std::string::npos);
    std::string probe = s.substr(0, at) + R"(#declare ML_R = seed(3);
#declare ML_H = 1e-5;
#declare ML_Max = 0;
#for (ML_K, 1, 3000)
  #declare ML_P = (<rand(ML_R), rand(ML_R), rand(ML_R)> * 2 - 1) * 1.1;
  #if (vlength(ML_P) < 1.1 - 2 * ML_H)
  #declare ML_D = <ML_F0_0(ML_P.x + ML_H, ML_P.y, ML_P.z) - ML_F0_0(ML_P.x - ML_H, ML_P.y, ML_P.z),
                   ML_F0_0(ML_P.x, ML_P.y + ML_H, ML_P.z) - ML_F0_0(ML_P.x, ML_P.y - ML_H, ML_P.z),
                   ML_F0_0(ML_P.x, ML_P.y, ML_P.z + ML_H) - ML_F0_0(ML_P.x, ML_P.y, ML_P.z - ML_H)>;
  #if (vlength(ML_D) > 0)
    #declare ML_U = ML_H * vnormalize(ML_D);
    #declare ML_Max = max(ML_Max, abs(ML_F0_0(ML_P.x + ML_U.x, ML_P.y + ML_U.y, ML_P.z + ML_U.z) -
                                      ML_F0_0(ML_P.x - ML_U.x, ML_P.y - ML_U.y, ML_P.z - ML_U.z)) / (2 * ML_H));
  #end
  #end
#end
#write (ML_Out, str(ML_Max, 0, 12), "\n")
)";
    const std::vector<double> g = povray_numbers(probe);
    REQUIRE(g.size() == 1);
    CHECK(g[0] <= 1.0 + 1e-6);
    CHECK(g[0] >= 0.9); // the probe finds the steep places
}
