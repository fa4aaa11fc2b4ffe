// Tests of reference/povray/sdl_writer.h on scenes written inline: the camera vectors and
// geometry against values worked out by hand, the scene's transform order, and the refusals.
// These check the text alone (no POV-Ray); render_povray_test.cpp checks what POV-Ray makes
// of it.
#include "reference/povray/sdl_writer.h"
#include "scenes/loader.h"
#include "tests/support/sdl_text.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
using reference::povray::to_sdl;
using reference::povray::Unsupported;
using test::vector_after;

std::string scene_json(const std::string& surfaces, const std::string& camera,
                       const std::string& background = R"({"type": "sky"})") {
    return R"({
      "camera": )" +
           camera + R"(,
      "image": {"width": 64, "height": 32},
      "background": )" +
           background + R"(,
      "ambient": [1, 0.5, 1],
      "lights": [{"type": "directional", "direction": [0, 3, 4], "intensity": 0.5}],
      "materials": {
        "white": {"type": "flat", "color": [1, 0.5, 0.25]},
        "n": {"type": "normals"},
        "phong": {"type": "diffuse", "ka": 0.5, "kd": [0.5, 0.25, 0.25], "ks": 0.25, "la": 0.5,
                  "shininess": 8},
        "cloud": {"type": "perlin_cloud_2d"}
      },
      "surfaces": )" +
           surfaces + "}";
}

const std::string kFrontCamera = R"({"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60})";

std::string sdl(const std::string& surfaces, const std::string& camera = kFrontCamera,
                const std::string& background = R"({"type": "sky"})") {
    return to_sdl(scene::parse_scene(scene_json(surfaces, camera, background), "test.json"));
}

void check_vector(glm::dvec3 got, glm::dvec3 want) {
    CAPTURE(got.x, got.y, got.z, want.x, want.y, want.z);
    for (int i = 0; i < 3; ++i)
        CHECK(std::abs(got[i] - want[i]) <= 1e-12 * (1 + std::abs(want[i])));
}

} // namespace

TEST_CASE("sdl camera: explicit vectors from the vertical fov and the aspect", "[povray][sdl]") {
    const std::string s = sdl(R"([{"type": "sphere", "radius": 0.5, "material": "white"}])");
    // vfov 60: tan 30 = 1/sqrt 3; up spans 2/sqrt 3, right twice that (64 x 32), looking down -z.
    const double h = 2.0 / std::sqrt(3.0);
    check_vector(vector_after(s, "location"), {0, 0, 0});
    check_vector(vector_after(s, "direction"), {0, 0, -1});
    check_vector(vector_after(s, "right"), {2 * h, 0, 0});
    check_vector(vector_after(s, "up"), {0, h, 0});
    CHECK_THAT(s, Contains("#version 3.7;"));
    CHECK_THAT(s, !Contains(" angle ")); // POV-Ray's angle is horizontal: never used
}

TEST_CASE("sdl camera: a camera looking down -x from +x keeps right-handed u = -z",
          "[povray][sdl]") {
    // w = +x, u = cross(y, x) = -z, v = y: a right-handed frame, no mirror.
    const std::string s =
        sdl(R"([{"type": "sphere", "radius": 0.5, "material": "white"}])",
            R"({"lookfrom": [5, 0, 0], "lookat": [0, 0, 0], "vup": [0, 2, 0], "vfov": 90})");
    check_vector(vector_after(s, "location"), {5, 0, 0});
    check_vector(vector_after(s, "direction"), {-1, 0, 0});
    const glm::dvec3 right = vector_after(s, "right"), up = vector_after(s, "up");
    CHECK(right.z < 0.0);
    CHECK_THAT(right.z, WithinRel(-4.0, 1e-12)); // 2 tan 45 x 2
    CHECK_THAT(up.y, WithinRel(2.0, 1e-12));
    check_vector(vector_after(s, "ML_U ="), {0, 0, -1});
    check_vector(vector_after(s, "ML_W ="), {1, 0, 0});
}

TEST_CASE("sdl sphere, box and cylinders in their local frames", "[povray][sdl]") {
    const std::string s = sdl(R"([
      {"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [0, 0, -2]}},
      {"type": "box", "half_extents": [1, 2, 0.5], "material": "white"},
      {"type": "capped_cylinder", "radius": 0.25, "height": 3, "material": "white"},
      {"type": "infinite_cylinder", "radius": 0.5, "material": "white"},
      {"type": "plane", "normal": [0, 0, 2], "offset": -1.5, "material": "white"}])");
    CHECK_THAT(s, Contains("sphere { <0, 0, 0>, 0.5 texture { ML_Material3 } translate "
                           "<0, 0, -2> }"));
    CHECK_THAT(s, Contains("box { <-1, -2, -0.5>, <1, 2, 0.5> texture { ML_Material3 } }"));
    CHECK_THAT(s, Contains("cylinder { <0, -1.5, 0>, <0, 1.5, 0>, 0.25 texture"));
    CHECK_THAT(s, Contains("quadric { <1, 0, 1>, <0, 0, 0>, <0, 0, 0>, -0.25 texture"));
    CHECK_THAT(s, Contains("plane { <0, 0, 1>, -1.5 texture")); // normalised on load
    // Each top-level surface is declared, rendered without shadows and traced on its own.
    for (int i = 0; i < 5; ++i) {
        const std::string name = "ML_Surface" + std::to_string(i);
        CHECK_THAT(s, Contains("#declare " + name + " ="));
        CHECK_THAT(s, Contains("object { " + name + " no_shadow }"));
        CHECK_THAT(s, Contains("trace(" + name + ", ML_Eye, ML_D, ML_N)"));
    }
}

TEST_CASE("sdl prism and pyramid as intersections of their face planes", "[povray][sdl]") {
    const std::string s = sdl(R"([
      {"type": "triangular_prism", "height": 1.5, "length": 2, "material": "white"},
      {"type": "pyramid", "base": 2, "height": 1, "material": "white"}])");
    // Prism: inradius h/3 = 0.5 on every side, caps at z = +-1.
    CHECK_THAT(s, Contains("intersection { plane { <0, -1, 0>, 0.5 } "));
    check_vector(vector_after(s, "} plane {"), {std::sqrt(3.0) / 2, 0.5, 0});
    CHECK_THAT(s, Contains("plane { <0, 0, 1>, 1 } plane { <0, 0, -1>, 1 }"));
    // Pyramid: base y >= 0; side normal (H, b/2, 0)/|.| = (1, 1, 0)/sqrt 2, offset 1/sqrt 2.
    CHECK_THAT(s, Contains("intersection { plane { <0, -1, 0>, 0 } "));
    const std::string pyramid = s.substr(s.find("intersection { plane { <0, -1, 0>, 0 } "));
    check_vector(vector_after(pyramid, "} plane {"), {1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0});
    double offset = 0;
    REQUIRE(std::sscanf(pyramid.c_str() + pyramid.find(">,", pyramid.find("} plane {")) + 2, "%lf",
                        &offset) == 1);
    CHECK_THAT(offset, WithinRel(1 / std::sqrt(2.0), 1e-12));
}

TEST_CASE("sdl transforms: scale, rotate x-y-z, translate, nested in the scene's order",
          "[povray][sdl]") {
    const std::string s = sdl(R"([
      {"type": "difference", "material": "white",
       "transform": {"translate": [1, 2, 3], "rotate": [10, 20, 30], "scale": 2},
       "children": [
         {"type": "box", "half_extents": [1, 1, 1]},
         {"type": "sphere", "radius": 1.25, "transform": {"translate": [0.5, 0, 0]}},
         {"type": "sphere", "radius": 0.5, "material": "phong"}]}])");
    CHECK_THAT(s, Contains("scale 2 rotate <10, 20, 30> translate <1, 2, 3>"));
    // First minus all the others, in order, each leaf with its (inherited) material.
    const size_t d = s.find("difference {"), b = s.find("box {"), s1 = s.find("1.25 texture"),
                 s2 = s.find("0.5 texture { ML_Material2 }");
    CHECK(d != std::string::npos);
    CHECK((d < b && b < s1 && s1 < s2 && s2 != std::string::npos));
    CHECK_THAT(s, Contains("1.25 texture { ML_Material3 } translate <0.5, 0, 0> }"));
}

TEST_CASE("sdl materials, lights and backgrounds", "[povray][sdl]") {
    const std::string one = R"([{"type": "sphere", "radius": 1, "material": "phong"}])";
    const std::string s = sdl(one);
    // Pigment kd; ambient ka la A / kd = 0.5 0.5 (1, 0.5, 1) / (0.5, 0.25, 0.25) = (0.5, 0.5, 1).
    CHECK_THAT(s, Contains("pigment { rgb <0.5, 0.25, 0.25> } finish { ambient rgb <0.5, 0.5, 1> "
                           "diffuse 1 phong 0.25 phong_size 8 }"));
    CHECK_THAT(s, Contains("pigment { rgb <1, 0.5, 0.25> } finish { ambient 1 diffuse 0 }"));
    // The light points toward (0, 3, 4) / 5, far away, parallel, with colour x intensity.
    const glm::dvec3 light = vector_after(s, "light_source {"); // from a float unit vector
    CHECK(light.x == 0.0);
    CHECK_THAT(light.y, WithinRel(6e5, 1e-6));
    CHECK_THAT(light.z, WithinRel(8e5, 1e-6));
    CHECK_THAT(s, Contains("rgb <0.5, 0.5, 0.5> parallel point_at <0, 0, 0> }"));
    CHECK_THAT(s, !Contains("shadowless")); // it would drop the highlights
    CHECK_THAT(s, Contains("sky_sphere { pigment { gradient y color_map { [0 rgb <1, 1, 1>] [1 "
                           "rgb <0.5, 0.69999998807907104, 1>] } scale 2 translate -y } }"));
    const std::string c = sdl(one, kFrontCamera, R"({"type": "constant", "color": [0, 0.5, 1]})");
    CHECK_THAT(c, Contains("background { rgb <0, 0.5, 1> }"));
}

TEST_CASE("sdl refuses what POV-Ray cannot express, naming the node", "[povray][sdl]") {
    const auto refused = [](const std::string& surfaces, const std::string& what) {
        CAPTURE(surfaces);
        CHECK_THROWS_MATCHES(sdl(surfaces), Unsupported, Catch::Matchers::Message(what));
    };
    // Smooth blends and the perturbed sphere have no exact form: they become isosurfaces
    // (povray_isosurface_test.cpp), while the exact surface beside them stays exact.
    const std::string blend = sdl(R"([{"type": "sphere", "radius": 1, "material": "white"},
                {"type": "smooth_union", "k": 0.2, "material": "white", "children": [
                  {"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 1}]}])");
    CHECK_THAT(blend, Contains("isosurface {") && Contains("sphere { <0, 0, 0>, 1"));
    CHECK_THAT(sdl(R"([{"type": "union", "material": "white", "children": [
                  {"type": "perturbed_sphere", "radius": 1}]}])"),
               Contains("isosurface {"));
    refused(R"([{"type": "mandelbulb", "material": "white"}])",
            "surfaces[0]: mandelbulb has no analytic POV-Ray form");

    refused(R"([{"type": "sphere", "radius": 1, "material": "cloud"}])",
            "surfaces[0]: material \"cloud\" has no POV-Ray equivalent (cloud materials)");
    // k = 0 is the hard operation.
    CHECK_THAT(sdl(R"([{"type": "smooth_union", "k": 0, "material": "white", "children": [
                         {"type": "sphere", "radius": 1}, {"type": "box", "half_extents": [1, 1, 1]}]}])"),
               Contains("union {"));
}
