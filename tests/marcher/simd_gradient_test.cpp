// marcher/simd_gradient.h: the leaves' distances and AD gradients in SIMD lanes equal the scalar
// Dual code's (evaluate_with_gradient) bit for bit on every Highway target this CPU runs, at
// random points and at the kinks where dual.h's conventions decide (abs at 0, a box's faces,
// edges and centre, a sphere's centre), in both leaf frames and through whole programs.
#include "marcher/eval_batch_gradient.h"
#include "marcher/eval_gradient.h"
#include "marcher/simd_eval.h"
#include "marcher/simd_gradient.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

struct TargetGuard {
    ~TargetGuard() {
        marcher::simd_force_target("");
        marcher::set_simd_enabled(true);
    }
};

bool same(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// Points in batches of n through evaluate_batch_with_gradient against evaluate_with_gradient;
// returns the points whose value, gradient or leaf differ in any bit.
int mismatches(const marcher::Program& prog, const std::vector<glm::vec3>& points, int n) {
    int bad = 0;
    for (size_t first = 0; first < points.size(); first += size_t(n)) {
        const int count = int(std::min(points.size() - first, size_t(n)));
        marcher::PointBatch pts;
        for (int i = 0; i < count; ++i) {
            const glm::vec3 p = points[first + size_t(i)];
            pts.x[i] = p.x, pts.y[i] = p.y, pts.z[i] = p.z;
        }
        marcher::GradSample got[marcher::kBatch];
        marcher::evaluate_batch_with_gradient(prog, pts, count, got);
        for (int i = 0; i < count; ++i) {
            const glm::vec3 p = points[first + size_t(i)];
            const marcher::GradSample want = marcher::evaluate_with_gradient(prog, p);
            const marcher::GradSample& g = got[i];
            if (same(g.d, want.d) && same(g.grad.x, want.grad.x) && same(g.grad.y, want.grad.y) &&
                same(g.grad.z, want.grad.z) && g.leaf == want.leaf)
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

} // namespace

TEST_CASE("leaf gradients in SIMD lanes equal the scalar Dual code's on every target",
          "[simd][gradient]") {
    TargetGuard guard;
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

TEST_CASE("whole programs of boxes, spheres and planes keep the batched gradients' bits",
          "[simd][gradient]") {
    // CSG over the covered leaves (hard and smooth, bounds guarding them): the SIMD leaves
    // inside eval_batch_gradient.h's interpreter, against the scalar one.
    TargetGuard guard;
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
    TargetGuard guard;
    const auto prog = test::compile_surfaces(
        R"([{"type": "capped_cylinder", "radius": 0.2, "height": 1.2, "material": "phong"}])");
    marcher::PointBatch pts{};
    float v[marcher::kBatch], g[marcher::kBatch];
    int tag[marcher::kBatch];
    int leaf = -1;
    for (int c = 0; c < prog->count; ++c)
        if (prog->code[c].op == marcher::Op::CappedCylinder) leaf = c;
    REQUIRE(leaf >= 0);
    CHECK(!marcher::simd_leaf_gradient(prog->code[leaf], leaf, pts, 4, v, g, g, g, tag));
    marcher::set_simd_enabled(false); // and none at all with SIMD off
    for (int c = 0; c < prog->count; ++c)
        CHECK(!marcher::simd_leaf_gradient(prog->code[c], c, pts, 4, v, g, g, g, tag));
}
