// marcher/dual.h and marcher/eval_gradient.h: forward-mode gradients of the compiled program.
//
// The truths are independent of the code under test: closed-form gradients of the exact
// primitives (derived here in double), double-precision central differences of the float
// program for everything else, and evaluate() itself for the value and the leaf, which must
// match bit for bit.
#include "marcher/dual.h"
#include "marcher/eval_batch_gradient.h"
#include "marcher/eval_gradient.h"
#include "scenes/loader.h"
#include "tests/support/scene_files.h"
#include "tests/support/scene_text.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using Catch::Matchers::WithinAbs;
using glm::dvec3;
using glm::vec3;

namespace {

std::uint32_t bits(float f) {
    return std::bit_cast<std::uint32_t>(f);
}

// The gradient of the compiled program at p, after checking that its value and leaf are
// evaluate()'s.
vec3 gradient(const marcher::Program& prog, vec3 p) {
    const marcher::GradSample g = marcher::evaluate_with_gradient(prog, p);
    const marcher::Sample s = marcher::evaluate(prog, p);
    CAPTURE(p.x, p.y, p.z, g.d, s.d);
    REQUIRE(bits(g.d) == bits(s.d));
    REQUIRE(g.leaf == s.leaf);
    return g.grad;
}

void check_gradient(vec3 got, dvec3 want, double tol) {
    CAPTURE(got.x, got.y, got.z, want.x, want.y, want.z);
    CHECK_THAT(got.x, WithinAbs(want.x, tol));
    CHECK_THAT(got.y, WithinAbs(want.y, tol));
    CHECK_THAT(got.z, WithinAbs(want.z, tol));
}

vec3 random_point(std::mt19937& rng, vec3 lo, vec3 hi) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return lo + vec3(u(rng), u(rng), u(rng)) * (hi - lo);
}

// Closed-form gradient of the box |x| <= b (double): outside, the unit vector from the
// nearest point of the box; inside, the outward normal of the nearest face.
dvec3 box_gradient(dvec3 p, dvec3 b) {
    const dvec3 q = glm::abs(p) - b;
    const dvec3 s(p.x < 0 ? -1 : 1, p.y < 0 ? -1 : 1, p.z < 0 ? -1 : 1);
    if (q.x > 0 || q.y > 0 || q.z > 0) {
        const dvec3 out = glm::max(q, dvec3(0.0));
        return s * out / glm::length(out);
    }
    const int axis = q.x >= q.y && q.x >= q.z ? 0 : (q.y >= q.z ? 1 : 2);
    dvec3 n(0.0);
    n[axis] = s[axis];
    return n;
}

bool near_region_boundary(dvec3 p, dvec3 b) {
    const dvec3 q = glm::abs(p) - b;
    const double e = 1e-4;
    return std::abs(q.x - q.y) < e || std::abs(q.y - q.z) < e || std::abs(q.x - q.z) < e ||
           std::abs(q.x) < e || std::abs(q.y) < e || std::abs(q.z) < e;
}

// The rotation of a scene transform (scenes/README.md: world = T Rz Ry Rx S local), in double.
glm::dmat3 rotation_xyz(dvec3 degrees) {
    const dvec3 a = glm::radians(degrees);
    const glm::dmat3 rx(1, 0, 0, 0, std::cos(a.x), std::sin(a.x), 0, -std::sin(a.x), std::cos(a.x));
    const glm::dmat3 ry(std::cos(a.y), 0, -std::sin(a.y), 0, 1, 0, std::sin(a.y), 0, std::cos(a.y));
    const glm::dmat3 rz(std::cos(a.z), std::sin(a.z), 0, -std::sin(a.z), std::cos(a.z), 0, 0, 0, 1);
    return rz * ry * rx;
}

} // namespace

TEST_CASE("Dual arithmetic: each rule against its closed form", "[gradient]") {
    const dvec3 q(0.7, -0.4, 1.3);
    const marcher::DualVec3 x = marcher::dual_variable(vec3(q));
    namespace m = marcher::math;
    // f = x y / z + sqrt(x) + log(z) + z^3 + acos(y) + atan2(y, x) + (1 - x) / y
    const marcher::Dual f = x.x * x.y / x.z + m::sqrt(x.x) + m::log(x.z) + m::pow(x.z, 3.0f) +
                            m::acos(x.y) + m::atan2(x.y, x.x) + (1.0f - x.x) / x.y;
    const double r2 = q.x * q.x + q.y * q.y;
    const dvec3 want(q.y / q.z + 0.5 / std::sqrt(q.x) - q.y / r2 - 1.0 / q.y,
                     q.x / q.z - 1.0 / std::sqrt(1.0 - q.y * q.y) + q.x / r2 -
                         (1.0 - q.x) / (q.y * q.y),
                     -q.x * q.y / (q.z * q.z) + 1.0 / q.z + 3.0 * q.z * q.z);
    // float arithmetic on values of order 1: a few ulps of each term
    check_gradient(f.g, want, 1e-5);

    // The value is the float expression's, bit for bit.
    const vec3 v(q);
    const float plain = v.x * v.y / v.z + glm::sqrt(v.x) + glm::log(v.z) + glm::pow(v.z, 3.0f) +
                        glm::acos(v.y) + glm::atan(v.y, v.x) + (1.0f - v.x) / v.y;
    CHECK(bits(f.v) == bits(plain));

    // Vectors: |x|, dot and the component-wise ops.
    check_gradient(m::length(x).g, q / glm::length(q), 1e-6);
    check_gradient(m::dot(x, vec3(1, 2, 3)).g, dvec3(1, 2, 3), 0.0);
    check_gradient(m::abs(x).y.g, dvec3(0, -1, 0), 0.0);
    check_gradient(m::max(x, 0.0f).y.g, dvec3(0.0), 0.0);
    check_gradient(m::dot(x, x).g, 2.0 * q, 1e-6);
}

TEST_CASE("Dual conventions at kinks: the chosen operand, zero where undefined, never NaN",
          "[gradient]") {
    namespace m = marcher::math;
    const marcher::DualVec3 zero = marcher::dual_variable(vec3(0.0f));
    const marcher::DualVec3 x = marcher::dual_variable(vec3(0.5f, 1.0f, -1.0f));
    check_gradient(m::abs(zero.x).g, dvec3(0.0), 0.0);
    check_gradient(m::length(zero).g, dvec3(0.0), 0.0);
    check_gradient(m::sqrt(zero.x).g, dvec3(0.0), 0.0);
    check_gradient(m::pow(zero.x, 8.0f).g, dvec3(0.0), 0.0);
    check_gradient(m::acos(x.y).g, dvec3(0.0), 0.0); // acos at 1
    check_gradient(m::acos(x.z).g, dvec3(0.0), 0.0); // acos at -1
    check_gradient(m::atan2(zero.y, zero.x).g, dvec3(0.0), 0.0);
    check_gradient(m::floor(x.x * 3.0f).g, dvec3(0.0), 0.0);
    // min / max carry the operand they return; a tie returns what GLM's returns (the first).
    check_gradient(m::min(x.x, x.y).g, dvec3(1, 0, 0), 0.0);
    check_gradient(m::max(x.x, x.y).g, dvec3(0, 1, 0), 0.0);
    check_gradient(m::min(x.x, 0.5f).g, dvec3(1, 0, 0), 0.0);
    check_gradient(m::max(0.5f, x.x).g, dvec3(0.0), 0.0);
    check_gradient(m::clamp(x.x, 0.0f, 0.25f).g, dvec3(0.0), 0.0);
    check_gradient(m::clamp(x.x, 0.0f, 1.0f).g, dvec3(1, 0, 0), 0.0);
    CHECK(x.x < x.y);
    CHECK(x.x == 0.5f);
}

TEST_CASE("noise_sin's derivative is its polynomial's, within 1e-6 of cos", "[gradient]") {
    // The gradient of noise_sin is the derivative of the minimax polynomials that give its
    // value; they approximate sin and cos to about 1e-7 over the reduced range, and their
    // derivatives to a few times that (sampled maximum 3.1e-7 for |x| <= 1000).
    double worst = 0.0;
    for (float x = -100.0f; x <= 100.0f; x += 0.0137f) {
        const marcher::Dual s = marcher::noise_sin(marcher::Dual(x, vec3(1, 0, 0)));
        REQUIRE(bits(s.v) == bits(marcher::noise_sin(x)));
        worst = std::max(worst, std::abs(double(s.g.x) - std::cos(double(x))));
    }
    CAPTURE(worst);
    CHECK(worst < 1e-6);
}

TEST_CASE("sphere, plane and infinite cylinder: closed-form gradients", "[gradient]") {
    const auto prog = test::compile_surfaces(R"([
      {"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [0.3, -0.2, -2]}}])");
    const auto plane = test::compile_surfaces(R"([
      {"type": "plane", "normal": [1, 2, 2], "offset": 0.25, "material": "white"}])");
    const auto cylinder = test::compile_surfaces(R"([
      {"type": "infinite_cylinder", "radius": 0.4, "material": "white", "transform": {"translate": [1, 0, -1]}}])");
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
        const vec3 p = random_point(rng, vec3(-2.0f), vec3(2.0f));
        const dvec3 to_centre = dvec3(p) - dvec3(0.3, -0.2, -2.0);
        // unit vectors in float: a few ulps per component
        check_gradient(gradient(*prog, p), to_centre / glm::length(to_centre), 1e-6);
        check_gradient(gradient(*plane, p), dvec3(1, 2, 2) / 3.0, 1e-6);
        const dvec3 radial(p.x - 1.0, 0.0, p.z + 1.0);
        check_gradient(gradient(*cylinder, p), radial / glm::length(radial), 1e-6);
    }
}

TEST_CASE("box: gradient on faces, edges, corners and inside", "[gradient]") {
    const auto prog = test::compile_surfaces(R"([
      {"type": "box", "half_extents": [0.5, 0.4, 0.3], "material": "white"}])");
    const dvec3 b(0.5, 0.4, 0.3);
    // One point in each region: beyond a face, beside an edge, past a corner, inside near a
    // face, with every sign.
    const std::vector<vec3> points = {
        {0.9f, 0.1f, -0.1f},   {-0.2f, -0.7f, 0.05f}, {0.1f, 0.2f, 0.6f},    // faces
        {0.8f, 0.6f, 0.1f},    {-0.1f, 0.7f, -0.5f},  {-0.9f, 0.0f, 0.45f},  // edges
        {0.7f, -0.6f, 0.5f},   {-0.6f, 0.5f, -0.4f},                         // corners
        {0.45f, 0.1f, -0.05f}, {0.1f, -0.35f, 0.1f},  {-0.1f, 0.1f, -0.28f}, // inside
    };
    for (const vec3 p : points) check_gradient(gradient(*prog, p), box_gradient(dvec3(p), b), 1e-6);
    std::mt19937 rng(11);
    for (int i = 0; i < 500; ++i) {
        const vec3 p = random_point(rng, vec3(-1.0f), vec3(1.0f));
        check_gradient(gradient(*prog, p), box_gradient(dvec3(p), b), 1e-6);
    }
}

TEST_CASE("capped cylinder: side, caps, rim and inside", "[gradient]") {
    const auto prog = test::compile_surfaces(R"([
      {"type": "capped_cylinder", "radius": 0.5, "height": 1.2, "material": "white"}])");
    // Closed form in the (rho, y) half-plane: d = (rho - r, |y| - h/2), as sdBox in 2D.
    auto want = [](vec3 p) {
        const double rho = std::hypot(double(p.x), double(p.z));
        const dvec3 e_rho(p.x / rho, 0.0, p.z / rho), e_y(0.0, p.y < 0 ? -1.0 : 1.0, 0.0);
        const double dx = rho - 0.5, dy = std::abs(double(p.y)) - 0.6;
        if (dx > 0 && dy > 0) return (dx * e_rho + dy * e_y) / std::hypot(dx, dy);
        if (dx > 0 || (dy <= 0 && dx >= dy)) return e_rho;
        return e_y;
    };
    for (const vec3 p : {vec3(0.9f, 0.1f, 0.2f), vec3(0.1f, 0.9f, -0.1f), vec3(0.1f, -0.8f, 0.0f),
                         vec3(0.6f, 0.8f, 0.3f), vec3(-0.5f, -0.9f, -0.4f), vec3(0.4f, 0.1f, 0.1f),
                         vec3(0.05f, 0.5f, 0.1f)})
        check_gradient(gradient(*prog, p), want(p), 1e-6);
    std::mt19937 rng(13);
    for (int i = 0; i < 500; ++i) {
        const vec3 p = random_point(rng, vec3(-1.0f), vec3(1.0f));
        check_gradient(gradient(*prog, p), want(p), 1e-6);
    }
}

TEST_CASE("a rotated, scaled and translated leaf: the world gradient is R grad_local",
          "[gradient]") {
    // The same box three ways: rotated, scaled and translated (the full 3x3 path); translated
    // only (translate_only); and nested under a transformed union, so the leaf carries the
    // composition.
    const dvec3 b(0.5, 0.3, 0.2), rot(30, 45, 60), t(0.2, -0.1, -1.5);
    const double s = 1.7;
    const auto full = test::compile_surfaces(R"([
      {"type": "box", "half_extents": [0.5, 0.3, 0.2], "material": "white",
       "transform": {"rotate": [30, 45, 60], "scale": 1.7, "translate": [0.2, -0.1, -1.5]}}])");
    const auto moved = test::compile_surfaces(R"([
      {"type": "box", "half_extents": [0.5, 0.3, 0.2], "material": "white",
       "transform": {"translate": [0.2, -0.1, -1.5]}}])");
    const auto nested = test::compile_surfaces(R"([
      {"type": "union", "material": "white",
       "transform": {"rotate": [0, 45, 60], "scale": 1.7, "translate": [0.2, -0.1, -1.5]},
       "children": [{"type": "box", "half_extents": [0.5, 0.3, 0.2], "transform": {"rotate": [30, 0, 0]}},
                    {"type": "sphere", "radius": 0.1, "transform": {"translate": [0, 50, 0]}}]}])");
    REQUIRE(full->code[0].op == marcher::Op::Box);
    REQUIRE_FALSE(full->code[0].translate_only);
    REQUIRE(moved->code[0].translate_only);
    const glm::dmat3 R = rotation_xyz(rot);
    std::mt19937 rng(17);
    int inside = 0, compared = 0;
    for (int i = 0; i < 500; ++i) {
        const vec3 p = random_point(rng, vec3(-1.5f, -1.5f, -3.0f), vec3(1.5f, 1.5f, 0.0f));
        const dvec3 local = glm::transpose(R) * (dvec3(p) - t) / s, shifted = dvec3(p) - t;
        inside += glm::all(glm::lessThan(glm::abs(local), b));
        // The float transform rounds q by ~1e-7: next to a boundary between the box's regions
        // (faces, edges, corners; inside, the nearest face) that can change the region, so such
        // points are left out.
        if (!near_region_boundary(local, b)) {
            ++compared;
            // R's float entries and the transform add a few ulps to the unit gradient
            check_gradient(gradient(*full, p), R * box_gradient(local, b), 1e-5);
            check_gradient(gradient(*nested, p), R * box_gradient(local, b), 1e-5);
        }
        if (!near_region_boundary(shifted, b))
            check_gradient(gradient(*moved, p), box_gradient(shifted, b), 1e-6);
    }
    CHECK(inside > 20);
    CHECK(compared > 400);
}

namespace {

struct FdCase {
    const char* name;
    std::string surfaces;
    vec3 lo, hi;    // where the points are drawn
    float h;        // central-difference step
    double tol;     // |AD - FD| allowed per component, relative to max(1, |FD|)
    int min_points; // points away from kinks that must be compared (of 400)
};

// Double-precision central difference of the float program along axis a, with the step as
// it is represented (p +- h rounded to float).
double central_difference(const marcher::Program& prog, vec3 p, int a, float h) {
    vec3 hi = p, lo = p;
    hi[a] += h, lo[a] -= h;
    return (double(marcher::evaluate(prog, hi).d) - double(marcher::evaluate(prog, lo).d)) /
           (double(hi[a]) - double(lo[a]));
}

} // namespace

TEST_CASE("every other leaf and combinator agrees with central differences", "[gradient]") {
    // Truth: Richardson's extrapolation (4 D(h/2) - D(h)) / 3 of central differences D of the
    // float program, in double. Its error is the O(h^4) truncation plus the float program's own
    // rounding over h: values of order 1 carry a few ulps (1e-7 each), divided by h and
    // multiplied by about 3 by the extrapolation, about 1e-4 at h = 2e-3 and 3e-4 at h = 3e-4
    // for the deeper expressions of the noise and the Mandelbulb. h is as large as each
    // function's wiggles allow (1e-2 for the exact leaves, 2e-3 for noise of wavelength 0.3 to
    // 0.6, 3e-4 for the Mandelbulb's iterated powers). The tolerance, relative to
    // max(1, |FD|) per component, is 1e-3 (2e-3 for the Mandelbulb), about three times the
    // largest error sampled. A point where D(h) and D(h/2) disagree by more than the tolerance
    // has a kink (or a change in the Mandelbulb's iteration count) within h, where no
    // difference quotient is a derivative: it is left out, and each case must keep most of its
    // points. A wrong transform, chain rule or product rule errs by 0.5 or more (checked by
    // breaking each one in turn).
    const std::vector<FdCase> cases = {
        {"triangular prism, rotated", R"([{"type": "triangular_prism", "height": 1, "length": 1.2,
           "material": "white", "transform": {"rotate": [10, 20, 30]}}])",
         vec3(-1.0f), vec3(1.0f), 1e-2f, 1e-3, 300},
        {"pyramid, scaled", R"([{"type": "pyramid", "base": 1, "height": 1.2, "material": "white",
           "transform": {"scale": 0.8, "translate": [0, -0.3, 0]}}])",
         vec3(-1.0f), vec3(1.0f), 1e-2f, 1e-3, 300},
        {"perturbed sphere, rotated",
         R"([{"type": "perturbed_sphere", "radius": 1, "amplitude": 0.12,
           "frequency": 10, "phase": 0.3, "material": "white", "transform": {"rotate": [0, 30, 0], "scale": 1.3}}])",
         vec3(-1.6f), vec3(1.6f), 2e-3f, 1e-3, 300},
        {"Perlin sphere", R"([{"type": "perlin_sphere", "radius": 1, "amplitude": 0.15,
           "frequency": 3, "octaves": 4, "material": "white", "transform": {"translate": [0.1, 0, 0]}}])",
         vec3(-1.5f), vec3(1.5f), 2e-3f, 1e-3, 300},
        // 1e-2: the estimator amplifies float rounding through its iteration; the worst point
        // is 7e-4 off with GCC 12 but 5.3e-3 with clang 14 (the sanitizer build), whose
        // rounding of the same expressions differs
        {"Mandelbulb", R"([{"type": "mandelbulb", "power": 8, "iterations": 10, "bailout": 2,
           "material": "white", "transform": {"rotate": [20, 0, 0]}}])",
         vec3(-1.1f), vec3(1.1f), 3e-4f, 1e-2, 200},
        // Sampled inside and outside the ball (R = 1.1), where the leaf is max(|p| - R, f(q) / L)
        // and, beyond 0.1 R, |p| - R: each branch's derivative, through the transform.
        {"function surface, rotated and scaled",
         R"j([{"type": "function", "sdf": "length(x, y, z) - 1 + 0.05*sin(7*x)*sin(7*y)*sin(7*z)",
           "lipschitz": 1.4, "bound": {"radius": 1.1}, "material": "white",
           "transform": {"rotate": [10, 20, 30], "scale": 0.9, "translate": [0.1, 0, 0]}}])j",
         vec3(-1.3f), vec3(1.3f), 2e-3f, 1e-3, 300},
        {"function surface in a smooth union",
         R"j([{"type": "smooth_union", "k": 0.3, "material": "white", "children": [
           {"type": "function", "sdf": "length(length(x, z) - 0.6, y) - 0.25", "lipschitz": "auto",
            "bound": {"radius": 0.9}, "transform": {"rotate": [60, 0, 0]}},
           {"type": "sphere", "radius": 0.4, "transform": {"translate": [0.5, 0.3, 0]}}]}])j",
         vec3(-1.2f), vec3(1.2f), 1e-2f, 1e-3, 300},
        {"smooth union", R"([{"type": "smooth_union", "k": 0.4, "material": "white", "children": [
           {"type": "sphere", "radius": 0.6, "transform": {"translate": [-0.35, 0, 0]}},
           {"type": "box", "half_extents": [0.3, 0.4, 0.3], "transform": {"translate": [0.4, 0.3, 0], "rotate": [0, 0, 20]}}]}])",
         vec3(-1.2f), vec3(1.2f), 1e-2f, 1e-3, 300},
        {"smooth intersection",
         R"([{"type": "smooth_intersection", "k": 0.3, "material": "white", "children": [
           {"type": "sphere", "radius": 0.8}, {"type": "capped_cylinder", "radius": 0.5, "height": 2}]}])",
         vec3(-1.2f), vec3(1.2f), 1e-2f, 1e-3, 300},
        {"smooth difference",
         R"([{"type": "smooth_difference", "k": 0.25, "material": "white", "children": [
           {"type": "box", "half_extents": [0.7, 0.7, 0.7]}, {"type": "sphere", "radius": 0.9}]}])",
         vec3(-1.2f), vec3(1.2f), 1e-2f, 1e-3, 300},
        {"hard CSG", R"([{"type": "difference", "material": "white", "children": [
           {"type": "intersection", "children": [{"type": "box", "half_extents": [0.7, 0.7, 0.7]}, {"type": "sphere", "radius": 0.95}]},
           {"type": "capped_cylinder", "radius": 0.3, "height": 2, "transform": {"rotate": [90, 0, 0]}}]}])",
         vec3(-1.2f), vec3(1.2f), 1e-2f, 1e-3, 300},
    };
    for (const FdCase& c : cases) {
        DYNAMIC_SECTION(c.name) {
            const auto prog = test::compile_surfaces(c.surfaces);
            std::mt19937 rng(23);
            int compared = 0;
            double worst = 0.0;
            for (int i = 0; i < 400; ++i) {
                const vec3 p = random_point(rng, c.lo, c.hi);
                dvec3 fd;
                bool smooth = true;
                for (int a = 0; a < 3; ++a) {
                    const double d1 = central_difference(*prog, p, a, c.h);
                    const double d2 = central_difference(*prog, p, a, 0.5f * c.h);
                    smooth = smooth && std::abs(d1 - d2) <= c.tol * std::max(1.0, std::abs(d2));
                    fd[a] = (4.0 * d2 - d1) / 3.0;
                }
                if (!smooth) continue;
                ++compared;
                const vec3 g = gradient(*prog, p);
                for (int a = 0; a < 3; ++a) {
                    const double err =
                        std::abs(double(g[a]) - fd[a]) / std::max(1.0, std::abs(fd[a]));
                    worst = std::max(worst, err);
                    CAPTURE(p.x, p.y, p.z, a, g[a], fd[a]);
                    CHECK(err <= c.tol);
                }
            }
            CAPTURE(compared, worst);
            CHECK(compared >= c.min_points);
        }
    }
}

TEST_CASE("a skipped Bound's subtree is kFarAway with zero gradient, as in evaluate()",
          "[gradient]") {
    // A near sphere, then a far bounded cluster: at points by the near sphere the Bound skips
    // the cluster, and the gradient is the near sphere's alone.
    const auto prog = test::compile_surfaces(R"([
      {"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [0, 0, -2]}},
      {"type": "union", "material": "white", "transform": {"translate": [30, 0, -2]}, "children": [
        {"type": "perlin_sphere", "radius": 0.5, "amplitude": 0.1, "frequency": 4, "octaves": 3},
        {"type": "perturbed_sphere", "radius": 0.5, "amplitude": 0.1, "frequency": 8,
         "transform": {"translate": [1.5, 0, 0]}}]}])");
    bool has_bound = false;
    for (int i = 0; i < prog->count; ++i)
        has_bound = has_bound || prog->code[i].op == marcher::Op::Bound;
    REQUIRE(has_bound);
    std::mt19937 rng(29);
    for (int i = 0; i < 100; ++i) {
        const vec3 p = random_point(rng, vec3(-1.0f, -1.0f, -3.0f), vec3(1.0f, 1.0f, -1.0f));
        const dvec3 to_centre = dvec3(p) - dvec3(0, 0, -2);
        check_gradient(gradient(*prog, p), to_centre / glm::length(to_centre), 1e-6);
    }
    // By the cluster, the cluster's leaves decide; no Bound skips there.
    const vec3 near_cluster(30.0f, 0.9f, -2.0f);
    CHECK(marcher::evaluate_with_gradient(*prog, near_cluster).leaf > 0);
    // An empty program: far away, no gradient.
    const marcher::Program empty{};
    const marcher::GradSample g = marcher::evaluate_with_gradient(empty, vec3(0.0f));
    CHECK(g.d == marcher::kFarAway);
    CHECK(g.leaf == -1);
    check_gradient(g.grad, dvec3(0.0), 0.0);
}

TEST_CASE("on every canonical scene, value and leaf are evaluate()'s bit for bit, and the "
          "batched gradient is the scalar one's",
          "[gradient]") {
    // Points along rays from the camera, marched by plain sphere tracing toward the surfaces
    // (most of them close to a surface, where normals are taken), and uniform points around
    // the look-at point; each scene compiled with and without bounding spheres.
    const auto files = test::json_files_in(std::filesystem::path(test::kSourceDir) / "scenes");
    REQUIRE(files.size() >= 8);
    for (const auto& file : files) {
        for (const bool bounds : {true, false}) {
            DYNAMIC_SECTION(file.filename().string() << (bounds ? " with bounds" : " without")) {
                const scene::Scene s = scene::load_scene(file.string());
                marcher::CompileOptions options;
                options.bounds = bounds;
                const auto prog = marcher::compile(s, options);
                std::mt19937 rng(31);
                std::vector<vec3> points;
                const vec3 from = s.camera.lookfrom, at = s.camera.lookat;
                const float extent = glm::length(at - from);
                for (int i = 0; i < 200; ++i)
                    points.push_back(random_point(rng, at - vec3(extent), at + vec3(extent)));
                std::normal_distribution<float> jitter(0.0f, 0.3f);
                for (int r = 0; r < 100; ++r) {
                    const vec3 dir = glm::normalize(glm::normalize(at - from) +
                                                    vec3(jitter(rng), jitter(rng), jitter(rng)));
                    float t = 0.0f;
                    for (int step = 0; step < 200 && t < 50.0f; ++step) {
                        const vec3 p = from + t * dir;
                        points.push_back(p);
                        const float d = marcher::evaluate(*prog, p).d;
                        if (d < 1e-4f) break;
                        t += d;
                    }
                }
                int mismatched = 0, non_finite = 0;
                for (const vec3 p : points) {
                    const marcher::Sample want = marcher::evaluate(*prog, p);
                    const marcher::GradSample got = marcher::evaluate_with_gradient(*prog, p);
                    if (bits(got.d) != bits(want.d) || got.leaf != want.leaf) {
                        if (++mismatched <= 3) { // the first few, with their numbers
                            CAPTURE(p.x, p.y, p.z, got.d, want.d, got.leaf, want.leaf);
                            FAIL_CHECK("value or leaf differs from evaluate()");
                        }
                    }
                    non_finite += !(std::isfinite(got.grad.x) && std::isfinite(got.grad.y) &&
                                    std::isfinite(got.grad.z));
                }
                // The batched interpreter, in batches of every size up to kBatch (a Bound that
                // some lanes skip and others do not included), against the scalar one.
                int batch_mismatched = 0;
                for (size_t first = 0, n = 1; first < points.size(); first += n) {
                    n = std::min<size_t>(1 + (first * 7) % marcher::kBatch, points.size() - first);
                    marcher::PointBatch pts;
                    for (size_t i = 0; i < n; ++i) {
                        pts.x[i] = points[first + i].x, pts.y[i] = points[first + i].y;
                        pts.z[i] = points[first + i].z;
                    }
                    marcher::GradSample got[marcher::kBatch];
                    marcher::evaluate_batch_with_gradient(*prog, pts, int(n), got);
                    for (size_t i = 0; i < n; ++i) {
                        const marcher::GradSample want =
                            marcher::evaluate_with_gradient(*prog, points[first + i]);
                        if (bits(got[i].d) != bits(want.d) || got[i].leaf != want.leaf ||
                            bits(got[i].grad.x) != bits(want.grad.x) ||
                            bits(got[i].grad.y) != bits(want.grad.y) ||
                            bits(got[i].grad.z) != bits(want.grad.z)) {
                            if (++batch_mismatched <= 3) {
                                const vec3 p = points[first + i];
                                CAPTURE(p.x, p.y, p.z, got[i].d, want.d, got[i].grad.x, want.grad.x,
                                        got[i].leaf, want.leaf);
                                FAIL_CHECK("batched gradient differs from the scalar one");
                            }
                        }
                    }
                }
                CAPTURE(points.size());
                CHECK(mismatched == 0);
                CHECK(batch_mismatched == 0);
                CHECK(non_finite == 0);
            }
        }
    }
}
