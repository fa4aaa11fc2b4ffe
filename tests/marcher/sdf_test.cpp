// Tests of marcher/sdf.h against independently computed Euclidean distances.
//
// Every primitive in sdf.h is documented as exact, so each one is compared, at thousands of
// fixed-seed random points inside and around the shape, with a reference distance computed in
// double precision from the documented geometry alone: polyhedra as triangle meshes written out
// here with the references' closest-point-on-triangle routine (Ericson, Real-Time Collision
// Detection, 5.1.5), the capped cylinder from its lateral surface and cap disks, and the
// remaining shapes from their closed forms. The reference is evaluated at the very float point
// handed to the code under test, so only the code's own rounding and mistakes show.
//
// Exactness also implies the Lipschitz constant 1 and |grad| = 1 almost everywhere; both are
// sampled directly (random point pairs, central differences).
#include "marcher/sdf.h"

#include "reference/common/closest_point_on_triangle.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using glm::dvec2;
using glm::dvec3;
using glm::vec2;
using glm::vec3;
using reference::closest_point_on_triangle;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt3 = 1.7320508075688772;

// Agreement demanded of an exact SDF: 1e-5 relative, with an absolute floor for values near
// zero, where a float result cannot be relatively accurate.
constexpr double kRel = 1e-5;
constexpr double kAbsFloor = 1e-6;
double tolerance(double expected) {
    return std::max(kRel * std::abs(expected), kAbsFloor);
}

// ---- Reference geometry, in double ------------------------------------------------------------

// Closest point to p on the segment ab.
dvec3 closestOnSegment(dvec3 p, dvec3 a, dvec3 b) {
    const dvec3 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return a + t * ab;
}

using Tri = std::array<dvec3, 3>;

// A convex polyhedron given by its boundary triangles. The signed distance is the distance to
// the nearest triangle, negative when p lies behind every face plane.
struct ConvexMesh {
    std::vector<Tri> tris;

    dvec3 centroid() const {
        dvec3 s(0.0);
        for (const Tri& t : tris) s += t[0] + t[1] + t[2];
        return s / (3.0 * static_cast<double>(tris.size()));
    }
    double area() const {
        double s = 0.0;
        for (const Tri& t : tris) s += 0.5 * glm::length(glm::cross(t[1] - t[0], t[2] - t[0]));
        return s;
    }
    double signedDistance(dvec3 p) const {
        const dvec3 interior = centroid();
        double d = kInf;
        bool inside = true;
        for (const Tri& t : tris) {
            d = std::min(d, glm::length(p - closest_point_on_triangle(p, t[0], t[1], t[2])));
            dvec3 n = glm::cross(t[1] - t[0], t[2] - t[0]);
            if (glm::dot(n, interior - t[0]) > 0.0) n = -n; // make it point outward
            if (glm::dot(n, p - t[0]) > 0.0) inside = false;
        }
        return inside ? -d : d;
    }
    void addQuad(dvec3 a, dvec3 b, dvec3 c, dvec3 d) { // a b c d in cyclic order
        tris.push_back({a, b, c});
        tris.push_back({a, c, d});
    }
};

ConvexMesh boxMesh(dvec3 b) {
    std::array<dvec3, 8> v;
    for (int i = 0; i < 8; ++i)
        v[i] = dvec3(i & 1 ? b.x : -b.x, i & 2 ? b.y : -b.y, i & 4 ? b.z : -b.z);
    ConvexMesh m;
    m.addQuad(v[0], v[2], v[6], v[4]); // x = -b.x
    m.addQuad(v[1], v[3], v[7], v[5]); // x = +b.x
    m.addQuad(v[0], v[1], v[5], v[4]); // y = -b.y
    m.addQuad(v[2], v[3], v[7], v[6]); // y = +b.y
    m.addQuad(v[0], v[1], v[3], v[2]); // z = -b.z
    m.addQuad(v[4], v[5], v[7], v[6]); // z = +b.z
    return m;
}

// Equilateral triangle of altitude h, centroid at the origin, apex toward +y: apex at 2h/3,
// base at -h/3, side 2h/sqrt(3).
std::array<dvec2, 3> equilateralTriangle(double h) {
    const double half_side = h / kSqrt3;
    return {dvec2(0.0, 2.0 * h / 3.0), dvec2(-half_side, -h / 3.0), dvec2(half_side, -h / 3.0)};
}

ConvexMesh prismMesh(double height, double length) {
    const auto t = equilateralTriangle(height);
    const double hz = 0.5 * length;
    ConvexMesh m;
    m.tris.push_back({dvec3(t[0], -hz), dvec3(t[1], -hz), dvec3(t[2], -hz)});
    m.tris.push_back({dvec3(t[0], hz), dvec3(t[1], hz), dvec3(t[2], hz)});
    for (int i = 0; i < 3; ++i) {
        const dvec2 a = t[i], b = t[(i + 1) % 3];
        m.addQuad(dvec3(a, -hz), dvec3(b, -hz), dvec3(b, hz), dvec3(a, hz));
    }
    return m;
}

ConvexMesh pyramidMesh(double base, double height) {
    const double hb = 0.5 * base;
    const std::array<dvec3, 4> c = {dvec3(-hb, 0.0, -hb), dvec3(hb, 0.0, -hb), dvec3(hb, 0.0, hb),
                                    dvec3(-hb, 0.0, hb)};
    const dvec3 apex(0.0, height, 0.0);
    ConvexMesh m;
    m.addQuad(c[0], c[1], c[2], c[3]);
    for (int i = 0; i < 4; ++i) m.tris.push_back({c[i], c[(i + 1) % 4], apex});
    return m;
}

// Signed distance to the equilateral triangle in 2D: nearest edge, negative inside.
double equilateralTriangleDistance(dvec2 p, double h) {
    const auto t = equilateralTriangle(h);
    const dvec2 centre(0.0);
    double d = kInf;
    bool inside = true;
    for (int i = 0; i < 3; ++i) {
        const dvec2 a = t[i], b = t[(i + 1) % 3];
        const dvec3 q = closestOnSegment(dvec3(p, 0.0), dvec3(a, 0.0), dvec3(b, 0.0));
        d = std::min(d, glm::length(dvec2(q) - p));
        dvec2 n(b.y - a.y, a.x - b.x);
        if (glm::dot(n, centre - a) > 0.0) n = -n;
        if (glm::dot(n, p - a) > 0.0) inside = false;
    }
    return inside ? -d : d;
}

// Capped cylinder of radius r around the axis `axis` (0 = x, 1 = y, 2 = z), |p[axis]| <= hh:
// nearest of the lateral surface and the two cap disks, negative inside.
double cappedCylinderDistance(dvec3 p, double r, double hh, int axis = 1) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const double rho = std::hypot(p[u], p[w]);
    // Unit radial direction; on the axis every direction is equally near.
    dvec3 radial(0.0);
    if (rho > 0.0) {
        radial[u] = p[u] / rho;
        radial[w] = p[w] / rho;
    } else {
        radial[u] = 1.0;
    }
    dvec3 lateral = r * radial;
    lateral[axis] = std::clamp(p[axis], -hh, hh);
    double d = glm::length(p - lateral);
    for (double cap : {-hh, hh}) {
        dvec3 q = p;
        if (rho > r) q = r * radial; // outside the disk's rim: its nearest point is on the rim
        q[axis] = cap;
        d = std::min(d, glm::length(p - q));
    }
    const bool inside = rho <= r && std::abs(p[axis]) <= hh;
    return inside ? -d : d;
}

// ---- Sampling ---------------------------------------------------------------------------------

struct Sampler {
    std::mt19937 rng;
    explicit Sampler(unsigned seed) : rng(seed) {}

    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    vec3 inBox(dvec3 lo, dvec3 hi) {
        return vec3(static_cast<float>(uniform(lo.x, hi.x)),
                    static_cast<float>(uniform(lo.y, hi.y)),
                    static_cast<float>(uniform(lo.z, hi.z)));
    }
    // Half the points in the shape's bounding box (many inside and near the surface), half in
    // the box grown by half its largest extent plus 0.25 (outside, at larger distances).
    vec3 aroundShape(dvec3 lo, dvec3 hi) {
        if (rng() & 1u) return inBox(lo, hi);
        const dvec3 ext = hi - lo;
        const double margin = 0.5 * std::max(ext.x, std::max(ext.y, ext.z)) + 0.25;
        return inBox(lo - margin, hi + margin);
    }
    dvec3 direction() {
        std::normal_distribution<double> g(0.0, 1.0);
        dvec3 d;
        do d = dvec3(g(rng), g(rng), g(rng));
        while (glm::length(d) < 1e-3);
        return glm::normalize(d);
    }
};

// Compares f with the reference at n sampled points; reports the first few disagreements with
// their numbers, and requires both inside and outside points among the samples.
void checkExact(const std::function<float(vec3)>& f, const std::function<double(dvec3)>& truth,
                const std::function<vec3()>& sample, int n, bool need_inside = true) {
    int failures = 0, inside = 0, outside = 0;
    double worst = 0.0; // largest |error| / tolerance
    for (int i = 0; i < n; ++i) {
        const vec3 p = sample();
        const double expected = truth(dvec3(p));
        const float actual = f(p);
        (expected < 0.0 ? inside : outside) += 1;
        const double tol = tolerance(expected);
        const double err = std::abs(static_cast<double>(actual) - expected);
        worst = std::max(worst, err / tol);
        if (!(err <= tol)) {
            if (++failures <= 5) {
                INFO("p = (" << p.x << ", " << p.y << ", " << p.z << ")");
                CHECK_THAT(static_cast<double>(actual), Catch::Matchers::WithinAbs(expected, tol));
            }
        }
    }
    CAPTURE(n, inside, outside, worst);
    CHECK(failures == 0);
    CHECK(outside > n / 10);
    if (need_inside) CHECK(inside > n / 10);
}

constexpr int kPoints = 4000;

// ---- Sanity of the reference itself -----------------------------------------------------------

TEST_CASE("the reference closest_point_on_triangle agrees with brute force", "[sdf]") {
    Sampler s(11);
    constexpr int kGrid = 200;
    for (int trial = 0; trial < 40; ++trial) {
        const dvec3 a(s.inBox(dvec3(-1.0), dvec3(1.0))), b(s.inBox(dvec3(-1.0), dvec3(1.0))),
            c(s.inBox(dvec3(-1.0), dvec3(1.0)));
        const dvec3 p(s.inBox(dvec3(-2.0), dvec3(2.0)));
        const dvec3 q = closest_point_on_triangle(p, a, b, c);
        // The answer lies on the triangle: barycentric coordinates in [0, 1] and in its plane.
        const dvec3 n = glm::cross(b - a, c - a);
        const double area2 = glm::length(n);
        const double u = glm::dot(glm::cross(c - b, q - b), n) / (area2 * area2);
        const double v = glm::dot(glm::cross(a - c, q - c), n) / (area2 * area2);
        const double w = 1.0 - u - v;
        CAPTURE(trial, u, v, w);
        CHECK(std::min(u, std::min(v, w)) >= -1e-9);
        CHECK(std::abs(glm::dot(q - a, n)) / area2 <= 1e-9);
        // ... and no grid point of the triangle is nearer.
        double grid_min = kInf;
        for (int i = 0; i <= kGrid; ++i)
            for (int j = 0; i + j <= kGrid; ++j) {
                const dvec3 g = a + (b - a) * (double(i) / kGrid) + (c - a) * (double(j) / kGrid);
                grid_min = std::min(grid_min, glm::length(p - g));
            }
        const double d = glm::length(p - q);
        const double spacing = (glm::length(b - a) + glm::length(c - a)) / kGrid;
        CHECK(d <= grid_min + 1e-12);
        CHECK(d >= grid_min - spacing);
    }
}

TEST_CASE("the reference meshes have the documented shapes", "[sdf]") {
    // Surface areas from the documented dimensions.
    const dvec3 b(0.5, 1.5, 0.25);
    CHECK_THAT(boxMesh(b).area(),
               Catch::Matchers::WithinRel(8.0 * (b.x * b.y + b.y * b.z + b.z * b.x), 1e-12));
    CHECK_THAT(boxMesh(b).signedDistance(dvec3(0.0)), Catch::Matchers::WithinAbs(-0.25, 1e-12));

    const double h = 1.5, len = 0.7, side = 2.0 * h / kSqrt3;
    CHECK_THAT(prismMesh(h, len).area(),
               Catch::Matchers::WithinRel(2.0 * 0.5 * side * h + 3.0 * side * len, 1e-12));
    // Centroid at the origin, so the inradius is h/3; apex at 2h/3 on the y axis.
    CHECK_THAT(prismMesh(h, 10.0).signedDistance(dvec3(0.0)),
               Catch::Matchers::WithinAbs(-h / 3.0, 1e-12));
    CHECK_THAT(prismMesh(h, len).signedDistance(dvec3(0.0, 2.0 * h / 3.0 + 1.0, 0.0)),
               Catch::Matchers::WithinAbs(1.0, 1e-12));
    CHECK_THAT(equilateralTriangleDistance(dvec2(0.0, -h / 3.0 - 0.5), h),
               Catch::Matchers::WithinAbs(0.5, 1e-12));

    const double base = 1.2, height = 0.8, slant = std::hypot(height, 0.5 * base);
    CHECK_THAT(pyramidMesh(base, height).area(),
               Catch::Matchers::WithinRel(base * base + 4.0 * 0.5 * base * slant, 1e-12));
    CHECK_THAT(pyramidMesh(base, height).signedDistance(dvec3(0.0, height + 0.3, 0.0)),
               Catch::Matchers::WithinAbs(0.3, 1e-12));
    CHECK_THAT(pyramidMesh(base, height).signedDistance(dvec3(0.0, -0.3, 0.0)),
               Catch::Matchers::WithinAbs(0.3, 1e-12));

    CHECK_THAT(cappedCylinderDistance(dvec3(0.0), 0.5, 2.0),
               Catch::Matchers::WithinAbs(-0.5, 1e-12));
    CHECK_THAT(cappedCylinderDistance(dvec3(0.0, 0.1, 0.0), 5.0, 0.3),
               Catch::Matchers::WithinAbs(-0.2, 1e-12));
    CHECK_THAT(cappedCylinderDistance(dvec3(4.0, 3.0 + 1.0, 0.0), 1.0, 1.0),
               Catch::Matchers::WithinAbs(std::hypot(3.0, 3.0), 1e-12));
    CHECK_THAT(cappedCylinderDistance(dvec3(0.0, 0.0, 2.0), 1.0, 0.5, 2),
               Catch::Matchers::WithinAbs(1.5, 1e-12));
}

// ---- Exactness of each primitive --------------------------------------------------------------

TEST_CASE("sdSphere matches the exact distance to the sphere", "[sdf]") {
    Sampler s(1);
    for (float r : {0.5f, 1.0f, 2.5f, 0.01f}) {
        CAPTURE(r);
        const dvec3 e(r);
        checkExact([&](vec3 p) { return marcher::sdSphere(p, r); },
                   [&](dvec3 p) { return glm::length(p) - double(r); },
                   [&] { return s.aroundShape(-e, e); }, kPoints);
    }
}

TEST_CASE("sdBox matches the exact distance to its triangle mesh", "[sdf]") {
    Sampler s(2);
    for (vec3 b :
         {vec3(1.0f), vec3(0.5f, 1.5f, 0.25f), vec3(2.0f, 0.01f, 1.0f), vec3(0.02f, 0.02f, 3.0f)}) {
        CAPTURE(b.x, b.y, b.z);
        const ConvexMesh mesh = boxMesh(dvec3(b));
        checkExact([&](vec3 p) { return marcher::sdBox(p, b); },
                   [&](dvec3 p) { return mesh.signedDistance(p); },
                   [&] { return s.aroundShape(-dvec3(b), dvec3(b)); }, kPoints);
    }
}

TEST_CASE("sdTriPrism matches the exact distance to its triangle mesh", "[sdf]") {
    Sampler s(3);
    for (vec2 hl : {vec2(1.0f, 1.0f), vec2(1.5f, 0.05f), vec2(0.06f, 2.0f), vec2(2.0f, 3.0f)}) {
        const float height = hl.x, length = hl.y;
        CAPTURE(height, length);
        const ConvexMesh mesh = prismMesh(height, length);
        const dvec3 lo(-height / kSqrt3, -height / 3.0, -0.5 * length);
        const dvec3 hi(height / kSqrt3, 2.0 * height / 3.0, 0.5 * length);
        checkExact([&](vec3 p) { return marcher::sdTriPrism(p, height, length); },
                   [&](dvec3 p) { return mesh.signedDistance(p); },
                   [&] { return s.aroundShape(lo, hi); }, kPoints);
    }
}

TEST_CASE("sdPyramid matches the exact distance to its triangle mesh", "[sdf]") {
    Sampler s(4);
    for (vec2 bh : {vec2(1.0f, 1.0f), vec2(2.0f, 0.05f), vec2(0.1f, 2.0f), vec2(1.5f, 0.8f)}) {
        const float base = bh.x, height = bh.y;
        CAPTURE(base, height);
        const ConvexMesh mesh = pyramidMesh(base, height);
        const dvec3 lo(-0.5 * base, 0.0, -0.5 * base), hi(0.5 * base, height, 0.5 * base);
        checkExact([&](vec3 p) { return marcher::sdPyramid(p, base, height); },
                   [&](dvec3 p) { return mesh.signedDistance(p); },
                   [&] { return s.aroundShape(lo, hi); }, kPoints);
    }
}

TEST_CASE("sdCappedCylinder matches the distance to its lateral surface and caps", "[sdf]") {
    Sampler s(5);
    for (vec2 rh : {vec2(0.5f, 1.0f), vec2(1.0f, 0.02f), vec2(0.02f, 2.0f), vec2(1.5f, 0.7f)}) {
        const float r = rh.x, height = rh.y;
        CAPTURE(r, height);
        const dvec3 hi(r, 0.5 * height, r);
        checkExact([&](vec3 p) { return marcher::sdCappedCylinder(p, r, height); },
                   [&](dvec3 p) { return cappedCylinderDistance(p, r, 0.5 * height); },
                   [&] { return s.aroundShape(-hi, hi); }, kPoints);
    }
}

TEST_CASE("sdInfiniteCylinder matches the distance to the y axis minus the radius", "[sdf]") {
    Sampler s(6);
    for (float r : {0.3f, 1.0f, 0.01f}) {
        CAPTURE(r);
        checkExact([&](vec3 p) { return marcher::sdInfiniteCylinder(p, r); },
                   [&](dvec3 p) { return std::hypot(p.x, p.z) - r; },
                   [&] { return s.aroundShape(dvec3(-r, -10.0, -r), dvec3(r, 10.0, r)); }, kPoints);
    }
}

TEST_CASE("sdPlane matches the signed distance to the plane", "[sdf]") {
    Sampler s(7);
    for (int i = 0; i < 8; ++i) {
        const vec3 n(s.direction());
        const float offset = static_cast<float>(s.uniform(-1.0, 1.0));
        const dvec3 nd = glm::normalize(dvec3(n)); // the plane's exact unit normal
        CAPTURE(n.x, n.y, n.z, offset);
        checkExact([&](vec3 p) { return marcher::sdPlane(p, n, offset); },
                   [&](dvec3 p) { return glm::dot(p, nd) - offset; },
                   [&] { return s.inBox(dvec3(-2.0), dvec3(2.0)); }, 1000);
    }
}

TEST_CASE("udSegment (2D and 3D) matches the distance to the nearest point of the segment",
          "[sdf]") {
    Sampler s(8);
    for (int i = 0; i < 20; ++i) {
        const vec3 a = s.inBox(dvec3(-1.0), dvec3(1.0)), b = s.inBox(dvec3(-1.0), dvec3(1.0));
        CAPTURE(i, a.x, a.y, a.z, b.x, b.y, b.z);
        const auto box = [&] { return s.inBox(dvec3(-2.0), dvec3(2.0)); };
        checkExact(
            [&](vec3 p) { return marcher::udSegment(p, a, b); },
            [&](dvec3 p) { return glm::length(p - closestOnSegment(p, dvec3(a), dvec3(b))); }, box,
            500, false);
        const vec2 a2(a), b2(b);
        checkExact([&](vec3 p) { return marcher::udSegment(vec2(p), a2, b2); },
                   [&](dvec3 p) {
                       const dvec3 q = dvec3(p.x, p.y, 0.0);
                       return glm::length(
                           q - closestOnSegment(q, dvec3(dvec2(a2), 0.0), dvec3(dvec2(b2), 0.0)));
                   },
                   box, 500, false);
    }
}

TEST_CASE("udTriangle matches the distance to the nearest point of the filled triangle", "[sdf]") {
    Sampler s(9);
    for (int i = 0; i < 20; ++i) {
        vec3 a, b, c;
        do {
            a = s.inBox(dvec3(-1.0), dvec3(1.0));
            b = s.inBox(dvec3(-1.0), dvec3(1.0));
            c = s.inBox(dvec3(-1.0), dvec3(1.0));
        } while (glm::length(glm::cross(dvec3(b - a), dvec3(c - a))) < 0.05);
        CAPTURE(i, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z);
        checkExact([&](vec3 p) { return marcher::udTriangle(p, a, b, c); },
                   [&](dvec3 p) {
                       return glm::length(
                           p - closest_point_on_triangle(p, dvec3(a), dvec3(b), dvec3(c)));
                   },
                   [&] { return s.inBox(dvec3(-2.0), dvec3(2.0)); }, 500, false);
    }
}

TEST_CASE("sdEquilateralTriangle matches the signed distance to the documented triangle", "[sdf]") {
    Sampler s(10);
    for (float h : {1.0f, 0.05f, 3.0f}) {
        CAPTURE(h);
        const dvec3 lo(-h / kSqrt3, -h / 3.0, 0.0), hi(h / kSqrt3, 2.0 * h / 3.0, 0.0);
        checkExact([&](vec3 p) { return marcher::sdEquilateralTriangle(vec2(p), h); },
                   [&](dvec3 p) { return equilateralTriangleDistance(dvec2(p), h); },
                   [&] { return s.aroundShape(lo, hi); }, kPoints);
    }
}

TEST_CASE("opExtrude of a disk along z is the exact capped cylinder around z", "[sdf]") {
    Sampler s(12);
    for (vec2 rl : {vec2(0.5f, 0.8f), vec2(1.0f, 0.02f), vec2(0.03f, 1.5f)}) {
        const float r = rl.x, half_length = rl.y;
        CAPTURE(r, half_length);
        const dvec3 hi(r, r, half_length);
        checkExact(
            [&](vec3 p) {
                return marcher::opExtrude(glm::length(vec2(p.x, p.y)) - r, p.z, half_length);
            },
            [&](dvec3 p) { return cappedCylinderDistance(p, r, half_length, 2); },
            [&] { return s.aroundShape(-hi, hi); }, kPoints);
    }
}

// ---- Lipschitz constant and gradient norm -----------------------------------------------------

struct Named {
    std::string name;
    std::function<float(vec3)> f;
    dvec3 lo, hi; // the shape's bounding box, for sampling
};

std::vector<Named> exactFunctions() {
    const vec3 sa(-0.3f, 0.2f, 0.5f), sb(0.7f, -0.4f, 0.1f), sc(0.1f, 0.8f, -0.6f);
    const vec3 plane_n = vec3(glm::normalize(dvec3(0.3, -0.8, 0.52)));
    return {
        {"sdSphere", [](vec3 p) { return marcher::sdSphere(p, 0.8f); }, dvec3(-0.8), dvec3(0.8)},
        {"sdBox", [](vec3 p) { return marcher::sdBox(p, vec3(0.5f, 1.0f, 0.25f)); },
         dvec3(-0.5, -1.0, -0.25), dvec3(0.5, 1.0, 0.25)},
        {"sdBox thin", [](vec3 p) { return marcher::sdBox(p, vec3(1.0f, 0.01f, 0.7f)); },
         dvec3(-1.0, -0.01, -0.7), dvec3(1.0, 0.01, 0.7)},
        {"sdTriPrism", [](vec3 p) { return marcher::sdTriPrism(p, 1.2f, 0.8f); },
         dvec3(-1.2 / kSqrt3, -0.4, -0.4), dvec3(1.2 / kSqrt3, 0.8, 0.4)},
        {"sdCappedCylinder", [](vec3 p) { return marcher::sdCappedCylinder(p, 0.6f, 1.0f); },
         dvec3(-0.6, -0.5, -0.6), dvec3(0.6, 0.5, 0.6)},
        {"sdPyramid", [](vec3 p) { return marcher::sdPyramid(p, 1.0f, 1.3f); },
         dvec3(-0.5, 0.0, -0.5), dvec3(0.5, 1.3, 0.5)},
        {"sdPyramid flat", [](vec3 p) { return marcher::sdPyramid(p, 2.0f, 0.1f); },
         dvec3(-1.0, 0.0, -1.0), dvec3(1.0, 0.1, 1.0)},
        {"sdInfiniteCylinder", [](vec3 p) { return marcher::sdInfiniteCylinder(p, 0.4f); },
         dvec3(-0.4, -1.0, -0.4), dvec3(0.4, 1.0, 0.4)},
        {"sdPlane", [plane_n](vec3 p) { return marcher::sdPlane(p, plane_n, 0.2f); }, dvec3(-1.0),
         dvec3(1.0)},
        {"udSegment 3D", [sa, sb](vec3 p) { return marcher::udSegment(p, sa, sb); }, dvec3(-0.5),
         dvec3(0.5)},
        {"udSegment 2D",
         [sa, sb](vec3 p) { return marcher::udSegment(vec2(p), vec2(sa), vec2(sb)); }, dvec3(-0.5),
         dvec3(0.5)},
        {"udTriangle", [sa, sb, sc](vec3 p) { return marcher::udTriangle(p, sa, sb, sc); },
         dvec3(-0.5), dvec3(0.5)},
        {"sdEquilateralTriangle",
         [](vec3 p) { return marcher::sdEquilateralTriangle(vec2(p), 0.9f); },
         dvec3(-0.9 / kSqrt3, -0.3, -0.5), dvec3(0.9 / kSqrt3, 0.6, 0.5)},
        {"opExtrude",
         [](vec3 p) {
             return marcher::opExtrude(marcher::sdEquilateralTriangle(vec2(p), 0.5f), p.z, 0.3f);
         },
         dvec3(-0.5 / kSqrt3, -0.5 / 3.0, -0.3), dvec3(0.5 / kSqrt3, 1.0 / 3.0, 0.3)},
    };
}

TEST_CASE("exact SDFs are 1-Lipschitz on random point pairs", "[sdf]") {
    Sampler s(13);
    for (const Named& fn : exactFunctions()) {
        CAPTURE(fn.name);
        int failures = 0;
        double worst_ratio = 0.0;
        for (int i = 0; i < 2000; ++i) {
            const vec3 a = s.aroundShape(fn.lo, fn.hi);
            // Separations from 1e-3 to 1, log-uniform: close pairs probe the local slope.
            const double sep = std::pow(10.0, s.uniform(-3.0, 0.0));
            const vec3 b = vec3(dvec3(a) + sep * s.direction());
            const double dist = glm::length(dvec3(b) - dvec3(a));
            const double df = std::abs(double(fn.f(a)) - double(fn.f(b)));
            worst_ratio = std::max(worst_ratio, df / dist);
            // Float slack: each value carries a rounding error of a few 1e-7 at these scales.
            if (!(df <= (1.0 + 1e-3) * dist + 2e-6) && ++failures <= 5) {
                INFO("a = (" << a.x << ", " << a.y << ", " << a.z << "), b = (" << b.x << ", "
                             << b.y << ", " << b.z << ")");
                CHECK(df <= (1.0 + 1e-3) * dist + 2e-6);
            }
        }
        CAPTURE(worst_ratio);
        CHECK(failures == 0);
    }
}

TEST_CASE("exact SDFs have a gradient of unit norm almost everywhere", "[sdf]") {
    Sampler s(14);
    constexpr double h = 1e-3;
    for (const Named& fn : exactFunctions()) {
        CAPTURE(fn.name);
        std::vector<double> norms;                  // every sampled point
        double min_smooth = kInf, max_smooth = 0.0; // norms where f is smooth across the stencil
        int smooth = 0;
        for (int i = 0; i < 2000; ++i) {
            const vec3 p = s.aroundShape(fn.lo, fn.hi);
            const double f0 = fn.f(p);
            dvec3 g;
            double bend = 0.0; // largest second difference, relative to h
            for (int k = 0; k < 3; ++k) {
                vec3 pp = p, pm = p;
                pp[k] = static_cast<float>(double(p[k]) + h);
                pm[k] = static_cast<float>(double(p[k]) - h);
                const double fp = fn.f(pp), fm = fn.f(pm);
                g[k] = (fp - fm) / (double(pp[k]) - double(pm[k]));
                bend = std::max(bend, std::abs(fp + fm - 2.0 * f0) / h);
            }
            const double norm = glm::length(g);
            norms.push_back(norm);
            // A crease (a medial surface inside a polyhedron, the axis of a cylinder) inside the
            // stencil shows as a kink, a second difference of order h; there the central
            // differences mix the gradients of both sides and their norm may be anything from
            // 0 to above 1. Where the second difference is tiny, f is smooth across the
            // stencil and the norm must be 1 up to float noise.
            if (bend <= 1e-2) {
                ++smooth;
                min_smooth = std::min(min_smooth, norm);
                max_smooth = std::max(max_smooth, norm);
            }
        }
        std::sort(norms.begin(), norms.end());
        const double median = norms[norms.size() / 2];
        const auto near_one = std::count_if(norms.begin(), norms.end(),
                                            [](double n) { return std::abs(n - 1.0) <= 1e-3; });
        const double fraction = double(near_one) / double(norms.size());
        CAPTURE(median, fraction, smooth, min_smooth, max_smooth);
        CHECK(std::abs(median - 1.0) <= 1e-3);
        CHECK(fraction >= 0.9);
        CHECK(smooth >= 1500);
        CHECK(max_smooth <= 1.0 + 1e-3);
        CHECK(min_smooth >= 1.0 - 1e-3);
    }
}

} // namespace
