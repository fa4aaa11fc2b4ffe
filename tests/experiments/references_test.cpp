// experiments/validate/references.h: how each reference renders a scene (the captions of the
// contact sheet and the summary) and what it refuses, read from render::reference_support
// (the references' own dry runs, which `marchlab check` reports too).
#include "experiments/validate/references.h"

#include "scenes/loader.h"
#include "tests/support/scene_text.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

using Catch::Matchers::Contains;

namespace {

// surfaces[0] a plane (exact everywhere), surfaces[1] a smooth union with k > 0 (no exact
// form: POV-Ray's isosurface), surfaces[2] a hard union (exact).
const char* const kBlendOnFloor = R"([
    {"type": "plane", "offset": -1, "material": "n"},
    {"type": "smooth_union", "k": 0.3, "material": "n", "children": [
        {"type": "sphere", "radius": 0.5, "transform": {"translate": [-0.3, 0, -3]}},
        {"type": "sphere", "radius": 0.5, "transform": {"translate": [0.3, 0, -3]}}]},
    {"type": "union", "material": "n", "children": [
        {"type": "box", "half_extents": [0.2, 0.2, 0.2], "transform": {"translate": [1, 0, -3]}}]}
])";

} // namespace

TEST_CASE("validate captions POV-Ray's isosurfaces as such, and exact objects as exact",
          "[validate]") {
    const validate::Support blend(
        scene::parse_scene(test::scene_json(kBlendOnFloor), "blend.json")); // outlives its scene
    CHECK(blend.povray_isosurfaces() == "surfaces[1]");
    CHECK(blend.method("povray") == "isosurface");
    CHECK(blend.caption("povray") == "POV-Ray (isosurface)");

    const validate::Support spheres(
        scene::load_scene(std::string(test::kSourceDir) + "/scenes/spheres.json"));
    CHECK(spheres.povray_isosurfaces().empty());
    CHECK(spheres.caption("povray") == "POV-Ray (exact)");
    CHECK(spheres.caption("embree") == "Embree (exact)");
    CHECK(spheres.caption("blender") == "Blender (meshes)");

    const validate::Support perturbed(
        scene::load_scene(std::string(test::kSourceDir) + "/tests/data/perturbed.json"));
    CHECK(perturbed.caption("povray") == "POV-Ray (isosurface)");
}

TEST_CASE("validate asks each reference whether it takes a scene, naming the node it refuses",
          "[validate]") {
    const auto blend_scene = scene::parse_scene(test::scene_json(kBlendOnFloor), "blend.json");
    const validate::Support blend(blend_scene);
    const auto embree = blend.refusal("embree");
    REQUIRE(embree);
    CHECK_THAT(*embree, Contains("surfaces[1]") && Contains("smooth_union"));
    REQUIRE(blend.refusal("blender"));
    CHECK_THAT(*blend.refusal("blender"), Contains("surfaces[1]"));
    CHECK_FALSE(blend.refusal("povray"));
    // The same answers as `marchlab check`'s, word for word: one set of dry runs.
    const auto support = render::reference_support(blend_scene);
    REQUIRE(support.size() == 3);
    CHECK(*embree == support[0].refusal);
    CHECK(*blend.refusal("blender") == support[2].refusal);

    const validate::Support spheres(
        scene::load_scene(std::string(test::kSourceDir) + "/scenes/spheres.json"));
    for (const auto& name : validate::reference_names()) {
        CAPTURE(name);
        CHECK_FALSE(spheres.refusal(name));
    }

    // No reference has the Mandelbulb.
    const auto bulb =
        scene::parse_scene(test::scene_json(R"([{"type": "mandelbulb", "material": "n",
                              "transform": {"translate": [0, 0, -3]}}])"),
                           "bulb.json");
    const validate::Support bulb_support(bulb);
    for (const auto& name : validate::reference_names()) {
        CAPTURE(name);
        REQUIRE(bulb_support.refusal(name));
        CHECK_THAT(*bulb_support.refusal(name), Contains("surfaces[0]"));
    }
}
