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
#include "tests/support/test_paths.h"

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
    scene::Scene s = scene::load_scene(std::string(test::kSourceDir) + "/scenes/" + name + ".json");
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
          "[blender][external]") {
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
          "[blender][external]") {
    // Each pixel-centre ray of one_sphere() is intersected with the sphere in closed form
    // (centre (0.3, 0.2, -3), radius 0.5, as its text says), and Blender's colour must be
    // (n + 1) / 2 of that true y-up normal n, its normal AOV n itself, within what the
    // tessellation explains. The bound, per pixel, for the angle between Blender's shading
    // normal and n (render_blender.h, scene_export.h):
    //  - The mesh is inscribed, every face within `deviation` of the sphere: a face whose
    //    circumcircle has angular radius psi_f lies r (1 - cos psi_f) inside, so psi_f <= psi,
    //    r (1 - cos psi) = deviation. Every face normal points at its circumcentre, within psi
    //    of each of its vertices; a vertex normal, a positive blend of its faces' normals, is
    //    within psi of its vertex's radial direction, |n_i - v_i / r| <= psi. Cycles' smooth
    //    normal at the mesh hit P' = sum b_i v_i is the normalised sum b_i n_i = P' / r + e,
    //    |e| <= psi and |P' / r| >= cos psi: within asin(psi / cos psi) of P''s radial.
    //  - P' lies within deviation / cos(theta) of the true hit along the ray, so their radial
    //    directions differ by at most that over (r - deviation).
    //  - Cycles samples within 0.005 px of the centre: an angle e = 0.005 px x (pixel angle)
    //    moves the hit by t e / cos(theta) and its normal by t e / (r cos(theta)).
    // Colour components then differ by at most half that angle (|dn| <= angle), plus 1e-5 of
    // float rounding. Pixels within cos(theta) < 0.2 of the silhouette are left out (the last
    // two terms grow without bound there).
    if (!have_blender()) return;
    const scene::Scene s = one_sphere("n");
    image::AovImage bl(s.image.width, s.image.height, true);
    const auto st = render_blender(s, bl);
    const glm::dvec3 centre(0.3, 0.2, -3.0);
    const double r = 0.5;

    // The stated deviation is at least the sagitta of the largest face, the quad at the
    // equator (2 pi / 256 by pi / 128: half diagonal sqrt(2) pi / 256), and not far above it.
    REQUIRE(st.deviation.size() == 1);
    const double sagitta = r * (1.0 - std::cos(std::sqrt(2.0) * M_PI / 256.0));
    CAPTURE(st.deviation[0], sagitta);
    CHECK(st.deviation[0] >= 0.999 * sagitta);
    CHECK(st.deviation[0] <= 1.1 * sagitta);
    const double dev = st.deviation[0];
    const double psi = std::acos(1.0 - dev / r);

    // Ray Tracing in One Weekend's camera at the origin looking down -z, vup +y: u = +x,
    // v = +y, w = +z; the image plane at distance 1 spans tan(vfov / 2) (aspect, 1).
    const int W = s.image.width, H = s.image.height;
    const double half_h = std::tan(15.0 * M_PI / 180.0), half_w = half_h * W / H;
    const double pixel_angle = 2.0 * half_h / H; // at the centre; smaller elsewhere
    const reference::View view(s);
    int checked = 0, misses = 0;
    double worst = 0.0, worst_ratio = 0.0;
    for (int py = 0; py < H; ++py)
        for (int px = 0; px < W; ++px) {
            const size_t i = size_t(py) * W + px;
            const double sx = (2.0 * (px + 0.5) / W - 1.0) * half_w;
            const double sy = (1.0 - 2.0 * (py + 0.5) / H) * half_h;
            const glm::dvec3 dir = glm::normalize(glm::dvec3(sx, sy, -1.0));
            const reference::RayD vr = view.ray(px + 0.5, py + 0.5);
            CAPTURE(px, py);
            REQUIRE(glm::length(vr.dir - dir) < 1e-12); // the View is that camera
            REQUIRE(glm::length(vr.origin) < 1e-12);
            // |t dir - centre| = r
            const double b = glm::dot(dir, centre);
            const double h2 = glm::dot(centre, centre) - b * b; // squared distance to the ray
            if (h2 > r * r) {
                // the ray passes outside the sphere; 1.001 r away, beyond any jitter, the
                // inscribed mesh is missed too
                if (std::sqrt(h2) > 1.001 * r) {
                    ++misses;
                    CHECK(bl.mask[i] < 0.5f);
                }
                continue;
            }
            const double t = b - std::sqrt(r * r - h2);
            const glm::dvec3 n = (t * dir - centre) / r;
            const double cos_theta = -glm::dot(n, dir);
            if (cos_theta < 0.2) continue;
            ++checked;
            REQUIRE(bl.mask[i] > 0.5f);
            const double angle = std::asin(psi / std::cos(psi)) + dev / (cos_theta * (r - dev)) +
                                 t * 0.005 * pixel_angle / (r * cos_theta);
            const double tol = 0.5 * angle + 1e-5;
            const glm::dvec3 aov(bl.normal[3 * i], bl.normal[3 * i + 1], bl.normal[3 * i + 2]);
            CAPTURE(n.x, n.y, n.z, aov.x, aov.y, aov.z, cos_theta, angle);
            CHECK(glm::length(aov - n) <= angle + 1e-5);
            for (int k = 0; k < 3; ++k) {
                const double want = 0.5 * (n[k] + 1.0), got = bl.rgb[3 * i + k];
                CAPTURE(k, want, got, tol);
                CHECK(std::abs(got - want) <= tol);
                worst = std::max(worst, std::abs(got - want));
                worst_ratio = std::max(worst_ratio, std::abs(got - want) / tol);
            }
        }
    CAPTURE(checked, misses, worst, worst_ratio);
    CHECK(checked > 200);
    CHECK(misses > 500);
}

TEST_CASE("blender's script refuses a file that is not its scene format, in one line",
          "[blender][external]") {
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
