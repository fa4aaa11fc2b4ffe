// marcher/simd_gradient.h: the leaves' distances and AD gradients in SIMD lanes equal the scalar
// Dual code's (evaluate_with_gradient) bit for bit on every Highway target this CPU runs, at
// random points and at the kinks where dual.h's conventions decide (abs at 0, a box's faces,
// edges and centre, a sphere's centre; a displaced sphere's noise cut), in both leaf frames and
// through whole programs (scenes/displacement.json among them).
#include "marcher/eval_batch_gradient.h"
#include "marcher/eval_gradient.h"
#include "marcher/preset.h"
#include "marcher/simd_eval.h"
#include "marcher/simd_gradient.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"
#include "tests/support/simd_targets.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

// Points in batches of n through evaluate_batch_with_gradient against evaluate_with_gradient;
// returns the points whose value, gradient or leaf differ in any bit.
int mismatches(const marcher::Program& prog, const std::vector<glm::vec3>& points, int n) {
    int bad = 0;
    for (size_t first = 0; first < points.size(); first += size_t(n)) {
        const int count = int(std::min(points.size() - first, size_t(n)));
        const marcher::PointBatch pts = test::point_batch(points, first, count);
        marcher::GradSample got[marcher::kBatch];
        marcher::evaluate_batch_with_gradient(prog, pts, count, got);
        for (int i = 0; i < count; ++i) {
            const glm::vec3 p = points[first + size_t(i)];
            const marcher::GradSample want = marcher::evaluate_with_gradient(prog, p);
            const marcher::GradSample& g = got[i];
            if (test::same_or_both_nan(g.d, want.d) &&
                test::same_or_both_nan(g.grad.x, want.grad.x) &&
                test::same_or_both_nan(g.grad.y, want.grad.y) &&
                test::same_or_both_nan(g.grad.z, want.grad.z) && g.leaf == want.leaf)
                continue;
            if (++bad <= 3) {
                CAPTURE(p.x, p.y, p.z, g.d, want.d, g.grad.x, want.grad.x, g.grad.y, want.grad.y,
                        g.grad.z, want.grad.z, g.leaf, want.leaf);
                FAIL_CHECK("SIMD gradient differs from evaluate_with_gradient");
            }
        }
    }
    return bad;
}

// Random points around the leaf, and the kinks: the box's faces, edges, corners and centre
// (q = 0 and abs at 0), the coordinate planes, the origin.
std::vector<glm::vec3> points_around(glm::vec3 centre) {
    std::vector<glm::vec3> pts;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f);
    for (int i = 0; i < 700; ++i) pts.push_back(centre + glm::vec3(u(rng), u(rng), u(rng)));
    const float k[] = {-0.4f, -0.3f, 0.0f, -0.0f, 0.3f, 0.4f, 0.5f};
    for (float x : k)
        for (float y : k)
            for (float z : k) pts.push_back(centre + glm::vec3(x, y, z));
    pts.push_back(glm::vec3(0.0f));
    return pts;
}

// Points around a displaced sphere of world radius `radius` whose noise reaches `reach` (world
// units): inside, in the shell, across the cut at radius + 2 reach where the noise is no longer
// evaluated, far beyond, and the centre, shuffled so that vectors mix lanes on both sides of
// the cut (and lanes far enough out that their lattice cell overflows an int).
std::vector<glm::vec3> points_displaced(glm::vec3 centre, float radius, float reach) {
    std::vector<glm::vec3> pts;
    std::mt19937 rng(23);
    std::normal_distribution<float> gauss;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const auto dir = [&] {
        const glm::vec3 d(gauss(rng), gauss(rng), gauss(rng));
        return d / glm::length(d);
    };
    const float cut = radius + 2.0f * reach;
    for (int i = 0; i < 600; ++i) pts.push_back(centre + dir() * (u(rng) * (cut + 2.0f * reach)));
    for (int i = 0; i < 200; ++i) // within 1 % of the cut
        pts.push_back(centre + dir() * (cut * (0.99f + 0.02f * u(rng))));
    for (int i = 0; i < 100; ++i) pts.push_back(centre + dir() * (cut + 10.0f * u(rng)));
    for (const float far : {1e3f, 1e6f, 1e10f}) pts.push_back(centre + dir() * far);
    pts.push_back(centre);
    std::shuffle(pts.begin(), pts.end(), rng);
    return pts;
}

} // namespace

TEST_CASE("leaf gradients in SIMD lanes equal the scalar Dual code's on every target",
          "[simd][gradient]") {
    test::SimdTargetGuard guard;
    marcher::simd_force_target("");
    const std::vector<std::string> targets = marcher::simd_available_targets();
    // each leaf translated only, and rotated and scaled (the full similarity's 3x3 product and
    // the gradient's map back); a box with half extents 0.3, 0.4, 0.5 has faces at the kinks
    const char* transforms[] = {
        R"("translate": [0.2, -0.1, -2])",
        R"("translate": [0.2, -0.1, -2], "rotate": [30, 45, 10], "scale": 1.7)"};
    const char* leaves[] = {R"("type": "sphere", "radius": 0.5)",
                            R"("type": "box", "half_extents": [0.3, 0.4, 0.5])",
                            R"("type": "plane", "normal": [0, 1, 0], "offset": -0.5)"};
    for (const char* leaf : leaves)
        for (const char* xf : transforms) {
            const std::string json =
                std::string("[{") + leaf + R"(, "material": "phong", "transform": {)" + xf + "}}]";
            const auto prog = test::compile_surfaces(json);
            const std::vector<glm::vec3> pts = points_around(glm::vec3(0.2f, -0.1f, -2.0f));
            for (const std::string& target : targets)
                for (const int n : {1, 5, 16, 17, 64}) {
                    REQUIRE(marcher::simd_force_target(target));
                    CAPTURE(leaf, xf, target, n);
                    CHECK(mismatches(*prog, pts, n) == 0);
                }
        }
}

TEST_CASE("displaced spheres' gradients in SIMD lanes equal the scalar Dual code's on every "
          "target",
          "[simd][gradient]") {
    test::SimdTargetGuard guard;
    marcher::simd_force_target("");
    const std::vector<std::string> targets = marcher::simd_available_targets();
    struct Leaf {
        std::string json;
        float radius, reach; // local units
    };
    const float kBound = 2.4494898f; // sdf_procedural.h's kPerlinBound
    const Leaf leaves[] = {
        {R"("type": "perturbed_sphere", "radius": 1.0, "amplitude": 0.12, "frequency": 10, "phase": 0)",
         1.0f, 0.12f},
        {R"("type": "perturbed_sphere", "radius": 0.5, "amplitude": -0.2, "frequency": 3, "phase": 0.7)",
         0.5f, 0.2f},
        {R"("type": "perturbed_sphere", "radius": 2.0, "amplitude": 0.05, "frequency": 25, "phase": 1.3)",
         2.0f, 0.05f},
        {R"("type": "perlin_sphere", "radius": 1.0, "amplitude": 0.15, "frequency": 3, "octaves": 4)",
         1.0f, 0.15f * kBound},
        {R"("type": "perlin_sphere", "radius": 0.6, "amplitude": -0.3, "frequency": 1.5, "octaves": 1)",
         0.6f, 0.3f * kBound},
        {R"("type": "perlin_sphere", "radius": 1.5, "amplitude": 0.08, "frequency": 7, "octaves": 6)",
         1.5f, 0.08f * kBound},
        {R"("type": "perlin_sphere", "radius": 0.8, "amplitude": 0.1, "frequency": 2, "octaves": 2)",
         0.8f, 0.1f * kBound}};
    struct Frame {
        const char* json;
        float scale;
    };
    const Frame frames[] = {
        {R"("translate": [0.2, -0.1, -2])", 1.0f},
        {R"("translate": [0.2, -0.1, -2], "rotate": [30, 45, 10], "scale": 1.7)", 1.7f}};
    for (const Leaf& leaf : leaves)
        for (const Frame& xf : frames) {
            const std::string json =
                "[{" + leaf.json + R"(, "material": "phong", "transform": {)" + xf.json + "}}]";
            const auto prog = test::compile_surfaces(json);
            const std::vector<glm::vec3> pts = points_displaced(
                glm::vec3(0.2f, -0.1f, -2.0f), leaf.radius * xf.scale, leaf.reach * xf.scale);
            for (const std::string& target : targets)
                for (const int n : {1, 5, 16, 17, 64}) {
                    REQUIRE(marcher::simd_force_target(target));
                    CAPTURE(leaf.json, xf.json, target, n);
                    CHECK(mismatches(*prog, pts, n) == 0);
                }
        }
}

TEST_CASE("the displacement scene keeps the batched gradients' bits", "[simd][gradient]") {
    // scenes/displacement.json as marchlab renders it (the precise preset's compile options):
    // both displaced spheres inside the interpreter, on every target
    test::SimdTargetGuard guard;
    const scene::Scene scn =
        scene::load_scene(std::string(test::kSourceDir) + "/scenes/displacement.json");
    const auto prog = marcher::compile(scn, marcher::precise_preset().compile);
    std::vector<glm::vec3> pts = points_displaced(glm::vec3(-1.25f, 0.0f, 0.0f), 1.0f, 0.12f);
    const std::vector<glm::vec3> right =
        points_displaced(glm::vec3(1.25f, 0.0f, 0.0f), 1.0f, 0.15f * 2.4494898f);
    pts.insert(pts.end(), right.begin(), right.end());
    std::shuffle(pts.begin(), pts.end(), std::mt19937(5));
    marcher::simd_force_target("");
    for (const std::string& target : marcher::simd_available_targets())
        for (const int n : {17, 64}) {
            REQUIRE(marcher::simd_force_target(target));
            CAPTURE(target, n);
            CHECK(mismatches(*prog, pts, n) == 0);
        }
}

TEST_CASE("whole programs of boxes, spheres and planes keep the batched gradients' bits",
          "[simd][gradient]") {
    // CSG over the covered leaves (hard and smooth, bounds guarding them): the SIMD leaves
    // inside eval_batch_gradient.h's interpreter, against the scalar one.
    test::SimdTargetGuard guard;
    const auto prog = test::compile_surfaces(R"([
      {"type": "smooth_union", "k": 0.2, "material": "phong", "children": [
        {"type": "box", "half_extents": [0.3, 0.3, 0.3], "transform": {"translate": [0, 0, -2], "rotate": [20, 30, 0]}},
        {"type": "sphere", "radius": 0.35, "transform": {"translate": [0.3, 0.2, -2]}}]},
      {"type": "difference", "material": "phong", "children": [
        {"type": "plane", "normal": [0, 1, 0], "offset": -0.8},
        {"type": "box", "half_extents": [0.4, 0.2, 0.4], "transform": {"translate": [-0.6, -0.8, -2]}}]},
      {"type": "box", "half_extents": [0.1, 0.6, 0.1], "material": "phong", "transform": {"translate": [0.9, 0, -2.5]}}])");
    const std::vector<glm::vec3> pts = points_around(glm::vec3(0.0f, -0.3f, -2.0f));
    marcher::simd_force_target("");
    for (const std::string& target : marcher::simd_available_targets()) {
        REQUIRE(marcher::simd_force_target(target));
        CAPTURE(target);
        CHECK(mismatches(*prog, pts, 64) == 0);
    }
}

TEST_CASE("leaves without a SIMD gradient are left to the lane loop", "[simd][gradient]") {
    test::SimdTargetGuard guard;
    const auto prog = test::compile_surfaces(
        R"([{"type": "capped_cylinder", "radius": 0.2, "height": 1.2, "material": "phong"}])");
    marcher::PointBatch pts{};
    float v[marcher::kBatch], g[marcher::kBatch];
    int tag[marcher::kBatch];
    int leaf = -1;
    for (int c = 0; c < prog->count; ++c)
        if (prog->code[c].op == marcher::Op::CappedCylinder) leaf = c;
    REQUIRE(leaf >= 0);
    CHECK(!marcher::simd_leaf_gradient(*prog, prog->code[leaf], leaf, pts, 4, v, g, g, g, tag));
    marcher::set_simd_enabled(false); // and none at all with SIMD off
    for (int c = 0; c < prog->count; ++c)
        CHECK(!marcher::simd_leaf_gradient(*prog, prog->code[c], c, pts, 4, v, g, g, g, tag));
}

TEST_CASE("SIMD gradients at exact kinks, at the displaced spheres' cut, beyond an int's cells "
          "and at non-finite points",
          "[simd][gradient]") {
    // Leaves at the origin with dyadic sizes, so that the grid points land exactly on faces,
    // edges, corners, ties of q and local -0 (abs at -0); displaced spheres at the origin, on
    // the axis at their cut len - (r + reach) > reach and one float either side (on the axis
    // len is |x| exactly); a Perlin sphere whose frequency puts its cells past 2^31 inside the
    // cut (perlin_cell); NaN, infinite and huge points. Each covered op must also take the
    // SIMD path, not fall back to the lane loop.
    test::SimdTargetGuard guard;
    marcher::simd_force_target("");
    const std::vector<std::string> targets = marcher::simd_available_targets();
    std::vector<glm::vec3> grid;
    const float k[] = {-1.0f, -0.75f, -0.5f, -0.25f, -0.0f, 0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    for (float x : k)
        for (float y : k)
            for (float z : k) grid.push_back({x, y, z});
    const float inf = INFINITY, nan = NAN;
    const std::vector<glm::vec3> odd = {
        {nan, 0.0f, 0.0f},   {0.1f, nan, 0.2f},     {inf, 0.0f, 0.0f},  {-inf, 1.0f, 2.0f},
        {1e30f, 0.0f, 0.0f}, {0.0f, -1e30f, 1e30f}, {3e9f, 0.5f, 0.25f}};
    grid.insert(grid.end(), odd.begin(), odd.end());
    struct Case {
        const char* json;
        float cut; // on-axis x of the displaced sphere's cut, or 0
    };
    const float perturbed_cut = (1.0f + 0.12f) + 0.12f;
    const float perlin_cut = (0.5f + 0.1f * 2.4494898f) + 0.1f * 2.4494898f;
    const Case cases[] = {
        {R"("type": "box", "half_extents": [0.25, 0.5, 0.75])", 0.0f},
        {R"("type": "sphere", "radius": 0.5)", 0.0f},
        {R"("type": "plane", "normal": [0, 1, 0], "offset": 0)", 0.0f},
        {R"("type": "perturbed_sphere", "radius": 1.0, "amplitude": 0.12, "frequency": 10, "phase": 0.5)",
         perturbed_cut},
        {R"("type": "perlin_sphere", "radius": 0.5, "amplitude": 0.1, "frequency": 3, "octaves": 3)",
         perlin_cut},
        // radius 1: grid points inside it with a coordinate of 0.75 or more have cells past 2^31
        {R"("type": "perlin_sphere", "radius": 1.0, "amplitude": 0.1, "frequency": 3e9, "octaves": 1)",
         0.0f},
    };
    for (const Case& c : cases) {
        const auto prog =
            test::compile_surfaces(std::string("[{") + c.json + R"(, "material": "phong"}])");
        std::vector<glm::vec3> pts = grid;
        if (c.cut > 0.0f)
            for (const float x : {std::nextafter(c.cut, 0.0f), c.cut, std::nextafter(c.cut, 2.0f)})
                for (const float sign : {1.0f, -1.0f}) pts.push_back({sign * x, 0.0f, 0.0f});
        int leaf = -1;
        for (int i = 0; i < prog->count; ++i)
            if (marcher::is_leaf(prog->code[i].op)) leaf = i;
        REQUIRE(leaf >= 0);
        for (const std::string& target : targets) {
            REQUIRE(marcher::simd_force_target(target));
            CAPTURE(c.json, target);
            marcher::PointBatch batch{};
            float v[marcher::kBatch], g[marcher::kBatch];
            int tag[marcher::kBatch];
            CHECK(marcher::simd_leaf_gradient(*prog, prog->code[leaf], leaf, batch, 4, v, g, g, g,
                                              tag));
            for (const int n : {7, 64}) CHECK(mismatches(*prog, pts, n) == 0);
        }
    }
}
