// marcher/compile.h: transforms, CSG flattening, materials and capacities, checked through
// distances that follow from the geometry by hand.
#include "marcher/compile.h"
#include "marcher/eval.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using Catch::Matchers::WithinAbs;

namespace {
float dist(const marcher::Program& p, glm::vec3 q) {
    return marcher::evaluate(p, q).d;
}
} // namespace

TEST_CASE("translate and scale move and resize a sphere exactly", "[compile][transform]") {
    const auto p = test::compile_surfaces(
        R"([{"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [1, 2, 3], "scale": 2}}])");
    // A sphere of radius 1 at (1, 2, 3).
    CHECK_THAT(dist(*p, {1, 2, 3}), WithinAbs(-1.0, 1e-6));
    CHECK_THAT(dist(*p, {4, 2, 3}), WithinAbs(2.0, 1e-6));
    CHECK_THAT(dist(*p, {1, 2, 1.5f}), WithinAbs(0.5, 1e-6));
}

TEST_CASE("rotations apply about x, then y, then z, in degrees", "[compile][transform]") {
    auto rod = [](const char* half_extents, const char* rotate) {
        return test::compile_surfaces(
            std::string(R"([{"type": "box", "material": "white", "half_extents": )") +
            half_extents + R"(, "transform": {"rotate": )" + rotate + "}}]");
    };
    // About z by 90 (right-handed): a rod along x lies along y.
    const auto z90 = rod("[1, 0.1, 0.1]", "[0, 0, 90]");
    CHECK_THAT(dist(*z90, {0, 1, 0}), WithinAbs(0.0, 1e-5));
    CHECK_THAT(dist(*z90, {1, 0, 0}), WithinAbs(0.9, 1e-5));
    // About y by 90: +x goes to -z.
    const auto y90 = rod("[1, 0.1, 0.1]", "[0, 90, 0]");
    CHECK_THAT(dist(*y90, {0, 0, -1}), WithinAbs(0.0, 1e-5));
    // A rod along y under [90, 0, 90]: x first takes +y to +z, and z then leaves it there.
    // (z first would take +y to -x, where x would leave it.)
    const auto xz = rod("[0.1, 1, 0.1]", "[90, 0, 90]");
    CHECK_THAT(dist(*xz, {0, 0, 1}), WithinAbs(0.0, 1e-5));
    CHECK_THAT(dist(*xz, {1, 0, 0}), WithinAbs(0.9, 1e-5));
}

TEST_CASE("transforms of CSG nodes compose with their children's", "[compile][transform]") {
    const auto p = test::compile_surfaces(R"([{"type": "union", "material": "white",
        "transform": {"translate": [0, 0, -5], "rotate": [0, 90, 0], "scale": 2},
        "children": [{"type": "sphere", "radius": 0.25, "transform": {"translate": [1, 0, 0]}}]}])");
    // Child centre: local (1,0,0) -> scaled (2,0,0) -> rotated about y by 90 to (0,0,-2) ->
    // translated to (0,0,-7); radius 0.5.
    CHECK_THAT(dist(*p, {0, 0, -7}), WithinAbs(-0.5, 1e-5));
    CHECK_THAT(dist(*p, {0, 0, -9}), WithinAbs(1.5, 1e-5));
}

TEST_CASE("n-ary CSG folds left: difference removes every later child", "[compile][csg]") {
    const auto p =
        test::compile_surfaces(R"([{"type": "difference", "material": "white", "children": [
        {"type": "box", "half_extents": [2, 1, 1]},
        {"type": "sphere", "radius": 0.5, "transform": {"translate": [-1, 0, 0]}},
        {"type": "sphere", "radius": 0.5, "transform": {"translate": [1, 0, 0]}}]}])");
    CHECK(dist(*p, {-1, 0, 0}) > 0.0f); // both holes are carved
    CHECK(dist(*p, {1, 0, 0}) > 0.0f);
    CHECK(dist(*p, {0, 0, 0}) < 0.0f); // the box between them stays
    CHECK_THAT(dist(*p, {1, 0, 0}), WithinAbs(0.5, 1e-6));

    const auto inter =
        test::compile_surfaces(R"([{"type": "intersection", "material": "white", "children": [
        {"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 1, "transform": {"translate": [1, 0, 0]}},
        {"type": "box", "half_extents": [5, 5, 0.1]}]}])");
    CHECK(dist(*inter, {0.5f, 0, 0}) < 0.0f);
    CHECK(dist(*inter, {0.5f, 0, 0.5f}) > 0.0f); // cut by the slab
    CHECK(dist(*inter, {-0.5f, 0, 0}) > 0.0f);   // outside the second sphere
}

TEST_CASE("leaves inherit the nearest material and report their top-level surface", "[compile]") {
    const auto p = test::compile_surfaces(R"([
        {"type": "sphere", "radius": 1, "material": "n"},
        {"type": "union", "material": "phong", "children": [
          {"type": "sphere", "radius": 1},
          {"type": "sphere", "radius": 1, "material": "white"}]}])");
    int leaves = 0;
    const std::string names[] = {"n", "phong", "white"}; // materials are indexed by name order
    const int expect_material[] = {0, 1, 2};
    const int expect_surface[] = {0, 1, 1};
    for (int i = 0; i < p->count; ++i) {
        if (!marcher::is_leaf(p->code[i].op)) continue;
        CAPTURE(i, leaves);
        CHECK(p->code[i].material == expect_material[leaves]);
        CHECK(p->code[i].surface == expect_surface[leaves]);
        ++leaves;
    }
    CHECK(leaves == 3);
    CHECK(p->materials[1].kind == marcher::MaterialKind::Diffuse);
}

TEST_CASE("a scene with no surfaces evaluates as empty space", "[compile]") {
    const auto p = test::compile_surfaces("[]");
    CHECK(p->count == 0);
    CHECK(marcher::evaluate(*p, glm::vec3(0.0f)).d >= marcher::kFarAway);
}

TEST_CASE("a scene of thousands of surfaces compiles, materials and lights as many as given, "
          "and only a stack too deep is refused, with the node's path",
          "[compile]") {
    // 3000 unit spheres on a line, 3 apart, each its own material; 40 lights. The SDF at a
    // point is the distance to the nearest centre less 1, and the leaf hit is that sphere's.
    const int n = 3000;
    std::string surfaces = "[", materials = "{";
    for (int i = 0; i < n; ++i) {
        surfaces += std::string(i ? "," : "") +
                    R"({"type": "sphere", "radius": 1, "material": "m)" + std::to_string(i) +
                    R"(", "transform": {"translate": [)" + std::to_string(3 * i) + ", 0, 0]}}";
        materials += std::string(i ? "," : "") + "\"m" + std::to_string(i) +
                     R"(": {"type": "flat", "color": [1, 0, 0]})";
    }
    std::string lights = "[";
    for (int i = 0; i < 40; ++i)
        lights += std::string(i ? "," : "") + R"({"type": "directional", "direction": [0, 1, 0]})";
    const std::string text = R"({"camera": {"lookfrom": [0, 0, 5], "lookat": [0, 0, 0], "vfov": 40},
        "image": {"width": 4, "height": 4}, "lights": )" +
                             lights + "], \"materials\": " + materials +
                             "}, \"surfaces\": " + surfaces + "]}";
    const scene::Scene desc = scene::parse_scene(text, "many.json");
    const auto p = marcher::compile(desc);
    CHECK(p->material_count == n);
    CHECK(p->light_count == 40);
    CHECK(p->options.bounds);
    for (const float x : {0.0f, 1.4f, 4500.0f, 8996.9f, -2.0f}) {
        const marcher::Sample e = marcher::evaluate(*p, glm::vec3(x, 0.5f, 0.0f));
        const int nearest = std::clamp(int(std::lround(x / 3.0f)), 0, n - 1);
        CAPTURE(x, e.d);
        CHECK_THAT(double(e.d), Catch::Matchers::WithinAbs(
                                    std::hypot(double(x) - 3.0 * nearest, 0.5) - 1.0, 1e-3));
        CHECK(p->code[e.leaf].surface == nearest);
        CHECK(desc.materials.at(size_t(p->code[e.leaf].material)).name ==
              "m" + std::to_string(nearest));
    }

    // Right-nested unions need one stack slot per level.
    std::string deep = R"({"type": "sphere", "radius": 1})";
    for (int i = 0; i < marcher::kMaxStack + 1; ++i)
        deep = R"({"type": "union", "children": [{"type": "sphere", "radius": 1}, )" + deep + "]}";
    deep = R"([{"type": "union", "material": "white", "children": [)" + deep + "]}]";
    REQUIRE_THROWS_WITH(test::compile_surfaces(deep),
                        Catch::Matchers::Contains("nested too deeply"));
}

TEST_CASE("a smooth blend's k scales with the transforms above it", "[compile][csg]") {
    // Two unit spheres 2 apart blended with k = 0.6, then the whole node scaled by 2: the
    // result must be the same shape at twice the size, so k acts as 1.2 in world units.
    const auto scaled =
        test::compile_surfaces(R"([{"type": "smooth_union", "k": 0.6, "material": "white",
        "transform": {"scale": 2}, "children": [
          {"type": "sphere", "radius": 1, "transform": {"translate": [-1, 0, 0]}},
          {"type": "sphere", "radius": 1, "transform": {"translate": [1, 0, 0]}}]}])");
    const auto big =
        test::compile_surfaces(R"([{"type": "smooth_union", "k": 1.2, "material": "white",
        "children": [
          {"type": "sphere", "radius": 2, "transform": {"translate": [-2, 0, 0]}},
          {"type": "sphere", "radius": 2, "transform": {"translate": [2, 0, 0]}}]}])");
    for (const glm::vec3 p :
         {glm::vec3(0, 2.1f, 0), glm::vec3(0.3f, 1.5f, 0.4f), glm::vec3(3, 3, 0)}) {
        CAPTURE(p.x, p.y, p.z);
        CHECK_THAT(dist(*scaled, p), WithinAbs(dist(*big, p), 1e-5));
    }
    // At the waist (0, y, 0) both spheres are at distance sqrt(4 + y^2) - 2; the blend lowers
    // it by h^2 / (4k) with h = k there (equal operands).
    const float y = 2.1f, d = std::sqrt(4.0f + y * y) - 2.0f;
    CHECK_THAT(dist(*scaled, {0, y, 0}), WithinAbs(d - 1.2f / 4.0f, 1e-5));
}
