// The one convention test across all four renderers (shared/DESIGN.md): a small off-centre
// sphere, seen by a raised, rolled camera, lands on the same pixels in the marcher, Embree,
// POV-Ray and Blender, and where the camera formula written out here projects it. A mirrored
// axis (POV-Ray's left-handedness), a swapped up axis (Blender's z-up), a horizontal-for-
// vertical fov or a flipped image row order each move the sphere by many pixels. POV-Ray and
// Blender are external programs: without them their part passes with a warning.
#include "render/backend.h"
#include "scenes/loader.h"
#include "tests/support/external_program.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace {

const char* const kScene = R"({
  "camera": {"lookfrom": [1.5, 2, 6], "lookat": [0.2, 0.1, 0], "vup": [0.25, 1, 0], "vfov": 35},
  "image": {"width": 96, "height": 64},
  "background": {"type": "constant", "color": [0, 0, 0]},
  "materials": {"grey": {"type": "flat", "color": [0.5, 0.5, 0.5]}},
  "surfaces": [{"type": "sphere", "radius": 0.3, "material": "grey",
                "transform": {"translate": [1.1, 0.9, -0.5]}}]})";

// Where Ray Tracing in One Weekend's camera puts a world point, in image coordinates (x right,
// y down, pixel centres at +0.5), computed here from the camera's definition alone.
glm::dvec2 project(const scene::Scene& s, glm::dvec3 p) {
    const glm::dvec3 eye(s.camera.lookfrom), at(s.camera.lookat), up(s.camera.vup);
    const glm::dvec3 w = glm::normalize(eye - at), u = glm::normalize(glm::cross(up, w)),
                     v = glm::cross(w, u);
    const glm::dvec3 d = p - eye;
    const double half_h = std::tan(0.5 * glm::radians(double(s.camera.vfov_deg)));
    const double half_w = half_h * s.image.width / s.image.height;
    const double sx = glm::dot(d, u) / -glm::dot(d, w), sy = glm::dot(d, v) / -glm::dot(d, w);
    return {(sx / half_w + 1.0) * 0.5 * s.image.width, (1.0 - sy / half_h) * 0.5 * s.image.height};
}

glm::dvec2 centroid(const image::AovImage& img, int& count) {
    glm::dvec2 sum(0.0);
    count = 0;
    for (size_t i = 0; i < img.pixels(); ++i)
        if (img.mask[i] > 0.5f)
            sum += glm::dvec2(double(i % size_t(img.width)) + 0.5,
                              double(i / size_t(img.width)) + 0.5),
                ++count;
    return count ? sum / double(count) : sum;
}

// Renders the scene with each backend (the first is the one the others' masks are compared
// with) and checks where the sphere lands.
void check_lands_where_projected(const std::vector<std::string>& names) {
    const scene::Scene s = scene::parse_scene(kScene, "convention.json");
    const glm::dvec2 expected = project(s, {1.1, 0.9, -0.5});
    // Right of and above the image centre, clear of the edges.
    REQUIRE(expected.x > 58.0);
    REQUIRE(expected.y < 28.0);

    render::Request req;
    req.aovs = true;
    std::vector<image::AovImage> images;
    for (const auto& name : names) {
        req.backend = render::parse_backend(name);
        images.push_back(render::render_scene(s, req).image);
    }
    for (size_t i = 0; i < names.size(); ++i) {
        int count = 0;
        const glm::dvec2 c = centroid(images[i], count);
        CAPTURE(names[i], c.x, c.y, expected.x, expected.y, count);
        CHECK(count > 50);
        // The sphere's image is a small ellipse whose centroid sits within a few hundredths of
        // a pixel of its centre's projection here (measured: 0.01 in every renderer).
        CHECK(glm::length(c - expected) < 0.3);
        long long differ = 0;
        for (size_t p = 0; p < images[i].pixels(); ++p)
            differ += (images[i].mask[p] > 0.5f) != (images[0].mask[p] > 0.5f);
        CHECK(differ <= 3); // pixel centres on the silhouette may fall either way
        // The colour is there too: where the first renderer sees the sphere, each is grey.
        for (size_t p = 0; p < images[i].pixels(); ++p)
            if (images[0].mask[p] > 0.5f && images[i].mask[p] > 0.5f)
                CHECK_THAT(images[i].rgb[3 * p], Catch::Matchers::WithinAbs(0.5, 1e-3));
    }
}

} // namespace

TEST_CASE("one off-centre sphere lands on the same pixels in the marcher and Embree",
          "[convention]") {
    check_lands_where_projected({"cpu", "embree"});
}

TEST_CASE("one off-centre sphere lands on the same pixels in the marcher, POV-Ray and Blender",
          "[convention][povray][blender][external]") {
    std::vector<std::string> names = {"cpu"};
    for (const char* program : {"povray", "blender"})
        if (test::have_program(program)) names.push_back(program);
    check_lands_where_projected(names);
}
