// Tests of reference/blender/render_blender.h with the real Blender 3.4 (`blender` on PATH; the
// cases that need it pass with a warning where it is not installed): depth, normal, mask, id
// and colour against the Embree reference on the canonical analytic scenes, within what the
// stated tessellation explains; the normals material through the z-up conversion; the script's
// own refusal of a bad file; and the errors for a missing, failing or hung blender (fake
// programs named through RunnerOptions::binary).
#include "reference/blender/render_blender.h"
#include "reference/common/run_program.h"
#include "reference/common/view.h"
#include "reference/embree/render_embree.h"

#include "experiments/validate/compare.h"
#include "scenes/loader.h"
#include "tests/support/external_program.h"
#include "tests/support/temp_dir.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using reference::ToolError;
using reference::blender::BlenderOptions;
using reference::blender::render_blender;

bool have_blender() {
    return test::have_program("blender");
}

scene::Scene small(const std::string& name, int width) {
    scene::Scene s =
        scene::load_scene(std::string(MARCHLAB_SOURCE_DIR) + "/scenes/" + name + ".json");
    s.image.height = std::max(1, int(std::lround(double(width) * s.image.height / s.image.width)));
    s.image.width = width, s.image.spp = 1;
    return s;
}

scene::Scene one_sphere(const std::string& material) {
    return scene::parse_scene(R"({
      "camera": {"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 30},
      "image": {"width": 48, "height": 32},
      "background": {"type": "constant", "color": [0, 0, 0]},
      "materials": {"grey": {"type": "flat", "color": [0.25, 0.25, 0.25]},
                    "n": {"type": "normals"}},
      "surfaces": [{"type": "sphere", "radius": 0.5, "material": ")" +
                                  material + R"(", "transform": {"translate": [0.3, 0.2, -3]}}]})",
                              "one_sphere.json");
}

} // namespace

TEST_CASE("blender depth, normal, mask, id and colour agree with Embree within the tessellation "
          "bound on the canonical scenes",
          "[blender]") {
    if (!have_blender()) return;
    for (const char* name : {"spheres", "primitives", "csg", "boxes"}) {
        const scene::Scene s = small(name, 96);
        BlenderOptions opt;
        opt.max_distance = 100.0; // as the validation does (the marcher's t_max)
        image::AovImage bl(s.image.width, s.image.height, true),
            ref(s.image.width, s.image.height, true);
        const auto st = render_blender(s, bl, opt);
        reference::render_embree(s, ref, 2, 100.0);
        const validate::Comparison c = validate::compare(ref, bl, validate::scene_extent(s),
                                                         st.depth_bound, st.tessellation_bound);
        long long beyond = 0; // tessellation is part of the whole bound
        for (size_t i = 0; i < bl.pixels(); ++i)
            beyond += st.tessellation_bound[i] > st.depth_bound[i];
        CHECK(beyond == 0);
        REQUIRE(c.within_bound_percent);
        CAPTURE(name, c.only_a, c.only_b, *c.within_bound_percent, c.dz_relative.p99,
                c.bound_relative.p99, c.normal_deg.p99, c.psnr);
        CHECK(c.mask_disagreement_percent() <= 0.5);
        CHECK(*c.within_bound_percent >= 99.5);
        // The bound is tight enough to mean something: for the typical pixel, 2e-4 of the
        // extent. (Its p99 is larger: the offset term grows with distance at grazing angles,
        // as on the ground plane of boxes.json.)
        CHECK(c.bound_relative.median <= 2e-4);
        CHECK(c.normal_deg.p99 <= 0.5); // interpolated normals of the meshes
        CHECK(c.psnr >= 40.0);          // the same shading model in shader nodes
        long long same_id = 0, hits = 0;
        for (size_t i = 0; i < bl.pixels(); ++i)
            if (bl.mask[i] > 0.5f && ref.mask[i] > 0.5f) ++hits, same_id += bl.id[i] == ref.id[i];
        CHECK(double(same_id) >= 0.995 * double(hits));
    }
}

TEST_CASE("blender normals material shows marchlab's y-up normal, not Blender's z-up one",
          "[blender]") {
    if (!have_blender()) return;
    const scene::Scene s = one_sphere("n");
    image::AovImage bl(s.image.width, s.image.height, true);
    render_blender(s, bl);
    const reference::View view(s);
    int hits = 0;
    for (size_t i = 0; i < bl.pixels(); ++i) {
        if (bl.mask[i] < 0.5f) continue;
        ++hits;
        // The colour is (N + 1) / 2 of the normal the AOV reports (both through the axis swap),
        // and that normal faces the camera, which looks down marchlab's -z.
        for (int k = 0; k < 3; ++k)
            CHECK_THAT(bl.rgb[3 * i + k],
                       Catch::Matchers::WithinAbs(0.5 * (bl.normal[3 * i + k] + 1.0), 1e-4));
        CHECK(bl.normal[3 * i + 2] > 0.0f);
    }
    CHECK(hits > 50);
}

TEST_CASE("blender's script refuses a file that is not its scene format, in one line",
          "[blender]") {
    if (!have_blender()) return;
    test::TempDir dir;
    std::ofstream(dir.file("build_scene.py")) << reference::blender::build_scene_script();
    std::ofstream(dir.file("scene.json")) << R"({"format": "something else"})";
    CHECK_THROWS_MATCHES(reference::blender::run_blender({.workdir = dir.path().string(),
                                                          .script = "build_scene.py",
                                                          .scene_file = "scene.json",
                                                          .image_file = "image.exr"},
                                                         {}),
                         ToolError,
                         Catch::Matchers::Message("blender exited with status 2: scene.json: not "
                                                  "a marchlab-blender-scene version 1 file"));
}

TEST_CASE("blender missing, failing or hung gives one clear error", "[blender]") {
    const scene::Scene s = one_sphere("grey");
    image::AovImage img(s.image.width, s.image.height, true);
    test::TempDir dir;
    const auto script = [&](const std::string& name, const std::string& body) {
        return test::fake_program(dir.path(), name, body);
    };
    BlenderOptions opt;

    SECTION("not on PATH") {
        const test::ScopedPath path(dir.path().string());
        CHECK_THROWS_MATCHES(
            render_blender(s, img, opt), ToolError,
            Catch::Matchers::Message("blender: not found on PATH (apt-get install blender)"));
    }
    SECTION("a nonzero exit names the status and the script's line") {
        opt.runner.binary = script("fails", "echo 'Read prefs: x'\necho 'marchlab-blender: "
                                            "TypeError: boom' >&2\nexit 2");
        CHECK_THROWS_MATCHES(
            render_blender(s, img, opt), ToolError,
            Catch::Matchers::Message("blender exited with status 2: TypeError: boom"));
    }
    SECTION("a hung blender is stopped at the time limit") {
        opt.runner.binary = script("hangs", "exec sleep 60");
        opt.runner.timeout_s = 1;
        CHECK_THROWS_MATCHES(render_blender(s, img, opt), ToolError,
                             Catch::Matchers::Message("blender: timed out after 1 s"));
    }
    SECTION("exit 0 without results") {
        opt.runner.binary = script("silent", "exit 0");
        CHECK_THROWS_WITH(render_blender(s, img, opt),
                          Catch::Matchers::StartsWith("blender: its image cannot be read"));
    }
}
