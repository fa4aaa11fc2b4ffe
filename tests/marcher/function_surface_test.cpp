// Function surfaces (scenes/scene_desc.h FunctionSurface, marcher Op::Function) against
// independent truth: the built-in primitives, whose SDFs (marcher/sdf.h) are written in C++
// and not through the expression language, rendered at the same view must give the same
// hits. Also "lipschitz": "auto" (certified, reported, rendered) and its refusal.
#include "marcher/compile.h"
#include "marcher/eval.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

struct Planes {
    std::vector<float> z, mask, id;
};

Planes render(const std::string& surfaces) {
    const std::string text = test::scene_json(surfaces, 64, 48);
    const marcher::Preset preset = marcher::precise_preset();
    const auto prog = marcher::compile(scene::parse_scene(text, "t.json"), preset.compile);
    const scene::ImageSettings s = test::image_of(text);
    const size_t n = size_t(s.width) * size_t(s.height);
    Planes p;
    std::vector<float> rgb(3 * n), normal(3 * n), steps(n);
    p.z.resize(n), p.mask.resize(n), p.id.resize(n);
    const image::View v{s.width,       s.height,      rgb.data(),   p.z.data(),
                        normal.data(), p.mask.data(), steps.data(), p.id.data()};
    marcher::render_cpu(*prog, preset.march, s, v);
    return p;
}

// The three primitives, each at its own place and attitude; `a`, `b`, `c` are their shapes.
std::string three(const std::string& a, const std::string& b, const std::string& c) {
    return "[" + a + R"(, "material": "white", "transform": {"translate": [-0.9, 0, -2.5]}}, )" +
           b +
           R"(, "material": "white", "transform": {"translate": [0, 0.1, -2], "rotate": [30, 40, 0]}}, )" +
           c +
           R"(, "material": "white", "transform": {"translate": [0.9, -0.1, -2.5], "rotate": [0, 0, 25], "scale": 1.5}}])";
}

std::string function(const std::string& sdf, double radius) {
    return R"({"type": "function", "lipschitz": 1, "bound": {"radius": )" + std::to_string(radius) +
           R"(}, "sdf": ")" + sdf + "\"";
}

} // namespace

TEST_CASE("a sphere, a box and a capped cylinder as functions hit where the primitives do",
          "[function]") {
    const Planes want = render(three(
        R"({"type": "sphere", "radius": 0.5)", R"({"type": "box", "half_extents": [0.4, 0.3, 0.2])",
        R"({"type": "capped_cylinder", "radius": 0.3, "height": 0.8)"));
    const Planes got = render(
        three(function("length(x, y, z) - 0.5", 0.6),
              function("length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
                       "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0)",
                       0.6),
              function("min(max(length(x, z) - 0.3, abs(y) - 0.4), 0) + "
                       "length(max(length(x, z) - 0.3, 0), max(abs(y) - 0.4, 0))",
                       0.6)));
    int hits = 0;
    double worst = 0.0;
    for (size_t i = 0; i < want.z.size(); ++i) {
        INFO("pixel " << i);
        INFO("z " << want.z[i] << " " << got.z[i] << " id " << want.id[i] << " " << got.id[i]);
        REQUIRE(got.mask[i] == want.mask[i]);
        REQUIRE(got.id[i] == want.id[i]);
        if (want.mask[i] < 0.5f) continue;
        ++hits;
        worst = std::max(worst, std::abs(double(got.z[i]) - double(want.z[i])) / double(want.z[i]));
    }
    CHECK(hits > 200); // 275: all three are in view
    CHECK(worst <= 1e-6);
}

// The issue's displaced sphere, with "auto".
const std::string kDisplaced =
    R"j([{"type": "function", "material": "white", "lipschitz": "auto", "bound": {"radius": 1.1},
          "sdf": "length(x, y, z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)",
          "transform": {"translate": [0, 0, -3]}}])j";

TEST_CASE("\"auto\" certifies a displaced sphere, reports it and renders it", "[function]") {
    marcher::CompileReport report;
    const auto prog =
        marcher::compile(scene::parse_scene(test::scene_json(kDisplaced), "t.json"), {}, &report);
    REQUIRE(report.functions.size() == 1);
    const marcher::FunctionReport& f = report.functions[0];
    CHECK(f.path == "surfaces[0]");
    CHECK(f.certified);
    CHECK(!f.certificate.empty());
    // The gradient reaches 1 + 0.6 = 1.6 (where |p| = 1 and the sines' product peaks), and
    // the certifier's tolerance is 5 %; 1 / L is what the leaf divides by.
    CHECK(f.lipschitz >= 1.6f);
    CHECK(f.lipschitz <= 1.7f);
    CHECK(prog->code[0].op == marcher::Op::Function);
    CHECK(prog->code[0].inv_lipschitz == 1.0f / f.lipschitz);
    CHECK(prog->all_bounds);
    const Planes p = render(kDisplaced);
    int hits = 0;
    for (float m : p.mask) hits += m > 0.5f;
    CHECK(hits > 200); // about 270 of the 3072 pixels
}

TEST_CASE("\"auto\" refuses a function it cannot certify, naming the node", "[function]") {
    const std::string text = test::scene_json(
        R"j([{"type": "function", "material": "white", "lipschitz": "auto", "bound": {"radius": 1},
              "sdf": "length(x, y, z) - 0.5 + 0.1*floor(4*x)"}])j");
    try {
        marcher::compile(scene::parse_scene(text, "t.json"));
        FAIL("compiled");
    } catch (const marcher::CompileError& e) {
        const std::string m = e.what();
        INFO(m);
        CHECK(m.rfind("t.json: surfaces[0].lipschitz: cannot certify \"auto\"", 0) == 0);
        CHECK(m.find("sdf: column ") != std::string::npos);
    }
}

TEST_CASE("a declared bound is reported as given", "[function]") {
    marcher::CompileReport report;
    marcher::compile(
        scene::parse_scene(test::scene_json("[" + function("length(x, y, z) - 1", 1.1) +
                                            R"(, "material": "white"}])"),
                           "t.json"),
        {}, &report);
    REQUIRE(report.functions.size() == 1);
    CHECK(!report.functions[0].certified);
    CHECK(report.functions[0].lipschitz == 1.0f);
}

namespace {

// One function surface with its bound, compiled; the report in `r`.
std::unique_ptr<marcher::CompiledProgram> compile_function(const std::string& sdf,
                                                           const std::string& lipschitz,
                                                           double radius,
                                                           marcher::CompileReport* r = nullptr) {
    const std::string text =
        test::scene_json(R"([{"type": "function", "material": "white", "lipschitz": )" + lipschitz +
                         R"(, "bound": {"radius": )" + std::to_string(radius) + R"(}, "sdf": ")" +
                         sdf + R"(", "transform": {"translate": [0, 0, -3]}}])");
    return marcher::compile(scene::parse_scene(text, "t.json"), {}, r);
}

} // namespace

TEST_CASE("the certificate is of the function the marcher evaluates: constants fold in float",
          "[function]") {
    // (1e8 + 12 - 1e8) / 12 is 1 in the reals but 16 / 12 in float, where 1e8 + 12 rounds to
    // 1e8 + 16: the marched slope is 4/3, and so must the certified one be.
    marcher::CompileReport r;
    (void)compile_function("(length(x, y, z) - 1) * (1e8 + 12 - 1e8) / 12", "\"auto\"", 1.2, &r);
    REQUIRE(r.functions.size() == 1);
    CHECK(r.functions[0].lipschitz >= 16.0f / 12.0f);
    CHECK(r.functions[0].lipschitz <= 16.0f / 12.0f * 1.001f);
    // A constant that is infinite in float is refused, naming its column.
    CHECK_THROWS_WITH(compile_function("length(x, y, z) - 1 + 0*(1e38*1e38)", "1", 1.2),
                      Catch::Matchers::Contains("surfaces[0].sdf: column 26:") &&
                          Catch::Matchers::Contains("infinite in float"));
    // noise is NaN past 2^31: no certificate where its argument can get there.
    CHECK_THROWS_WITH(
        compile_function("noise(1e10*x, y, z) + length(x, y, z) - 0.5", "\"auto\"", 1.0),
        Catch::Matchers::Contains("2^31"));
}

TEST_CASE("bounds whose f / L leaves float range are refused, declared or certified",
          "[function]") {
    // exp(100 x) has slope 100 e^100 ~ 3e45 on the unit ball: no float step can follow it.
    CHECK_THROWS_WITH(compile_function("exp(100*x) + length(x, y, z) - 0.5", "\"auto\"", 1.0),
                      Catch::Matchers::Contains("above 1e30"));
    CHECK_THROWS_WITH(compile_function("length(x, y, z) - 0.5", "1e31", 1.0),
                      Catch::Matchers::Contains("surfaces[0].lipschitz: 1e+31 is outside"));
    CHECK_THROWS_WITH(compile_function("length(x, y, z) - 0.5", "1e-31", 1.0),
                      Catch::Matchers::Contains("is outside [1e-30, 1e30]"));
    // A constant function certifies 0; any L bounds it, and its 1 / L stays finite.
    marcher::CompileReport r;
    const auto p = compile_function("0.25", "\"auto\"", 1.0, &r);
    REQUIRE(r.functions.size() == 1);
    CHECK(std::isfinite(1.0f / r.functions[0].lipschitz));
}

TEST_CASE("identical expressions share their code: many copies fit the pool", "[function]") {
    // The rounded box of scenes/README.md lowers to about 40 instructions: eight copies are
    // past the pool's 256, but share one block.
    const std::string box = "length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - "
                            "0.2, 0)) + min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0) "
                            "- 0.1";
    std::string surfaces = "[";
    for (int i = 0; i < 8; ++i)
        surfaces += std::string(i ? ", " : "") +
                    R"({"type": "function", "material": "white", "lipschitz": 2, "bound": )"
                    R"({"radius": 0.65}, "sdf": ")" +
                    box + R"(", "transform": {"translate": [)" + std::to_string(i) + ", 0, -4]}}";
    const auto p = marcher::compile(scene::parse_scene(test::scene_json(surfaces + "]"), "t.json"));
    int functions = 0;
    for (int i = 0; i < p->count; ++i) {
        if (p->code[i].op != marcher::Op::Function) continue;
        ++functions;
        CHECK(marcher::function_code(p->code[i]).begin == 0);
    }
    CHECK(functions == 8);
    CHECK(p->expr_count < 64);
    // Each copy still evaluates as the box at its own place: 0.1 outside its face.
    CHECK_THAT(double(marcher::evaluate(*p, glm::vec3(5.5f, 0.0f, -4.0f)).d),
               Catch::Matchers::WithinAbs(0.0, 1e-5)); // midway between boxes 5 and 6: 0.5 - 0.5
}
