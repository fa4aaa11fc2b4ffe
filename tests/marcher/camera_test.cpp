// marcher/camera.h and sample positions: rays against hand-computed directions.
#include "marcher/camera.h"
#include "marcher/pixel.h"
#include "tests/support/scene_text.h"

#include <catch2/catch.hpp>

#include <cmath>

using Catch::Matchers::WithinAbs;

namespace {
double angle_deg(glm::vec3 a, glm::vec3 b) {
    return glm::degrees(
        std::acos(glm::clamp(double(glm::dot(glm::normalize(a), glm::normalize(b))), -1.0, 1.0)));
}
} // namespace

TEST_CASE("the centre of the image looks along the view direction", "[camera]") {
    const glm::vec3 from(1, 2, 3), at(-2, 0.5f, -4);
    const auto cam = marcher::make_camera(
        marcher::make_camera_pose(from, at, glm::vec3(0, 1, 0), 60.0f), 640, 480);
    const marcher::Ray r = cam.ray(320.0f, 240.0f);
    CHECK(r.origin == from);
    CHECK_THAT(angle_deg(r.dir, at - from), WithinAbs(0.0, 1e-3));
    CHECK_THAT(glm::length(r.dir), WithinAbs(1.0, 1e-6));
}

TEST_CASE("edge rays span the vertical fov and the aspect ratio", "[camera]") {
    const float vfov = 50.0f;
    const int w = 800, h = 400;
    const auto cam = marcher::make_camera(
        marcher::make_camera_pose({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, vfov), w, h);
    const glm::vec3 view(0, 0, -1);
    // Top edge centre: half the vertical fov, upward.
    const marcher::Ray top = cam.ray(w / 2.0f, 0.0f);
    CHECK_THAT(angle_deg(top.dir, view), WithinAbs(vfov / 2.0, 1e-3));
    CHECK(top.dir.y > 0.0f);
    // Right edge centre: atan(aspect * tan(vfov/2)), toward +x (right-handed, y up, -z view).
    const double half_h = std::atan(2.0 * std::tan(glm::radians(vfov / 2.0)));
    const marcher::Ray right = cam.ray(float(w), h / 2.0f);
    CHECK_THAT(angle_deg(right.dir, view), WithinAbs(glm::degrees(half_h), 1e-3));
    CHECK(right.dir.x > 0.0f);
    // Pixel rows go downward: the bottom edge looks down.
    CHECK(cam.ray(w / 2.0f, float(h)).dir.y < 0.0f);
}

TEST_CASE("vup tilts the image", "[camera]") {
    // Up = +x: the top edge of the image looks toward +x.
    const auto cam = marcher::make_camera(
        marcher::make_camera_pose({0, 0, 0}, {0, 0, -1}, {1, 0, 0}, 90.0f), 100, 100);
    const marcher::Ray top = cam.ray(50.0f, 0.0f);
    CHECK_THAT(double(top.dir.x), WithinAbs(std::sqrt(0.5), 1e-5));
    CHECK_THAT(double(top.dir.y), WithinAbs(0.0, 1e-6));
}

TEST_CASE("one sample per pixel is the pixel centre; more are jittered inside it",
          "[camera][sampling]") {
    const auto prog = test::compile_surfaces("[]");
    marcher::Frame f = marcher::make_frame(*prog, {16, 8, 1});
    const glm::vec2 c = marcher::sample_position(3, 5, 0, f);
    CHECK(c == glm::vec2(3.5f, 5.5f));

    f.spp = 16;
    glm::vec2 mean(0.0f);
    for (int s = 0; s < 16; ++s) {
        const glm::vec2 p = marcher::sample_position(3, 5, s, f);
        CHECK(p.x >= 3.0f);
        CHECK(p.x < 4.0f);
        CHECK(p.y >= 5.0f);
        CHECK(p.y < 6.0f);
        CHECK(p == marcher::sample_position(3, 5, s, f)); // counter-based: repeatable
        mean += p / 16.0f;
    }
    CHECK_THAT(mean.x, WithinAbs(3.5, 0.2));
    CHECK_THAT(mean.y, WithinAbs(5.5, 0.2));
    const glm::vec2 a = marcher::sample_position(3, 5, 1, f);
    f.seed = 99;
    CHECK(a != marcher::sample_position(3, 5, 1, f));
}
