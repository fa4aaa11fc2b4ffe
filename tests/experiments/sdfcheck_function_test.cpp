// experiments/sdfcheck/function_check.h and double_expression.h: sdfcheck's checks of function
// surfaces. The double evaluator against closed forms written here from scenes/README.md and
// marcher/expr_code.h's edge semantics; each check on surfaces whose answer is known by hand
// (a sphere with its exact bound, one with half of it, a ball that cuts the surface); the
// certified bounds of the README's examples against their sampled gradients; and
// `marchlab sdfcheck --scene` end to end.
#include "experiments/sdfcheck/catalogue.h"
#include "experiments/sdfcheck/double_expression.h"
#include "experiments/sdfcheck/format.h"
#include "experiments/sdfcheck/function_check.h"
#include "experiments/sdfcheck/report.h"
#include "experiments/sdfcheck/sdfcheck.h"
#include "marcher/noise.h"
#include "marcher/preset.h"
#include "scenes/expression_parser.h"
#include "scenes/loader.h"
#include "tests/support/run_command.h"
#include "tests/support/scene_text.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using glm::dvec3;

namespace {

const std::string kBin = test::kMarchlabBinary;
const std::string kSource = test::kSourceDir;
constexpr double kPi = 3.14159265358979323846;

double eval(const std::string& text, dvec3 p, std::uint32_t seed = 0) {
    return sdfcheck::DoubleExpression(scene::parse_expression(text), seed)(p);
}

// Small and quick: a few hundred points, a coarse zero-set grid.
sdfcheck::Options small_options() {
    sdfcheck::Options o;
    o.samples = 200;
    o.seed = 7;
    o.function_grid = 25;
    o.function_value_share = 1.0;
    return o;
}

// The function surfaces of a scene around the given "surfaces" array (material "white").
std::vector<sdfcheck::FunctionCase> cases_of(const std::string& surfaces) {
    return sdfcheck::function_cases(scene::parse_scene(test::scene_json(surfaces), "test"));
}
std::string function_json(const std::string& sdf, const std::string& lipschitz, double radius) {
    std::ostringstream s;
    s << R"([{"type": "function", "material": "white", "sdf": ")" << sdf << R"(", "lipschitz": )"
      << lipschitz << R"(, "bound": {"radius": )" << radius << "}}]";
    return s.str();
}
sdfcheck::FunctionResult check_one(const std::string& sdf, const std::string& lipschitz,
                                   double radius) {
    const auto cases = cases_of(function_json(sdf, lipschitz, radius));
    REQUIRE(cases.size() == 1);
    return sdfcheck::check_function(cases[0], small_options());
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}
std::string read(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

TEST_CASE("the double evaluator equals closed forms of every function and operator", "[sdfcheck]") {
    using F = std::function<double(double, double, double)>;
    struct Form {
        const char* text;
        F truth;
    };
    // Constants are exact in float, so the closed forms use the very values of the tree.
    const std::vector<Form> forms = {
        {"x + y*z - x/(y*y + 1) + -z",
         [](double x, double y, double z) { return x + y * z - x / (y * y + 1) - z; }},
        {"x^2 - 2^y + (x*x + 1)^0.5 - 2^3^0.5",
         [](double x, double y, double) {
             return x * x - std::exp2(y) + std::sqrt(x * x + 1) - std::pow(2.0, std::sqrt(3.0));
         }},
        {"sqrt(x*x - y) + abs(z)",
         [](double x, double y, double z) {
             const double a = x * x - y;
             return (a > 0 ? std::sqrt(a) : 0.0) + (z < 0 ? -z : z);
         }},
        {"min(x, y) - max(y, z) + clamp(x, -0.5, 0.25)",
         [](double x, double y, double z) {
             const double c = x < -0.5 ? -0.5 : (x > 0.25 ? 0.25 : x);
             return (x < y ? x : y) - (y > z ? y : z) + c;
         }},
        {"mix(x, y, z)", [](double x, double y, double z) { return (1 - z) * x + z * y; }},
        {"sin(x) + cos(y) + tan(0.5*z)",
         [](double x, double y, double z) {
             return std::sin(x) + std::cos(y) + std::tan(0.5 * z);
         }},
        {"asin(x) + acos(y) + atan(z)",
         [](double x, double y, double z) {
             // Outside [-1, 1] the argument is clamped: asin gives +-pi/2, acos 0 or pi.
             const double a = x >= 1 ? kPi / 2 : (x <= -1 ? -kPi / 2 : std::asin(x));
             const double b = y >= 1 ? 0.0 : (y <= -1 ? kPi : std::acos(y));
             return a + b + std::atan(z);
         }},
        {"atan2(y, x) + exp(z) + log(x*x)",
         [](double x, double y, double z) {
             return std::atan2(y, x) + std::exp(z) + 2 * std::log(std::abs(x));
         }},
        {"pow(abs(x), y)",
         [](double x, double y, double) { return std::exp(y * std::log(std::abs(x))); }},
        {"floor(x) + fract(y) + mod(z, 0.75)",
         [](double x, double y, double z) {
             double m = std::fmod(z, 0.75);
             if (m < 0) m += 0.75; // the sign of the divisor, as GLSL
             return std::floor(x) + (y - std::floor(y)) + m;
         }},
        {"sign(x) + step(0.5, y) + smoothstep(-1, 1.5, z)",
         [](double x, double y, double z) {
             const double t = std::clamp((z + 1) / 2.5, 0.0, 1.0);
             return double((x > 0) - (x < 0)) + (y >= 0.5 ? 1.0 : 0.0) + t * t * (3 - 2 * t);
         }},
        {"length(x, y) + length(x, y, z)",
         [](double x, double y, double z) { return std::hypot(x, y) + std::hypot(x, y, z); }},
    };
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    std::set<scene::Function> used;
    for (const Form& f : forms) {
        const scene::Expression e = scene::parse_expression(f.text);
        for (const auto& n : e.nodes)
            if (n.kind == scene::ExprKind::Call) used.insert(n.function);
        const sdfcheck::DoubleExpression ev(e, 0);
        for (int i = 0; i < 50; ++i) {
            const dvec3 p(u(rng), u(rng), u(rng));
            const double want = f.truth(p.x, p.y, p.z), got = ev(p);
            CAPTURE(f.text, p.x, p.y, p.z, want, got);
            REQUIRE(got == Approx(want).epsilon(1e-12).margin(1e-12));
        }
    }

    // The edges of the domains, as marcher/expr_code.h defines them.
    const dvec3 o(0.0);
    CHECK(eval("sqrt(x - 1)", o) == 0.0);
    CHECK(eval("log(x)", o) == std::log(double(FLT_MIN)));
    CHECK(eval("log(x - 1)", o) == Approx(-87.336544750553));
    CHECK(eval("1/x", o) == INFINITY);
    CHECK(eval("-1/x", o) == -INFINITY);
    CHECK(std::isnan(eval("x/x", o)));
    CHECK(std::isnan(eval("pow(x - 1, 0.5)", o)));
    CHECK(eval("asin(x + 2)", o) == Approx(kPi / 2).epsilon(1e-15));
    CHECK(eval("acos(x - 3)", o) == Approx(kPi).epsilon(1e-15));
    CHECK(eval("mod(x - 1, 3)", o) == 2.0);
    CHECK(eval("fract(x - 0.25)", o) == 0.75);
    CHECK(eval("sign(x)", o) == 0.0);
    CHECK(eval("sign(x - 0.5)", o) == -1.0);
    CHECK(eval("step(1, x + 1)", o) == 1.0); // at the edge: 1
    CHECK(eval("step(1, x + 0.5)", o) == 0.0);
    CHECK(eval("clamp(x, 2, 1)", o) == 1.0); // lo > hi gives hi
    CHECK(std::isnan(eval("smoothstep(1, 1, x + 1)", o)));
    // GLM's choices, min(a, b) = b < a ? b : a and max(a, b) = a < b ? b : a: a NaN on the
    // left wins, one on the right loses.
    CHECK(std::isnan(eval("min(x/x, 1)", o)));
    CHECK(std::isnan(eval("max(x/x, 1)", o)));
    CHECK(eval("min(1, x/x)", o) == 1.0);
    CHECK(eval("max(1, x/x)", o) == 1.0);

    // noise: 0 at every lattice point (noise.h), the table of the scene's seed, about [-1, 1].
    for (const dvec3 p : {dvec3(1, 2, 3), dvec3(-4, 0, 7), dvec3(255, -256, 12)})
        CHECK(eval("noise(x, y, z)", p, 3) == 0.0);
    used.insert(scene::parse_expression("noise(x, y, z)").nodes.back().function);
    const marcher::PerlinTable t3 = marcher::make_perlin_table(3);
    bool seed_matters = false;
    for (int i = 0; i < 200; ++i) {
        const dvec3 p(u(rng), u(rng), u(rng));
        const double n = eval("noise(x, y, z)", p, 3);
        REQUIRE(n == double(marcher::perlin(t3, glm::vec3(p))));
        REQUIRE(std::abs(n) <= 1.04);
        seed_matters |= n != eval("noise(x, y, z)", p, 0);
    }
    CHECK(seed_matters);
    // Beyond perlin's int lattice index, and at inf: NaN (no undefined conversion).
    CHECK(std::isnan(eval("noise(x, y, z)", dvec3(3e9, 0, 0))));
    CHECK(std::isnan(eval("noise(1/x, y, z)", dvec3(0.0))));
    CHECK(sdfcheck::to_float(1e300) == INFINITY);
    CHECK(sdfcheck::to_float(-1e300) == -INFINITY);
    CHECK(sdfcheck::to_float(0.5) == 0.5f);
    CHECK(eval("noise(2*x, y, z)", dvec3(0.25, 1.5, -0.5), 3) ==
          double(marcher::perlin(t3, glm::vec3(0.5f, 1.5f, -0.5f))));

    // Every function of the language was exercised.
    CHECK(used.size() == scene::function_table().size());
}

TEST_CASE("a sphere with its exact Lipschitz bound passes every function-surface check",
          "[sdfcheck]") {
    const sdfcheck::Options o = small_options();
    const auto r = check_one("length(x, y, z) - 1", "1", 1.2);
    CAPTURE(r.gradient_max, r.sphere_min, r.distance.max_over_rel, r.distance.mean_ratio);
    CHECK(r.name == "test: surfaces[0]");
    CHECK_FALSE(r.failed);
    CHECK(r.reasons.empty());
    CHECK_FALSE(r.certified);
    CHECK(r.lipschitz == 1.0);
    // |grad f| = 1 everywhere; a secant slope never exceeds it.
    CHECK(r.gradient_max <= 1.0 + 1e-12);
    CHECK(r.gradient_max >= 1.0 - 1e-9);
    CHECK_FALSE(r.gradient_failed);
    CHECK(r.ball_samples == o.samples);
    CHECK(r.zero_set_samples >= o.samples * 9 / 10);
    // f = R - 1 all over the sphere of radius R = 1.2 (as a float, as the scene holds it).
    const double R = double(1.2f);
    CHECK_FALSE(r.clipped);
    CHECK(r.sphere_min == Approx(R - 1.0).epsilon(1e-12));
    CHECK(glm::length(r.sphere_point) == Approx(R).epsilon(1e-12));
    // Inside the ball the value is the exact distance; outside it max(|p| - R, f(q)), a bound.
    CHECK(r.distance.samples == o.samples);
    CHECK(r.distance.verdict == sdfcheck::Verdict::Bound);
    CHECK_FALSE(r.distance.failed);
    CHECK(r.distance.max_over_rel <= 1e-5);
    CHECK(r.distance.mean_ratio_inside == Approx(1.0).epsilon(1e-5));

    // A declared bound on a kinked function that is exactly its Lipschitz constant (the
    // rounded box has slope 1 everywhere) passes too: slopes are secants, which never exceed
    // it, where the norm of axis differences could near the kinks.
    const auto box =
        check_one("length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
                  "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0) - 0.1",
                  "1", 0.8);
    CAPTURE(box.gradient_max, box.gradient_point.x, box.gradient_point.y, box.gradient_point.z);
    CHECK_FALSE(box.failed);
    CHECK(box.gradient_max <= 1.0 + 1e-12);
    CHECK(box.gradient_max >= 1.0 - 1e-9);
}

TEST_CASE("a Lipschitz bound below the gradient fails with holes", "[sdfcheck]") {
    // |grad f| = 2 everywhere, so f / 1 is twice the distance.
    const auto r = check_one("2*(length(x, y, z) - 1)", "1", 1.2);
    CAPTURE(r.gradient_max, r.distance.mean_ratio);
    CHECK(r.failed);
    CHECK(r.gradient_failed);
    CHECK(r.gradient_max == Approx(2.0).epsilon(1e-9));
    CHECK(r.slack == Approx(0.5).epsilon(1e-9));
    REQUIRE_FALSE(r.reasons.empty());
    CHECK_THAT(r.reasons[0], Contains("bound below the sampled gradient: holes"));
    CHECK_THAT(r.reasons[0], Contains("> L = 1, declared"));
    // The value over-estimates by the same factor: its row fails as well.
    CHECK(r.distance.failed);
    CHECK(r.distance.mean_ratio == Approx(2.0).epsilon(1e-4));
    CHECK_FALSE(r.clipped);

    // Just below the truth fails too (the tolerance is rounding, 1e-4); the truth and
    // "auto" pass.
    CHECK(check_one("2*(length(x, y, z) - 1)", "1.999", 1.2).gradient_failed);
    const auto exact = check_one("2*(length(x, y, z) - 1)", "2", 1.2);
    CHECK_FALSE(exact.failed);
    const auto certified = check_one("2*(length(x, y, z) - 1)", "\"auto\"", 1.2);
    CHECK(certified.certified);
    CHECK(certified.lipschitz >= 2.0);
    CHECK_FALSE(certified.failed);

    // NaN in half the ball (a negative base to a fractional power): no bound holds there.
    const auto nan = check_one("pow(x, 0.5) + length(x, y, z) - 1", "10", 1.2);
    CHECK(nan.gradient_failed);
    CHECK(std::isinf(nan.gradient_max));
    REQUIRE_FALSE(nan.reasons.empty());
    CHECK_THAT(nan.reasons[0], Contains("holes (f is not finite near p = "));
}

TEST_CASE("a ball that cuts the surface fails containment, naming the point", "[sdfcheck]") {
    // The unit sphere in a ball of radius 0.9: f = -0.1 all over the ball's sphere.
    const auto r = check_one("length(x, y, z) - 1", "1", 0.9);
    CHECK(r.failed);
    CHECK(r.clipped);
    CHECK_FALSE(r.gradient_failed);
    const double R = double(0.9f);
    CHECK(r.sphere_min == Approx(R - 1.0).epsilon(1e-12));
    CHECK(glm::length(r.sphere_point) == Approx(R).epsilon(1e-12));
    REQUIRE_FALSE(r.reasons.empty());
    CHECK_THAT(r.reasons[0], Contains("the ball cuts the surface (clipped): f = -0.1 <= 0 at p ="));
    // The marcher draws the ball itself there, nearer than f says from inside.
    CHECK(r.distance.failed);

    // A cap 0.001 deep out of the ball around (0.9, 0, 0), on 0.1 % of its sphere: a few
    // hundred samples miss it, the compass search from the lowest of them finds it.
    const auto cap = check_one("length(x - 0.3, y, z) - 0.601", "1", 0.9);
    CAPTURE(cap.sphere_min, cap.sphere_point.x, cap.sphere_point.y, cap.sphere_point.z);
    CHECK(cap.clipped);
    CHECK(cap.sphere_min == Approx(-0.001).margin(1e-6));
    CHECK(glm::length(cap.sphere_point - dvec3(0.9, 0, 0)) < 1e-3);
    CHECK_FALSE(cap.gradient_failed);

    // No zero set in the ball at all: nothing to draw, and no value to judge.
    const auto none = check_one("length(x, y, z) + 0.5", "1", 1.0);
    CHECK(none.failed);
    CHECK_FALSE(none.clipped);
    CHECK_FALSE(none.gradient_failed);
    CHECK(none.distance.samples == 0);
    REQUIRE(none.reasons.size() == 1);
    CHECK_THAT(none.reasons[0], Contains("no zero set in the ball"));
}

namespace {

// The README example `name` (readme_function_scene()) compiled alone, so certified alone,
// and checked; `value_share` of the samples for its value row.
sdfcheck::FunctionResult check_readme_example(const std::string& name, double value_share) {
    scene::Scene s = sdfcheck::readme_function_scene();
    REQUIRE(s.surfaces.size() == 4);
    const auto it = std::find_if(s.surfaces.begin(), s.surfaces.end(),
                                 [&](const scene::Node& n) { return n.path == name; });
    REQUIRE(it != s.surfaces.end());
    s.surfaces = {*it};
    const std::vector<sdfcheck::FunctionCase> cases = sdfcheck::function_cases(s);
    REQUIRE(cases.size() == 1);
    const sdfcheck::FunctionCase& c = cases[0];
    sdfcheck::Options o = small_options();
    o.function_value_share = value_share;
    const sdfcheck::FunctionResult r = sdfcheck::check_function(c, o);
    CAPTURE(c.name, c.certificate, r.gradient_max, r.lipschitz, r.slack, r.sphere_min,
            r.distance.max_over_rel, r.distance.mean_ratio, r.seconds);
    CHECK(c.name == "scenes/README.md: " + name);
    // The very text of the README's table.
    CHECK(contains(read(kSource + "/scenes/README.md"), "| `" + c.surface.sdf + "` |"));
    CHECK(c.certified);
    CHECK(r.gradient_max <= r.lipschitz);
    // Each is a distance near its surface, slope 1 there: the sampling reaches it.
    CHECK(r.gradient_max >= 0.999);
    CHECK_FALSE(r.clipped);
    CHECK(r.distance.samples == std::max(1, int(std::lround(value_share * o.samples))));
    CHECK_FALSE(r.distance.failed);
    CHECK_FALSE(r.failed);
    return r;
}

} // namespace

// One case each: certifying the rounded box spends the certifier's whole budget (~1.5 s).
TEST_CASE("the certified bound of the README's torus is at least its sampled gradient",
          "[sdfcheck]") {
    const auto r = check_readme_example("torus", 1.0);
    CHECK(r.distance.max_over_rel <= 1e-5);
}
TEST_CASE("the certified bound of the README's rounded box is at least its sampled gradient",
          "[sdfcheck]") {
    // Sound, but twice the slope (marcher/expr_lipschitz.h's known looseness): the value is
    // half the distance inside the box.
    const auto r = check_readme_example("rounded box", 1.0);
    CHECK(r.distance.mean_ratio_inside == Approx(0.5).epsilon(0.01));
}
TEST_CASE("the certified bound of the README's gyroid shell is at least its sampled gradient",
          "[sdfcheck]") {
    // Its numeric truth costs ~10 ms a point: a tenth of the samples for the value row.
    check_readme_example("gyroid shell", 0.1);
}
TEST_CASE("the certified bound of the README's capsule is at least its sampled gradient",
          "[sdfcheck]") {
    check_readme_example("capsule", 1.0);
}

TEST_CASE("sdfcheck's report has a row per function surface, with its verdict and reasons",
          "[sdfcheck]") {
    const sdfcheck::Options o = small_options();
    std::vector<sdfcheck::FunctionResult> fr;
    fr.push_back(check_one("length(x, y, z) - 1", "1", 1.2));
    fr.push_back(check_one("2*(length(x, y, z) - 1)", "1", 1.2));
    sdfcheck::Provenance prov;
    prov.command = "marchlab sdfcheck --scene test";
    prov.build = R"({"commit":"abc"})";
    prov.host = "testhost";
    prov.options = o;
    const std::string md = sdfcheck::to_markdown({}, fr, prov);
    CHECK(contains(md, "marchlab sdfcheck --scene test"));
    CHECK(contains(md, "testhost"));
    CHECK(contains(md, "zero-set grid R / 25"));
    CHECK(contains(md, "**1 of 2 function surface(s) fail"));
    CHECK(contains(md, "## Function surfaces"));
    // The value rows join the main table (both surfaces are "surfaces[0]" of a scene "test"),
    // and each surface has a row of its own: R, L, its source, sampled maximum, slack.
    CHECK(contains(md, "| `function test: surfaces[0]` | bound | bound | yes |"));
    CHECK(contains(md, "| `function test: surfaces[0]` | bound | violation | **NO** |"));
    CHECK(contains(md, "| `test: surfaces[0]` | 1.2 | 1 | declared | 1 | 1.0000 | 200 + "));
    CHECK(contains(md, "| `test: surfaces[0]` | 1.2 | 1 | declared | 2 | 0.5000 | 200 + "));
    CHECK(contains(md, "| pass |"));
    CHECK(contains(md, "| **FAIL** |"));
    CHECK(contains(md, "**bound below the sampled gradient: holes"));
}

TEST_CASE("sdfcheck --scene checks a scene's function surfaces and writes its report", "[cli]") {
    test::TempDir dir;
    const std::string out = dir.file("sdfcheck.md"), err = dir.file("stderr.txt");
    const auto r = test::run_command("{ " + kBin + " sdfcheck --scene " + kSource +
                                     "/tests/data/function_scene.json --samples 100 "
                                     "--function-grid 25 --out " +
                                     out + " 2>" + err + "; }");
    CAPTURE(r.output, read(err));
    REQUIRE(r.status == 0);
    CHECK(contains(r.output, "function_scene.json: surfaces[0]: sampled max |grad f| "));
    CHECK(contains(r.output, "L 1.6 (declared"));
    CHECK(contains(r.output, "function_scene.json: surfaces[1]: sampled max |grad f| "));
    CHECK(contains(r.output, "(certified"));
    const std::string md = read(out);
    CHECK(contains(md, "--scene"));
    CHECK(contains(md, "All 2 function surface(s) pass"));
    CHECK(contains(md, "function_scene.json: surfaces[1]` | 0.9 | 1 | certified |"));
    // With --scene, only the scenes' function surfaces: no catalogue rows.
    CHECK_FALSE(contains(md, "sdSphere"));
    CHECK_FALSE(contains(md, "scenes/README.md: torus"));
}

TEST_CASE("sdfcheck --scene fails on a bound below the gradient and on a scene without "
          "function surfaces",
          "[cli]") {
    test::TempDir dir;
    const std::string out = dir.file("sdfcheck.md"), err = dir.file("stderr.txt");
    const auto bad = test::run_command("{ " + kBin + " sdfcheck --scene " + kSource +
                                       "/tests/data/function_bad_bound.json --samples 100 "
                                       "--function-grid 25 --out " +
                                       out + " 2>" + err + "; }");
    const std::string message = read(err);
    CAPTURE(bad.output, message);
    CHECK(bad.status == 1);
    CHECK_THAT(message, Contains("function_bad_bound.json: surfaces[1].children[0] (bound below "
                                 "the sampled gradient: holes"));
    CHECK_FALSE(contains(message, "surfaces[0]"));
    CHECK(contains(read(out), "| **FAIL** |")); // the report is written all the same

    const auto none = test::run_command(kBin + " sdfcheck --scene " + kSource +
                                        "/scenes/spheres.json --out " + out);
    CAPTURE(none.output);
    CHECK(none.status == 1);
    CHECK_THAT(none.output, Contains("scenes/spheres.json: no function surface in it"));
}

TEST_CASE("a marched value that is not finite fails its row, naming the point", "[sdfcheck]") {
    // check() alone: NaN for x > 0, inf for x < -0.4, else the exact distance to a sphere.
    sdfcheck::Case c;
    c.name = "nan sphere";
    c.documented = sdfcheck::Claim::Bound;
    c.sdf = [](glm::vec3 p) {
        if (p.x > 0.0f) return std::nanf("");
        if (p.x < -0.4f) return HUGE_VALF;
        return glm::length(p) - 0.5f;
    };
    c.truth = [](dvec3 p) { return glm::length(p) - 0.5; };
    sdfcheck::Options o = small_options();
    const sdfcheck::Result row = sdfcheck::check(c, o);
    CAPTURE(row.nonfinite, row.samples, row.max_over_abs, row.mean_ratio);
    CHECK(row.nonfinite > row.samples / 3);
    CHECK(row.nonfinite < row.samples);
    CHECK(row.verdict == sdfcheck::Verdict::Violation);
    CHECK(row.failed);
    CHECK_FALSE(std::isfinite(row.nonfinite_value));
    CHECK((row.nonfinite_point.x > 0.0 || row.nonfinite_point.x < -0.4));
    // The statistics are those of the finite points: no NaN leaks into them.
    CHECK(std::isfinite(row.max_over_abs));
    CHECK(std::isfinite(row.mean_ratio));
    CHECK(row.max_over_rel <= 1e-5);

    // A function surface whose value is NaN on part of its ball.
    // NaN where x >= 0.2 (0 / 0), a number elsewhere. (A constant that folds to inf or NaN is
    // refused by the compiler before sdfcheck sees it.)
    const auto r = check_one("length(x, y, z) - 1 + 0 / (1 - step(0.2, x))", "1", 1.2);
    CAPTURE(r.reasons, r.distance.nonfinite, r.distance.samples);
    CHECK(r.failed);
    CHECK(r.distance.failed);
    CHECK(r.distance.nonfinite > 0);
    CHECK(std::isnan(r.distance.nonfinite_value));
    CHECK(glm::length(r.distance.nonfinite_point) <= 1.2 * 1.1 + 1e-6);
    const std::string named = "value NaN at " + sdfcheck::fmt3(r.distance.nonfinite_point);
    CHECK(std::any_of(r.reasons.begin(), r.reasons.end(),
                      [&](const std::string& s) { return contains(s, named); }));
    // (Where f is NaN the zero set ends, so the finite values beside it may over-estimate the
    // distance to what is left: that reason may come too.)
}

TEST_CASE("a value below the hit threshold far from the surface fails with false hits",
          "[sdfcheck]") {
    // L = 1e20 is a valid bound (slack 1e20), but f / L ~ 1e-20 over the whole ball: the march
    // stops on the first point of the ball it reaches.
    const auto r = check_one("length(x, y, z) - 0.5", "1e20", 1.0);
    CAPTURE(r.reasons, r.distance.false_hits, r.distance.false_hit_distance, r.slack);
    CHECK_FALSE(r.gradient_failed);
    CHECK_FALSE(r.clipped);
    CHECK(r.failed);
    CHECK(r.distance.false_hits > 0);
    const double eps = double(marcher::precise_preset().march.eps);
    CHECK(r.distance.false_hit_distance > 100.0 * eps);
    // The farthest false hit is the centre's neighbourhood or the ball's rim: at least 0.2
    // from the sphere of radius 0.5 for a few hundred samples in the shell of 0.25.
    CHECK(r.distance.false_hit_distance > 0.2);
    CHECK(std::abs(glm::length(r.distance.false_hit_point) - 0.5) ==
          Approx(r.distance.false_hit_distance).margin(1e-3));
    REQUIRE(r.reasons.size() == 1);
    CHECK_THAT(r.reasons[0], Contains(sdfcheck::fmt(
                                 "value below the hit threshold (eps = %g) at distance ", eps)));
    CHECK_THAT(r.reasons[0], Contains("from the surface: false hits (at p = " +
                                      sdfcheck::fmt3(r.distance.false_hit_point)));

    // The exact bound has none: its value is below eps only within eps of the surface.
    const auto exact = check_one("length(x, y, z) - 0.5", "1", 1.0);
    CHECK(exact.distance.false_hits == 0);
    CHECK_FALSE(exact.failed);
}

TEST_CASE("an L or a slack that is not finite fails", "[sdfcheck]") {
    // A constant f: no slope at all, so the slack L / 0 is infinite (and the ball's sphere,
    // f = -1, is the surface: clipped).
    const auto flat = check_one("0*x - 1", "1", 1.0);
    CAPTURE(flat.reasons, flat.slack, flat.gradient_max);
    CHECK(flat.gradient_max == 0.0);
    CHECK(std::isinf(flat.slack));
    CHECK(flat.failed);
    CHECK(std::any_of(flat.reasons.begin(), flat.reasons.end(), [](const std::string& s) {
        return contains(s, "the slack L / sampled max |grad f| = 1 / 0 is not finite");
    }));
}

TEST_CASE("a NaN f on the ball's sphere fails as NaN, not as a cut", "[sdfcheck]") {
    // NaN where |p| > 0.99 (a negative base to a fractional power), so on all of |p| = R = 1.
    const auto r =
        check_one("length(x, y, z) - 0.5 + 0*pow(0.99 - length(x, y, z), 0.5)", "1", 1.0);
    CAPTURE(r.reasons, r.sphere_min);
    CHECK(r.failed);
    CHECK(r.sphere_nan);
    CHECK_FALSE(r.clipped);
    CHECK(std::isnan(r.sphere_min));
    CHECK(glm::length(r.sphere_point) == Approx(1.0).epsilon(1e-6));
    const std::string named =
        "f is NaN at " + sdfcheck::fmt3(r.sphere_point) + " on the ball's sphere";
    CHECK(std::any_of(r.reasons.begin(), r.reasons.end(),
                      [&](const std::string& s) { return contains(s, named); }));
    CHECK_FALSE(std::any_of(r.reasons.begin(), r.reasons.end(),
                            [](const std::string& s) { return contains(s, "cuts the surface"); }));
}
