// render/scene_check.h: what check_scene reports and which warnings it gives, on hand-made
// scenes whose answers follow from their numbers (camera inside a sphere of known radius, a
// sphere behind the camera, ...), and no warning on a clean scene.
#include "render/scene_check.h"

#include "render/certified_scene.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <initializer_list>
#include <string_view>

namespace {

using render::WarningCode;

// A scene around `surfaces` with the given camera and lights (the materials of scene_json).
std::string
scene_with(const std::string& camera, const std::string& surfaces,
           const std::string& lights = R"([{"type": "directional", "direction": [0, 0, 1]}])",
           int width = 32, int height = 32) {
    return R"({"camera": )" + camera + R"(, "image": {"width": )" + std::to_string(width) +
           R"(, "height": )" + std::to_string(height) + R"(}, "lights": )" + lights +
           R"(, "materials": {"white": {"type": "flat", "color": 1}, "phong": {"type": "diffuse"}},
           "surfaces": )" +
           surfaces + "}";
}

// The parts joined (GCC 12 warns falsely about a literal + a temporary string).
std::string cat(std::initializer_list<std::string_view> parts) {
    std::string s;
    for (const auto p : parts) s += p;
    return s;
}

const std::string kAhead = R"({"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90})";

scene::Scene parse(const std::string& text) {
    return scene::parse_scene(text, "test.json");
}

render::SceneReport check(const std::string& text, render::CheckOptions opt = {}) {
    const scene::Scene s = parse(text);
    return render::check_scene(s, s.image, opt);
}

std::vector<WarningCode> codes(const render::SceneReport& r) {
    std::vector<WarningCode> out;
    for (const auto& w : r.warnings) out.push_back(w.code);
    return out;
}

bool has(const render::SceneReport& r, WarningCode c) {
    const auto cs = codes(r);
    return std::find(cs.begin(), cs.end(), c) != cs.end();
}

const render::SceneWarning& warning(const render::SceneReport& r, WarningCode c) {
    for (const auto& w : r.warnings)
        if (w.code == c) return w;
    FAIL("no warning " << render::to_string(c));
    throw 0;
}

std::string all_messages(const render::SceneReport& r) {
    std::string s;
    for (const auto& w : r.warnings) s += w.message + "\n";
    return s;
}

std::string sphere(double r, double x, double y, double z, const char* mat = "white") {
    return R"({"type": "sphere", "radius": )" + std::to_string(r) + R"(, "material": ")" + mat +
           R"(", "transform": {"translate": [)" + std::to_string(x) + ", " + std::to_string(y) +
           ", " + std::to_string(z) + "]}}";
}

} // namespace

TEST_CASE("a clean scene has no warnings, and its report says what it holds", "[render]") {
    const auto r = check(scene_with(kAhead, cat({"[", sphere(1, 0, 0, -3, "phong"), "]"})));
    CAPTURE(all_messages(r));
    CHECK(r.warnings.empty());
    REQUIRE(r.surfaces.size() == 1);
    CHECK(r.leaves == 1);
    CHECK(r.surfaces[0].type == "sphere");
    CHECK(r.surfaces[0].materials == std::vector<std::string>{"phong"});
    CHECK(r.surfaces[0].distance == render::DistanceClass::Exact);
    REQUIRE(r.surfaces[0].bounds);
    CHECK_THAT(r.surfaces[0].bounds->c.z, Catch::WithinAbs(-3.0, 1e-6));
    CHECK_THAT(r.surfaces[0].bounds->r, Catch::WithinAbs(1.0, 1e-6));
    CHECK(r.unbounded.empty());
    // The camera is 3 from the centre of a sphere of radius 1.
    CHECK_THAT(r.camera_distance, Catch::WithinAbs(2.0, 1e-5));
    CHECK(r.probe_columns == 32);
    CHECK(r.probe_rows == 24);
    // Pixel centres within atan(1/sqrt(8)) of the axis hit: a disc of radius 1/sqrt(8) on the
    // image plane at distance 1, whose half side is 1 (vfov 90): at least a few dozen rays.
    CHECK(r.probe_hits > 30);
    CHECK(r.surfaces[0].probe_hits == r.probe_hits);
    REQUIRE(r.references.size() == 3);
    for (const auto& ref : r.references) {
        CAPTURE(render::backend_name(ref.backend), ref.refusal);
        CHECK(ref.renders);
        CHECK(ref.isosurfaces.empty());
    }
}

TEST_CASE("the camera inside a sphere of known radius is named, with its distance", "[render]") {
    // The camera at the origin, the centre at z = -1, radius 2: inside by 1.
    const auto r = check(scene_with(kAhead, cat({"[", sphere(2, 0, 0, -1), "]"})));
    CHECK_THAT(r.camera_distance, Catch::WithinAbs(-1.0, 1e-5));
    REQUIRE(has(r, WarningCode::CameraInside));
    const std::string m = warning(r, WarningCode::CameraInside).message;
    CAPTURE(m);
    CHECK(m.rfind("test.json: camera.lookfrom: the camera is inside surfaces[0] (sphere): ", 0) ==
          0);
    CHECK(m.find("the marcher hits at t = 0 on every ray") != std::string::npos);
    CHECK(m.find("Z = 0 everywhere") != std::string::npos);
    // Every probe ray hits at once; that is not reported as a missing image.
    CHECK(r.probe_hits == r.probe_rays);
    CHECK_FALSE(has(r, WarningCode::NothingHit));

    // Radius 0.9: outside by 0.1, no warning.
    const auto out = check(scene_with(kAhead, cat({"[", sphere(0.9, 0, 0, -1), "]"})));
    CHECK_THAT(out.camera_distance, Catch::WithinAbs(0.1, 1e-5));
    CHECK_FALSE(has(out, WarningCode::CameraInside));
}

TEST_CASE("the camera inside a CSG surface names the surface and the leaf", "[render]") {
    const auto r = check(scene_with(kAhead, cat({R"([)", sphere(0.5, 0, 0, -3), R"(,
        {"type": "union", "material": "white", "children": [
          {"type": "box", "half_extents": [1, 1, 1]}, )",
                                                 sphere(0.5, 3, 0, 0), "]}]"})));
    REQUIRE(has(r, WarningCode::CameraInside));
    CHECK(warning(r, WarningCode::CameraInside)
              .message.find("inside surfaces[1] (union) at surfaces[1].children[0] (box)") !=
          std::string::npos);
    CHECK(r.leaves == 3);
}

TEST_CASE("the camera under a ground plane is inside it", "[render]") {
    const auto r =
        check(scene_with(R"({"lookfrom": [0, -0.5, 0], "lookat": [0, -0.5, -1], "vfov": 60})",
                         R"([{"type": "plane", "material": "white"}])"));
    CHECK_THAT(r.camera_distance, Catch::WithinAbs(-0.5, 1e-6));
    REQUIRE(has(r, WarningCode::CameraInside));
    CHECK(warning(r, WarningCode::CameraInside).message.find("inside surfaces[0] (plane)") !=
          std::string::npos);
    CHECK(r.unbounded == std::vector<int>{0});
    CHECK_FALSE(r.bounds);
}

TEST_CASE("a vfov under 3.2 degrees is taken for radians", "[render]") {
    const auto r = check(scene_with(R"({"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 0.5})",
                                    cat({"[", sphere(0.001, 0, 0, -3), "]"})));
    REQUIRE(has(r, WarningCode::TinyFov));
    const std::string m = warning(r, WarningCode::TinyFov).message;
    CAPTURE(m);
    CHECK(m.rfind("test.json: camera.vfov: vfov is 0.5 degrees, under 3.2", 0) == 0);
    CHECK(m.find("28.65 degrees") != std::string::npos); // 0.5 rad

    // 90 degrees typed as radians.
    const auto right =
        check(scene_with(R"({"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 1.5708})",
                         cat({"[", sphere(0.01, 0, 0, -3), "]"})));
    REQUIRE(has(right, WarningCode::TinyFov));
    CHECK(warning(right, WarningCode::TinyFov).message.find("90 degrees") != std::string::npos);

    const auto narrow =
        check(scene_with(R"({"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 3.5})",
                         cat({"[", sphere(0.05, 0, 0, -3), "]"})));
    CHECK_FALSE(has(narrow, WarningCode::TinyFov));
}

TEST_CASE("a surface behind the camera or off to a side is out of view", "[render]") {
    // Behind: z = +3. Right: centre 68.2 degrees off the axis, angular radius 10.7 degrees,
    // so its nearest direction is 57.5 degrees off; the image reaches 45 (vfov 90, square).
    // Partly in: centre 50.2 degrees off, angular radius 18.4: reaches 31.8 < 45.
    const auto r = check(
        scene_with(kAhead, cat({"[", sphere(0.5, 0, 0, -3), ", ", sphere(0.5, 0, 0, 3), ", ",
                                sphere(0.5, 2.5, 0, -1), ", ", sphere(0.5, 1.2, 0, -1), "]"})));
    CAPTURE(all_messages(r));
    const auto cs = codes(r);
    REQUIRE(std::count(cs.begin(), cs.end(), WarningCode::OutOfView) == 2);
    CHECK(r.warnings[0].message ==
          "test.json: surfaces[1]: the sphere lies wholly behind the camera: it will not appear");
    CHECK(r.warnings[1].message ==
          "test.json: surfaces[2]: the sphere lies wholly right of the view: it will not appear");
    CHECK(r.surfaces[1].probe_hits == 0);
    CHECK(r.surfaces[2].probe_hits == 0);
    CHECK(r.surfaces[3].probe_hits > 0);
}

TEST_CASE("an empty view: nothing in front of the camera, and nothing hit", "[render]") {
    const auto r = check(scene_with(kAhead, cat({"[", sphere(1, 0, 0, 4), "]"})));
    CAPTURE(all_messages(r));
    CHECK(codes(r) == std::vector<WarningCode>{WarningCode::OutOfView, WarningCode::NothingHit});
    CHECK(r.probe_hits == 0);
    CHECK(warning(r, WarningCode::NothingHit).message ==
          "test.json: camera: none of the probe's 768 pixel-centre rays (32x24 spread over the "
          "image) hits a surface: the image is probably the background alone");

    const auto none = check(scene_with(kAhead, "[]"));
    CHECK(codes(none) == std::vector<WarningCode>{WarningCode::NoSurfaces});
}

TEST_CASE("a surface beyond t_max is reported with the distance, and found with a larger one",
          "[render]") {
    // Radius 10 at 150: 0.067 across on the image plane, where the probe's ray aimed at its
    // centre passes 0.044 from it.
    const std::string text = scene_with(kAhead, cat({"[", sphere(10, 0, 0, -150), "]"}));
    render::CheckOptions near; // a t_max is the user's own choice: the precise preset has none
    near.preset.march.t_max = 100.0f;
    CHECK(check(text).warnings.empty());
    const auto r = check(text, near);
    CAPTURE(all_messages(r));
    CHECK(codes(r) == std::vector<WarningCode>{WarningCode::BeyondTMax, WarningCode::NothingHit});
    CHECK(warning(r, WarningCode::BeyondTMax).message.find("at least 140 from the camera") !=
          std::string::npos);

    render::CheckOptions far;
    far.preset.march.t_max = 1000.0f;
    const auto f = check(text, far);
    CAPTURE(all_messages(f));
    CHECK(f.warnings.empty());
    CHECK(f.probe_hits > 0);
}

TEST_CASE("a plane no ray heads toward is out of view, and one ahead is seen", "[render]") {
    // Looking straight up from above a ground plane: every ray has dir.y >= cos(30 deg) > 0.
    const auto up = check(
        scene_with(R"({"lookfrom": [0, 1, 0], "lookat": [0, 2, 0], "vup": [0, 0, -1], "vfov": 60})",
                   R"([{"type": "plane", "material": "white"}])"));
    CAPTURE(all_messages(up));
    CHECK(codes(up) == std::vector<WarningCode>{WarningCode::OutOfView, WarningCode::NothingHit});

    // Looking along the horizon: the lower half of the image heads down onto it.
    const auto ahead =
        check(scene_with(R"({"lookfrom": [0, 1, 0], "lookat": [0, 1, -1], "vfov": 60})",
                         R"([{"type": "plane", "material": "white"}])"));
    CAPTURE(all_messages(ahead));
    CHECK(ahead.warnings.empty());
    CHECK(ahead.probe_hits > 0);

    // 200 below, the nearest ray of the image (straight down the lower edge, 30 degrees below
    // the horizon) meets it at 200 / sin(30 deg) = 400, beyond a t_max of 100.
    render::CheckOptions near;
    near.preset.march.t_max = 100.0f;
    const auto high =
        check(scene_with(R"({"lookfrom": [0, 200, 0], "lookat": [0, 200, -1], "vfov": 60})",
                         R"([{"type": "plane", "material": "white"}])"),
              near);
    CAPTURE(all_messages(high));
    REQUIRE(has(high, WarningCode::BeyondTMax));
    CHECK(warning(high, WarningCode::BeyondTMax).message.find("at least 400 from the camera") !=
          std::string::npos);
}

TEST_CASE("a surface under a pixel across is reported with its size", "[render]") {
    // Radius 0.001 at distance 5: 4e-4 across on the image plane, whose pixels are 2/32.
    const auto r = check(scene_with(kAhead, cat({"[", sphere(0.001, 0, 0, -5), "]"})));
    CAPTURE(all_messages(r));
    REQUIRE(has(r, WarningCode::SubPixel));
    // (0.001 + eps) / 5 * 2 / (2 / 32) = 0.0065
    CHECK(warning(r, WarningCode::SubPixel).message ==
          "test.json: surfaces[0]: the sphere is at most 0.0065 pixels across at 32x32: it may "
          "fall between the pixel centres");
    // Radius 0.3: 1.9 pixels across, and the pixel centres nearest it 0.044 from its centre
    // on the image plane, inside its 0.06.
    const auto big = check(scene_with(kAhead, cat({"[", sphere(0.3, 0, 0, -5), "]"})));
    CAPTURE(all_messages(big));
    CHECK(big.warnings.empty());
}

TEST_CASE("an intersection of children that cannot meet is empty", "[render]") {
    const auto r =
        check(scene_with(kAhead, cat({R"([{"type": "intersection", "material": "white",
        "transform": {"translate": [0, 0, -4]}, "children": [)",
                                      sphere(0.5, -1, 0, 0), ", ", sphere(0.5, 1, 0, 0), "]}]"})));
    CAPTURE(all_messages(r));
    REQUIRE(has(r, WarningCode::EmptyIntersection));
    CHECK(warning(r, WarningCode::EmptyIntersection).message ==
          "test.json: surfaces[0]: the intersection is empty: the bounds of "
          "surfaces[0].children[0] (sphere) and surfaces[0].children[1] (sphere) do not overlap, "
          "so nothing of it will appear");
    CHECK(r.probe_hits == 0);

    const auto meet = check(
        scene_with(kAhead, cat({R"([{"type": "intersection", "material": "white",
        "transform": {"translate": [0, 0, -4]}, "children": [)",
                                sphere(0.8, -0.5, 0, 0), ", ", sphere(0.8, 0.5, 0, 0), "]}]"})));
    CHECK_FALSE(has(meet, WarningCode::EmptyIntersection));
    CHECK(meet.probe_hits > 0);
}

TEST_CASE("diffuse surfaces without lights show only their ambient term", "[render]") {
    const auto r = check(scene_with(kAhead, cat({"[", sphere(1, 0, 0, -3, "phong"), "]"}), "[]"));
    REQUIRE(codes(r) == std::vector<WarningCode>{WarningCode::NoLights});
    CHECK(r.warnings[0].message.rfind("test.json: lights: there are no lights, and surfaces[0] "
                                      "(sphere) has the diffuse material \"phong\"",
                                      0) == 0);
    // A flat material needs none.
    CHECK(check(scene_with(kAhead, cat({"[", sphere(1, 0, 0, -3), "]"}), "[]")).warnings.empty());
}

TEST_CASE("vup a fraction of a degree from the view direction is reported", "[render]") {
    // Looking down at a point 0.01 off the vertical from 10 above: 0.057 degrees.
    const auto r = check(scene_with(
        R"({"lookfrom": [0, 10, 0], "lookat": [0, 0, 0.01], "vup": [0, 1, 0], "vfov": 40})",
        cat({"[", sphere(1, 0, 0, 0), "]"})));
    REQUIRE(codes(r) == std::vector<WarningCode>{WarningCode::UpNearView});
    CHECK(r.warnings[0].message.find("camera.vup: vup is 0.0573 degrees from the line of view") !=
          std::string::npos);
}

TEST_CASE("a smooth blend is a bound that only POV-Ray renders, and a box is exact everywhere",
          "[render]") {
    const auto blend = check(scene_with(kAhead, R"([{"type": "smooth_union", "k": 0.3,
        "material": "white", "transform": {"translate": [0, 0, -3]},
        "children": [{"type": "sphere", "radius": 0.5},
                     {"type": "box", "half_extents": [0.3, 0.3, 0.8]}]}])"));
    CHECK(blend.leaves == 2);
    REQUIRE(blend.surfaces.size() == 1);
    const auto& s = blend.surfaces[0];
    CHECK(s.distance == render::DistanceClass::Bound);
    CHECK(s.why == "surfaces[0]: smooth blend, k = 0.3: below the true distance");
    REQUIRE(s.k);
    CHECK(*s.k == 0.3f);
    REQUIRE(s.leaves.size() == 2);
    CHECK(s.leaves[0].distance == render::DistanceClass::Exact);
    CHECK(s.leaves[1].type == "box");
    REQUIRE(blend.references.size() == 3);
    CHECK(blend.references[0].backend == render::Backend::Embree);
    CHECK_FALSE(blend.references[0].renders);
    CHECK(blend.references[0].refusal ==
          "surfaces[0]: smooth_union with k > 0 has no analytic form");
    CHECK(blend.references[1].backend == render::Backend::Povray);
    CHECK(blend.references[1].renders);
    CHECK(blend.references[1].isosurfaces == std::vector<int>{0});
    CHECK(blend.references[2].backend == render::Backend::Blender);
    CHECK_FALSE(blend.references[2].renders);
    CHECK(blend.references[2].refusal.find("surfaces[0]: smooth_union with k > 0") == 0);

    const auto box = check(scene_with(kAhead, R"([{"type": "box", "half_extents": [0.3, 0.3, 0.8],
        "material": "white", "transform": {"translate": [0, 0, -3], "rotate": [0, 30, 0], "scale": 2}}])"));
    CHECK(box.leaves == 1);
    CHECK(box.surfaces[0].distance == render::DistanceClass::Exact);
    for (const auto& ref : box.references) {
        CAPTURE(render::backend_name(ref.backend), ref.refusal);
        CHECK(ref.renders);
    }
}

TEST_CASE("hard CSG is a bound, displaced spheres are bounds over L, the Mandelbulb an estimate",
          "[render]") {
    const auto r = check(scene_with(kAhead, cat({R"([
        {"type": "difference", "material": "white", "transform": {"translate": [-1, 0, -4]},
         "children": [{"type": "box", "half_extents": [0.5, 0.5, 0.5]}, {"type": "sphere", "radius": 0.6}]},
        {"type": "perturbed_sphere", "radius": 0.5, "amplitude": 0.1, "frequency": 8, "material": "white",
         "transform": {"translate": [1, 0, -4]}},
        {"type": "union", "material": "white", "children": [
          {"type": "mandelbulb", "transform": {"translate": [0, 1.5, -6]}}, )",
                                                 sphere(0.2, 0, -1, -4), "]}]"})));
    REQUIRE(r.surfaces.size() == 3);
    CHECK(r.surfaces[0].distance == render::DistanceClass::Bound);
    CHECK(r.surfaces[0].why == "surfaces[0]: hard difference: exact inside it only");
    CHECK(r.surfaces[1].distance == render::DistanceClass::Bound);
    CHECK(r.surfaces[1].why ==
          "surfaces[1]: perturbed_sphere: d / L, L = 1 + |amplitude| frequency = 1.8");
    CHECK(r.surfaces[2].distance == render::DistanceClass::Estimate);
    CHECK(r.surfaces[2].why.rfind("surfaces[2].children[0]: mandelbulb: the distance estimator",
                                  0) == 0);
    CHECK(r.leaves == 5);
    // POV-Ray writes the perturbed sphere as an isosurface but has no Mandelbulb.
    CHECK_FALSE(r.references[1].renders);
    CHECK(r.references[1].refusal.find("surfaces[2].children[0]") == 0);
}

TEST_CASE("scene_warnings gives check_scene's warnings at the settings it is given", "[render]") {
    const scene::Scene s = parse(scene_with(kAhead, cat({"[", sphere(0.02, 0, 0, -5), "]"})));
    // 0.02 at distance 5: 8e-3 across on the image plane, whose pixels are 2/32 at 32 wide
    // (and the probe's ray aimed at it passes 0.044 from its centre), 2/512 at 512 (0.0028).
    const auto small = render::scene_warnings(s, s.image);
    REQUIRE(small.size() == 2);
    CHECK(small[0].code == WarningCode::SubPixel);
    CHECK(small[1].code == WarningCode::NothingHit);
    const auto checked = render::check_scene(s, s.image).warnings;
    REQUIRE(checked.size() == 2);
    CHECK(small[0].message == checked[0].message);
    CHECK(small[1].message == checked[1].message);
    scene::ImageSettings large = s.image;
    large.width = large.height = 512;
    CHECK(render::scene_warnings(s, large).empty());
}

TEST_CASE("a reference's check takes its max distance for t_max", "[render]") {
    render::Request req;
    req.backend = render::Backend::Embree;
    CHECK(render::check_options(req).preset.march.t_max == FLT_MAX);
    req.max_distance = 100.0;
    CHECK(render::check_options(req).preset.march.t_max == 100.0f);
    req.backend = render::Backend::Cpu;
    CHECK(std::isinf(render::check_options(req).preset.march.t_max)); // the precise preset
    req.march.t_max = 7.0f;
    CHECK(render::check_options(req).preset.march.t_max == 7.0f);
}

TEST_CASE("a scene past the marcher's capacities has no warnings, and a check that says why",
          "[render]") {
    // Unions nested through their second operand 33 deep: an evaluation stack of 34 entries,
    // past the marcher's 32 (program.h's one fixed capacity).
    std::string deep = R"({"type": "sphere", "radius": 0.1})";
    for (int i = 0; i < 33; ++i)
        deep =
            R"({"type": "union", "children": [{"type": "sphere", "radius": 0.1}, )" + deep + "]}";
    const scene::Scene s = parse(scene_with(
        kAhead, R"([{"type": "union", "material": "white", "children": [)" + deep + "]}]"));
    CHECK(render::scene_warnings(s, s.image).empty());
    CHECK_THROWS_WITH(render::check_scene(s, s.image), Catch::Contains("nested too deeply"));
}

TEST_CASE("reference_support is check's dry runs, for validate to ask", "[check]") {
    const auto blend = scene::parse_scene(
        test::scene_json(R"([{"type": "smooth_union", "k": 0.3, "material": "n", "children": [
            {"type": "sphere", "radius": 0.5, "transform": {"translate": [-0.3, 0, -3]}},
            {"type": "sphere", "radius": 0.5, "transform": {"translate": [0.3, 0, -3]}}]},
            {"type": "sphere", "radius": 0.5, "material": "n", "transform": {"translate": [0, 1, -3]}}])"),
        "blend.json");
    const auto support = render::reference_support(blend);
    const auto report = render::check_scene(blend, blend.image);
    REQUIRE(support.size() == 3);
    REQUIRE(report.references.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
        CAPTURE(i);
        CHECK(support[i].backend == report.references[i].backend);
        CHECK(support[i].renders == report.references[i].renders);
        CHECK(support[i].refusal == report.references[i].refusal);
        CHECK(support[i].isosurfaces == report.references[i].isosurfaces);
    }
    CHECK_FALSE(support[0].renders); // Embree: no analytic smooth blend
    CHECK(support[0].refusal == "surfaces[0]: smooth_union with k > 0 has no analytic form");
    CHECK(support[1].renders); // POV-Ray: as an isosurface, the sphere exactly
    CHECK(support[1].isosurfaces == std::vector<int>{0});
}

TEST_CASE("a function surface's bound is reported as declared or as certified, and the references "
          "get the certified one",
          "[check]") {
    // The torus |(|(x, z)| - 0.6, y)| - 0.25 is an exact SDF: |grad f| = 1 wherever it is
    // smooth, so a sound certificate is at least 1, and the certifier's is tight.
    const auto s = scene::parse_scene(test::scene_json(R"([
        {"type": "function", "sdf": "length(x, y, z) - 0.5", "lipschitz": 1.25,
         "bound": {"radius": 0.6}, "material": "n", "transform": {"translate": [-1, 0, -4]}},
        {"type": "union", "material": "n", "children": [
          {"type": "function", "sdf": "length(length(x, z) - 0.6, y) - 0.25", "lipschitz": "auto",
           "bound": {"radius": 0.9}, "transform": {"translate": [1, 0, -4]}}]}])"),
                                      "functions.json");
    const auto r = render::check_scene(s, s.image);
    REQUIRE(r.surfaces.size() == 2);
    CHECK(r.surfaces[0].why == "surfaces[0]: function: f / L, L = 1.25 (declared)");
    CHECK_THAT(r.surfaces[1].why, Catch::Matchers::StartsWith(
                                      "surfaces[1].children[0]: function: f / L, L = 1 (\"auto\": "
                                      "certified |grad f| <= 1"));

    std::vector<marcher::FunctionReport> bounds;
    const scene::Scene resolved = render::with_certified_lipschitz(s, &bounds);
    REQUIRE(bounds.size() == 2);
    CHECK(bounds[0].path == "surfaces[0]");
    CHECK_FALSE(bounds[0].certified);
    CHECK(bounds[1].path == "surfaces[1].children[0]");
    CHECK(bounds[1].certified);
    CHECK(bounds[1].lipschitz >= 1.0f);
    CHECK(bounds[1].lipschitz <= 1.0f + 1e-6f);
    const auto& declared = std::get<scene::FunctionSurface>(resolved.surfaces[0].shape);
    CHECK(declared.lipschitz == 1.25f);
    const auto& torus = std::get<scene::FunctionSurface>(
        std::get<scene::Csg>(resolved.surfaces[1].shape).children[0].shape);
    REQUIRE(torus.lipschitz);
    CHECK(*torus.lipschitz == bounds[1].lipschitz); // compile()'s float, bit for bit
    // Only the bound changed: the source scene keeps its "auto".
    CHECK_FALSE(std::get<scene::FunctionSurface>(
                    std::get<scene::Csg>(s.surfaces[1].shape).children[0].shape)
                    .lipschitz);
}

TEST_CASE("a function surface whose ball cuts it is reported, and the references get its "
          "constants as the marcher folds them",
          "[check]") {
    const auto with_radius = [](const char* radius) {
        return scene::parse_scene(
            test::scene_json(std::string(R"([{"type": "function", "material": "n", "lipschitz": 1,
                 "bound": {"radius": )") +
                             radius + R"(}, "sdf": "(length(x, y, z) - 1) * (1e8 + 12 - 1e8) / 12",
                 "transform": {"translate": [0, 0, -4]}}])"),
            "cut.json");
    };
    // The unit sphere in a ball of radius 0.8: f = (0.8 - 1) 16 / 12 on the ball's sphere.
    const scene::Scene cut = with_radius("0.8");
    const auto warnings = render::scene_warnings(cut, cut.image);
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].code == render::WarningCode::BallCutsSurface);
    CHECK_THAT(warnings[0].message,
               Catch::Matchers::StartsWith("cut.json: surfaces[0]: f = -0.2667 at ("));
    CHECK(render::scene_warnings(with_radius("1.1"), cut.image).empty());

    const scene::Scene resolved = render::with_certified_lipschitz(cut);
    const auto& f = std::get<scene::FunctionSurface>(resolved.surfaces[0].shape);
    // ((length - 1) * (1e8 + 12 - 1e8)) / 12: the constant subtree is one Number, 16 in float
    // (1e8 + 12 rounds to 1e8 + 16); the 12 of the division stays its own.
    bool found = false;
    for (const auto& node : f.expression.nodes)
        found = found || (node.kind == scene::ExprKind::Number && node.number == 16.0f);
    CHECK(found);
}
