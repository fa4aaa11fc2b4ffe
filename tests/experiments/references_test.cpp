// experiments/validate/references.h: how each reference renders a scene (the captions of the
// contact sheet and the summary) and what it refuses, asked of the reference's own scene
// translation.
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
    const auto blend = scene::parse_scene(test::scene_json(kBlendOnFloor), "blend.json");
    CHECK(validate::povray_isosurfaces(blend) == "surfaces[1]");
    CHECK(validate::method(blend, "povray") == "isosurface");
    CHECK(validate::caption(blend, "povray") == "POV-Ray (isosurface)");

    const auto spheres = scene::load_scene(std::string(test::kSourceDir) + "/scenes/spheres.json");
    CHECK(validate::povray_isosurfaces(spheres).empty());
    CHECK(validate::caption(spheres, "povray") == "POV-Ray (exact)");
    CHECK(validate::caption(spheres, "embree") == "Embree (exact)");
    CHECK(validate::caption(spheres, "blender") == "Blender (meshes)");

    const auto perturbed =
        scene::load_scene(std::string(test::kSourceDir) + "/tests/data/perturbed.json");
    CHECK(validate::caption(perturbed, "povray") == "POV-Ray (isosurface)");
}

TEST_CASE("validate asks each reference whether it takes a scene, naming the node it refuses",
          "[validate]") {
    const auto blend = scene::parse_scene(test::scene_json(kBlendOnFloor), "blend.json");
    const auto embree = validate::refusal(blend, "embree");
    REQUIRE(embree);
    CHECK_THAT(*embree, Contains("surfaces[1]") && Contains("smooth_union"));
    REQUIRE(validate::refusal(blend, "blender"));
    CHECK_THAT(*validate::refusal(blend, "blender"), Contains("surfaces[1]"));
    CHECK_FALSE(validate::refusal(blend, "povray"));

    const auto spheres = scene::load_scene(std::string(test::kSourceDir) + "/scenes/spheres.json");
    for (const auto& name : validate::reference_names()) {
        CAPTURE(name);
        CHECK_FALSE(validate::refusal(spheres, name));
    }

    // No reference has the Mandelbulb.
    const auto bulb =
        scene::parse_scene(test::scene_json(R"([{"type": "mandelbulb", "material": "n",
                              "transform": {"translate": [0, 0, -3]}}])"),
                           "bulb.json");
    for (const auto& name : validate::reference_names()) {
        CAPTURE(name);
        REQUIRE(validate::refusal(bulb, name));
        CHECK_THAT(*validate::refusal(bulb, name), Contains("surfaces[0]"));
    }
}
