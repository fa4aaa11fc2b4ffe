// Tests of reference/povray/render_povray.h with the real POV-Ray 3.7 (`povray` on PATH; the
// cases that need it pass with a warning where it is not installed): the camera convention on
// an off-centre sphere, depth, normal, mask and id against the Embree reference on the
// canonical analytic scenes, colour and gamma, and the errors for a missing, failing or hung
// povray (fake programs named through RunnerOptions::binary).
#include "reference/common/run_program.h"
#include "reference/embree/render_embree.h"
#include "reference/povray/render_povray.h"

#include "experiments/validate/compare.h"
#include "scenes/loader.h"
#include "tests/support/external_program.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using reference::povray::PovrayError;
using reference::povray::PovrayOptions;
using reference::povray::render_povray;

bool have_povray() {
    return test::have_program("povray");
}

image::AovImage render_pov(const scene::Scene& s, const PovrayOptions& opt = {}) {
    image::AovImage img(s.image.width, s.image.height, true);
    render_povray(s, img, opt);
    return img;
}
image::AovImage render_ref(const scene::Scene& s) {
    image::AovImage img(s.image.width, s.image.height, true);
    reference::render_embree(s, img, 2);
    return img;
}

// One small flat sphere at (0.6, 0.3, -3), right of and above the view axis, on black.
scene::Scene off_centre_sphere() {
    return scene::parse_scene(R"({
      "camera": {"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 30},
      "image": {"width": 64, "height": 48},
      "background": {"type": "constant", "color": [0, 0, 0]},
      "materials": {"grey": {"type": "flat", "color": [0.25, 0.25, 0.25]}},
      "surfaces": [{"type": "sphere", "radius": 0.15, "material": "grey",
                    "transform": {"translate": [0.6, 0.3, -3]}}]})",
                              "off_centre.json");
}

glm::dvec2 centroid(const std::vector<float>& mask, int width) {
    glm::dvec2 sum(0.0);
    double n = 0;
    for (size_t i = 0; i < mask.size(); ++i)
        if (mask[i] > 0.5f)
            sum += glm::dvec2(double(i % size_t(width)), double(i / size_t(width))), ++n;
    return n > 0 ? sum / n : sum;
}

} // namespace

TEST_CASE("povray camera: an off-centre sphere lands on the same pixels as in Embree",
          "[povray][external]") {
    if (!have_povray()) return;
    const scene::Scene s = off_centre_sphere();
    const image::AovImage pov = render_pov(s), ref = render_ref(s);
    const validate::Comparison c = validate::compare(pov, ref, validate::scene_extent(s));
    CAPTURE(c.only_a, c.only_b, c.both);
    REQUIRE(c.both >= 40); // the sphere is seen: about 60 pixels
    CHECK(c.mask_disagreement_percent() <= 0.5);
    // Right of centre and above it, in image coordinates (y down), where Embree has it: a
    // mirrored x, a flipped y or the wrong fov would move the centroid by pixels.
    const glm::dvec2 cp = centroid(pov.mask, s.image.width), cr = centroid(ref.mask, s.image.width);
    CAPTURE(cp.x, cp.y, cr.x, cr.y);
    CHECK(cp.x > 40.0);
    CHECK(cp.y < 20.0);
    CHECK(glm::length(cp - cr) < 0.25);

    // POV-Ray's own image puts the sphere there too, in linear 16-bit colour (gamma 1).
    std::vector<float> seen(pov.pixels());
    for (size_t i = 0; i < seen.size(); ++i) {
        seen[i] = pov.rgb[3 * i] > 0.125f ? 1.0f : 0.0f;
        if (ref.mask[i] > 0.5f) CHECK_THAT(pov.rgb[3 * i], Catch::Matchers::WithinAbs(0.25, 1e-4));
    }
    long long differ = 0;
    for (size_t i = 0; i < seen.size(); ++i) differ += seen[i] != ref.mask[i];
    CHECK(100.0 * double(differ) / double(seen.size()) <= 0.5);
}

TEST_CASE("povray depth, normal, mask and id agree with Embree on the canonical scenes",
          "[povray][external]") {
    if (!have_povray()) return;
    for (const char* name : {"spheres", "primitives", "csg", "boxes"}) {
        scene::Scene s =
            scene::load_scene(std::string(test::kSourceDir) + "/scenes/" + name + ".json");
        s.image.height = std::max(1, int(std::lround(96.0 * s.image.height / s.image.width)));
        s.image.width = 96, s.image.spp = 1;
        PovrayOptions opt;
        opt.max_distance = 100.0; // as the validation does (the marcher's t_max)
        const image::AovImage pov = render_pov(s, opt);
        image::AovImage ref(s.image.width, s.image.height, true);
        reference::render_embree(s, ref, 2, 100.0);
        const validate::Comparison c = validate::compare(pov, ref, validate::scene_extent(s));
        CAPTURE(name, c.only_a, c.only_b, c.dz_relative.p99, c.dz.max, c.normal_deg.p99, c.psnr);
        CHECK(c.mask_disagreement_percent() <= 0.5);
        CHECK(c.dz_relative.p99 <= 1e-4);
        CHECK(c.normal_deg.p99 <= 0.01);
        CHECK(c.psnr >= 40.0); // the same Phong terms in POV-Ray's finishes
        long long same_id = 0, hits = 0;
        for (size_t i = 0; i < pov.pixels(); ++i)
            if (pov.mask[i] > 0.5f && ref.mask[i] > 0.5f) ++hits, same_id += pov.id[i] == ref.id[i];
        CHECK(double(same_id) >= 0.995 * double(hits));
    }
}

TEST_CASE("povray normals material: (N + 1) / 2 in world axes on rotated leaves and CSG cuts",
          "[povray][external]") {
    if (!have_povray()) return;
    const scene::Scene s = scene::parse_scene(R"({
      "camera": {"lookfrom": [0.5, 1.5, 6], "lookat": [0, 0, 0], "vfov": 40},
      "image": {"width": 96, "height": 64},
      "background": {"type": "constant", "color": [0, 0, 0]},
      "materials": {"n": {"type": "normals"}},
      "surfaces": [
        {"type": "box", "half_extents": [0.5, 0.4, 0.3], "material": "n",
         "transform": {"translate": [-1.3, 0, 0], "rotate": [30, 45, 10]}},
        {"type": "difference", "material": "n",
         "transform": {"translate": [0.9, 0, 0], "rotate": [0, -30, 20]},
         "children": [{"type": "box", "half_extents": [0.6, 0.6, 0.6],
                       "transform": {"rotate": [15, 0, 0]}},
                      {"type": "sphere", "radius": 0.75}]}]})",
                                              "normals.json");
    const image::AovImage pov = render_pov(s), ref = render_ref(s);
    long long hits = 0, off = 0;
    double worst = 0.0;
    for (size_t i = 0; i < pov.pixels(); ++i) {
        if (pov.mask[i] < 0.5f || ref.mask[i] < 0.5f || pov.id[i] != ref.id[i]) continue;
        ++hits;
        double d = 0.0;
        for (int k = 0; k < 3; ++k)
            d = std::max(d, double(std::abs(pov.rgb[3 * i + k] - ref.rgb[3 * i + k])));
        worst = std::max(worst, d);
        off += d > 1e-3;
    }
    CAPTURE(hits, off, worst);
    REQUIRE(hits > 500);
    // Silhouette and crease pixels may see another face of the polyhedron; the rest agree to
    // the colour map's 4e-5 and the PNG's 16 bits (measured: all of them, within 4.2e-5).
    CHECK(double(off) <= 0.01 * double(hits));
}

TEST_CASE("povray missing, failing or hung gives one clear error", "[povray]") {
    const scene::Scene s = off_centre_sphere();
    image::AovImage img(s.image.width, s.image.height, true);
    test::TempDir dir;
    const auto script = [&](const std::string& name, const std::string& body) {
        return test::fake_program(dir.path(), name, body);
    };
    PovrayOptions opt;

    SECTION("not on PATH") {
        const test::ScopedPath path(dir.path().string());
        CHECK_THROWS_MATCHES(
            render_povray(s, img, opt), PovrayError,
            Catch::Matchers::Message("povray: not found on PATH (apt-get install povray)"));
    }
    SECTION("a path that is no program") {
        opt.runner.binary = dir.file("no-povray-here");
        CHECK_THROWS_WITH(render_povray(s, img, opt),
                          Catch::Matchers::StartsWith("povray: ") &&
                              Catch::Matchers::Contains("is not an executable file"));
    }
    SECTION("a nonzero exit names the status and the error line") {
        opt.runner.binary =
            script("fails", "echo 'File scene.pov line 3: Parse Error: boom'\necho 'Render "
                            "failed'\nexit 2");
        CHECK_THROWS_MATCHES(render_povray(s, img, opt), PovrayError,
                             Catch::Matchers::Message("povray exited with status 2: File "
                                                      "scene.pov line 3: Parse Error: boom"));
    }
    SECTION("a hung povray is stopped at the time limit") {
        opt.runner.binary = script("hangs", "exec sleep 60");
        opt.runner.timeout_s = 1;
        CHECK_THROWS_MATCHES(render_povray(s, img, opt), PovrayError,
                             Catch::Matchers::Message("povray: timed out after 1 s"));
    }
    SECTION("exit 0 without results") {
        opt.runner.binary = script("silent", "exit 0");
        CHECK_THROWS_WITH(render_povray(s, img, opt),
                          Catch::Matchers::StartsWith("povray: its image cannot be read"));
    }
}
