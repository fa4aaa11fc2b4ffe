// marcher/simd_eval.h: the SIMD interpreter gives evaluate()'s distances and leaves bit for bit,
// per opcode on random points, on every Highway target this CPU runs (the best, AVX2, SSE4 and
// the scalar fallback), and whole images of every shipped scene equal the batched
// interpreter's.
#include "marcher/eval.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "marcher/simd_eval.h"
#include "scenes/loader.h"
#include "tests/support/scene_files.h"
#include "tests/support/scene_text.h"
#include "tests/support/simd_targets.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

// Every point of `points`, in batches of `n` (odd sizes exercise the padded last vector),
// through simd_evaluate_batch on `target`, against evaluate(); returns the mismatches.
int mismatches(const marcher::Program& prog, const std::vector<glm::vec3>& points, int n,
               const std::string& target) {
    REQUIRE(marcher::simd_force_target(target));
    int bad = 0;
    for (size_t first = 0; first < points.size(); first += size_t(n)) {
        const int count = int(std::min(points.size() - first, size_t(n)));
        const marcher::PointBatch pts = test::point_batch(points, first, count);
        float d[marcher::kBatch];
        int leaf[marcher::kBatch];
        marcher::simd_evaluate_batch(prog, pts, count, d, leaf);
        for (int i = 0; i < count; ++i) {
            const glm::vec3 p = points[first + size_t(i)];
            const marcher::Sample s = marcher::evaluate(prog, p);
            if (test::same_or_both_nan(s.d, d[i]) && s.leaf == leaf[i]) continue;
            if (++bad <= 3) {
                CAPTURE(target, p.x, p.y, p.z, s.d, d[i], s.leaf, leaf[i]);
                CHECK(false);
            }
        }
    }
    return bad;
}

std::vector<glm::vec3> random_points(int count, float half, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-half, half);
    std::vector<glm::vec3> pts(static_cast<size_t>(count));
    for (auto& p : pts) p = glm::vec3(u(rng), u(rng), u(rng));
    return pts;
}

// The surfaces JSON of one primitive with the given transform.
std::string one(const std::string& primitive, const std::string& transform) {
    return "[{" + primitive + R"(, "material": "white", "transform": )" + transform + "}]";
}

const char* kPrimitives[] = {
    R"("type": "sphere", "radius": 0.7)",
    R"("type": "box", "half_extents": [0.5, 0.3, 0.8])",
    R"("type": "triangular_prism", "height": 1.2, "length": 1.0)",
    R"("type": "capped_cylinder", "radius": 0.5, "height": 1.2)",
    R"("type": "pyramid", "base": 1.1, "height": 1.2)",
    R"("type": "infinite_cylinder", "radius": 0.4)",
    R"("type": "plane", "normal": [0.6, 0.8, 0], "offset": 0.2)",
    R"("type": "perturbed_sphere", "radius": 1.0, "amplitude": 0.12, "frequency": 10, "phase": 0.3)",
    R"("type": "perlin_sphere", "radius": 1.0, "amplitude": 0.15, "frequency": 3, "octaves": 4)",
    R"("type": "perlin_sphere", "radius": 0.8, "amplitude": -0.3, "frequency": 40, "octaves": 2)",
    // the paper's power, an odd one (a product of squarings: w * w^4) and the largest allowed
    R"("type": "mandelbulb", "power": 8, "iterations": 10, "bailout": 2)",
    R"("type": "mandelbulb", "power": 5, "iterations": 7, "bailout": 4)",
    R"("type": "mandelbulb", "power": 16, "iterations": 3, "bailout": 1.5)",
};
const char* kTransforms[] = {
    R"({"translate": [0.2, -0.1, 0.3]})", // translate_only
    R"({"translate": [0.1, 0.2, -0.3], "rotate": [20, 30, 40], "scale": 1.3})",
};

} // namespace

TEST_CASE("simd_available_targets lists the best target first and the scalar fallback", "[simd]") {
    const auto targets = marcher::simd_available_targets();
    REQUIRE(!targets.empty());
    CAPTURE(targets);
    CHECK(targets.front() == marcher::simd_target_name());
    // the fallback: one lane with GCC 12 (SCALAR), four emulated with clang (EMU128)
    CHECK((targets.back() == "SCALAR" || targets.back() == "EMU128"));
    test::SimdTargetGuard guard;
    for (const auto& t : targets) {
        REQUIRE(marcher::simd_force_target(t));
        CHECK(marcher::simd_target_name() == t);
    }
    CHECK(!marcher::simd_force_target("no such target"));
}

TEST_CASE("simd_available_targets lists every target while one is forced", "[simd]") {
    // The loops over targets below ask for the list with the last target still forced: a list
    // of that target alone would test the others only once.
    const auto targets = marcher::simd_available_targets();
    test::SimdTargetGuard guard;
    REQUIRE(marcher::simd_force_target(targets.back()));
    CHECK(marcher::simd_available_targets() == targets);
    CHECK(marcher::simd_target_name() == targets.back()); // still forced
    CHECK(!marcher::simd_force_target("no such target")); // and changes nothing
    CHECK(marcher::simd_target_name() == targets.back());
}

TEST_CASE("every vectorised primitive equals evaluate() bit for bit on every target", "[simd]") {
    test::SimdTargetGuard guard;
    const auto points = random_points(2000, 2.0f, 7);
    for (const char* prim : kPrimitives)
        for (const char* xf : kTransforms) {
            const auto prog = test::compile_text(test::scene_json(one(prim, xf)));
            REQUIRE(marcher::simd_covers(*prog));
            for (const auto& t : marcher::simd_available_targets()) {
                CAPTURE(prim, xf, t);
                CHECK(mismatches(*prog, points, 64, t) == 0);
                CHECK(mismatches(*prog, points, 13, t) == 0);
            }
        }
}

TEST_CASE("hard and smooth CSG equal evaluate() bit for bit, leaves included, on every target",
          "[simd]") {
    test::SimdTargetGuard guard;
    const auto points = random_points(2000, 1.5f, 11);
    for (const char* op : {"union", "intersection", "difference", "smooth_union",
                           "smooth_intersection", "smooth_difference"}) {
        const std::string k = std::string(op).rfind("smooth", 0) == 0 ? R"(, "k": 0.3)" : "";
        const std::string surfaces = R"([{"type": ")" + std::string(op) + "\"" + k +
                                     R"(, "material": "white", "children": [
            {"type": "box", "half_extents": [0.6, 0.4, 0.5]},
            {"type": "sphere", "radius": 0.6, "transform": {"translate": [0.4, 0.2, 0]}},
            {"type": "capped_cylinder", "radius": 0.2, "height": 1.5,
             "transform": {"rotate": [90, 0, 0]}}]}])";
        const auto prog = test::compile_text(test::scene_json(surfaces));
        REQUIRE(marcher::simd_covers(*prog));
        for (const auto& t : marcher::simd_available_targets()) {
            CAPTURE(op, t);
            CHECK(mismatches(*prog, points, 64, t) == 0);
        }
    }
}

TEST_CASE("bounding spheres skip for whole vectors and for some lanes exactly as evaluate()",
          "[simd]") {
    test::SimdTargetGuard guard;
    // Spheres far apart: a vector of nearby points skips the far ones whole; points spread
    // between them skip some lanes only. A nested union exercises nested pending skips.
    const std::string surfaces = R"([
      {"type": "sphere", "radius": 0.3, "material": "white", "transform": {"translate": [0, 0, 0]}},
      {"type": "box", "half_extents": [0.2, 0.2, 0.2], "material": "white", "transform": {"translate": [2, 0, 0]}},
      {"type": "union", "material": "white", "children": [
        {"type": "sphere", "radius": 0.2, "transform": {"translate": [0, 2, 0]}},
        {"type": "pyramid", "base": 0.4, "height": 0.4, "transform": {"translate": [0.5, 2, 0]}}]},
      {"type": "smooth_union", "k": 0.1, "material": "white", "children": [
        {"type": "sphere", "radius": 0.2, "transform": {"translate": [0, 0, 2]}},
        {"type": "sphere", "radius": 0.2, "transform": {"translate": [0.3, 0, 2]}}]}])";
    const auto prog = test::compile_text(test::scene_json(surfaces));
    REQUIRE(marcher::simd_covers(*prog));
    int bounds = 0;
    for (int c = 0; c < prog->count; ++c) bounds += prog->code[c].op == marcher::Op::Bound;
    REQUIRE(bounds >= 2);
    const auto spread = random_points(1000, 3.0f, 3);
    std::vector<glm::vec3> near;
    for (const auto& p : random_points(1000, 0.4f, 5)) near.push_back(p * 0.5f);
    for (const auto& t : marcher::simd_available_targets()) {
        CAPTURE(t);
        CHECK(mismatches(*prog, spread, 64, t) == 0);
        CHECK(mismatches(*prog, near, 64, t) == 0);
        CHECK(mismatches(*prog, near, 5, t) == 0);
    }
}

TEST_CASE("function surfaces equal evaluate() bit for bit on every target, in and around the ball",
          "[simd]") {
    test::SimdTargetGuard guard;
    // functions.json's expressions, and one with every other vectorised op.
    const char* exprs[] = {
        "length(length(x, z) - 1, y) - 0.25",
        "max(abs(sin(6*x)*cos(6*y) + sin(6*y)*cos(6*z) + sin(6*z)*cos(6*x))/12 - 0.02, "
        "length(x, y, z) - 1)",
        "length(x, y - clamp(y, -0.5, 0.5), z) - 0.3",
        "sqrt(x*x + y*y + z*z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)",
        "length(x, y, z) - 0.8 + 0.01*(floor(3*x) + fract(2*y) + sign(z) + mod(x, 0.3) + "
        "step(0.1, y) + mix(x, y, z) + smoothstep(-0.5, 0.5, z) + tan(x) + noise(4*x, 4*y, "
        "4*z) - y / 3)",
    };
    const auto points = random_points(2000, 1.6f, 13); // inside, in the shell, beyond it
    for (const char* e : exprs) {
        const std::string surfaces = R"([{"type": "function", "material": "white", "sdf": ")" +
                                     std::string(e) +
                                     R"(", "lipschitz": 2, "bound": {"radius": 1.1},
            "transform": {"translate": [0.1, 0, 0], "rotate": [10, 20, 0]}}])";
        const auto prog = test::compile_text(test::scene_json(surfaces));
        REQUIRE(marcher::simd_covers(*prog));
        for (const auto& t : marcher::simd_available_targets()) {
            CAPTURE(e, t);
            CHECK(mismatches(*prog, points, 64, t) == 0);
            CHECK(mismatches(*prog, points, 7, t) == 0);
        }
    }
}

TEST_CASE("abs keeps glm's -0: a function that divides by abs(y) at y = -0", "[simd]") {
    test::SimdTargetGuard guard;
    const auto prog = test::compile_text(test::scene_json(
        R"js([{"type": "function", "sdf": "length(x, y, z) - 1 + 0.001 * max(1 / abs(y), -5)",
               "lipschitz": 2, "bound": {"radius": 1.1}, "material": "white"}])js"));
    REQUIRE(marcher::simd_covers(*prog));
    std::vector<glm::vec3> points;
    for (float x : {-0.5f, 0.0f, -0.0f, 0.3f}) points.push_back(glm::vec3(x, -0.0f, 0.2f));
    for (const auto& t : marcher::simd_available_targets()) {
        CAPTURE(t);
        CHECK(mismatches(*prog, points, 4, t) == 0);
    }
}

TEST_CASE("NaN distances take the scalar code's paths: the union's NaN rule, bounds, CSG",
          "[simd]") {
    test::SimdTargetGuard guard;
    // A function that is NaN on a slab of its ball (bvh_test.cpp's field), alone, intersected
    // with a sphere, and among bounded union operands.
    const std::string nan_fn =
        R"js({"type": "function", "sdf": "length(x, y, z) - 0.5 + 0 / (1 - step(0.2, x))", "lipschitz": 1, "bound": {"radius": 0.6})js";
    const std::string surfaces =
        R"([{"type": "sphere", "radius": 0.3, "material": "white", "transform": {"translate": [1, 0, 0]}}, )" +
        nan_fn +
        R"(, "material": "white"}, {"type": "intersection", "material": "white", "transform": {"translate": [-1, 0, 0]}, "children": [{"type": "sphere", "radius": 0.3}, )" +
        nan_fn +
        R"(}]}, {"type": "box", "half_extents": [0.2, 0.2, 0.2], "material": "white", "transform": {"translate": [0, 1, 0], "rotate": [10, 20, 30]}}])";
    const auto prog = test::compile_text(test::scene_json(surfaces));
    REQUIRE(marcher::simd_covers(*prog));
    const auto points = random_points(3000, 1.6f, 17);
    for (const auto& t : marcher::simd_available_targets()) {
        CAPTURE(t);
        CHECK(mismatches(*prog, points, 64, t) == 0);
    }
}

TEST_CASE("the Mandelbulb's lanes on the z axis, at the origin and at NaN, beside ordinary ones",
          "[simd]") {
    // The axis (rho = 0: phi taken as 0), the origin (r = 0: the orbit restarts at p every
    // iteration; for an integer power a plain step from z = 0 gives the restart's bits too, so
    // this checks the lanes around it more than the restart mask), points whose orbit escapes
    // at once and ones that never do, and NaN, mixed in one vector, so that each lane's mask
    // leaves its neighbours' values alone.
    test::SimdTargetGuard guard;
    std::vector<glm::vec3> points;
    const float nan = std::nanf("");
    for (float s : {-1.2f, -0.7f, -0.0f, 0.0f, 0.3f, 0.66f, 0.9f, 1.5f})
        for (const glm::vec3& q : {glm::vec3(0, 0, s), glm::vec3(0.4f, -0.3f, s),
                                   glm::vec3(-0.0f, 0.0f, s), glm::vec3(s, 0, 0)})
            points.push_back(q);
    points.push_back(glm::vec3(nan, 0.1f, 0.2f));
    points.push_back(glm::vec3(0.0f, 0.0f, nan));
    for (const char* power : {"8", "5", "2"}) {
        const auto prog = test::compile_text(
            test::scene_json(std::string(R"([{"type": "mandelbulb", "power": )") + power +
                             R"(, "iterations": 12, "bailout": 2, "material": "white"}])"));
        REQUIRE(marcher::simd_covers(*prog));
        for (const auto& t : marcher::simd_available_targets()) {
            CAPTURE(power, t);
            CHECK(mismatches(*prog, points, int(points.size()), t) == 0);
            CHECK(mismatches(*prog, points, 5, t) == 0);
        }
    }
}

TEST_CASE("programs with an opcode not yet vectorised are left to eval_batch, and say so",
          "[simd]") {
    // A power that is not an integer keeps the trigonometric form, whose acos, atan2 and pow
    // are glibc's.
    const auto prog = test::compile_text(test::scene_json(
        R"([{"type": "mandelbulb", "power": 7.5, "iterations": 6, "material": "white"}])"));
    std::string why;
    CHECK(!marcher::simd_covers(*prog, &why));
    CHECK(why == "Mandelbulb with a non-integer power");
    const auto transcendental = test::compile_text(test::scene_json(
        R"js([{"type": "function", "sdf": "length(x, y, z) - 1 + 0.01*exp(x)", "lipschitz": 2,
               "bound": {"radius": 1.1}, "material": "white"}])js"));
    CHECK(!marcher::simd_covers(*transcendental, &why));
    CHECK(why.find("transcendental") != std::string::npos);
    CHECK(marcher::simd_description(*prog) ==
          "eval_batch (Mandelbulb with a non-integer power not vectorised)");
    const auto spheres = test::compile_text(
        test::scene_json(R"([{"type": "sphere", "radius": 0.5, "material": "white"}])"));
    CHECK(marcher::simd_description(*spheres) == marcher::simd_target_name());
}

TEST_CASE("every shipped scene renders the same image with and without the SIMD interpreter",
          "[simd]") {
    test::SimdTargetGuard guard;
    // The precise preset (its march through the SIMD interpreter, its normals by AD), and
    // central-difference normals (their six probes through it too).
    marcher::MarchParams central = marcher::precise_preset().march;
    central.normals = marcher::Normals::Central;
    for (const auto& file : test::json_files_in(std::filesystem::path(test::kSourceDir) / "scenes"))
        for (const marcher::MarchParams& mp : {marcher::precise_preset().march, central}) {
            const scene::Scene s = scene::load_scene(file.string());
            const auto prog = marcher::compile(s, marcher::precise_preset().compile);
            const int w = 40, h = 24;
            std::vector<float> base(3 * w * h), simd(3 * w * h);
            marcher::set_simd_enabled(false);
            marcher::render_cpu(*prog, mp, {w, h, 1}, image::View{w, h, base.data()},
                                {.threads = 1});
            marcher::set_simd_enabled(true);
            marcher::render_cpu(*prog, mp, {w, h, 1}, image::View{w, h, simd.data()},
                                {.threads = 2});
            CAPTURE(file.filename().string(), marcher::simd_description(*prog));
            CHECK(base == simd);
        }
}
