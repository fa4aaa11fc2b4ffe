// experiments/sdfcheck: the checker detects what it should (exact, bound, violation) on
// functions with known answers, its truths agree with independent computations, and every
// function of marcher/ documented exact or bound never over-estimates the distance.
#include "experiments/sdfcheck/sdfcheck.h"

#include "experiments/sdfcheck/csg_distance.h"
#include "experiments/sdfcheck/mesh_distance.h"
#include "experiments/sdfcheck/report.h"
#include "experiments/sdfcheck/zero_set_distance.h"
#include "marcher/csg.h"
#include "marcher/sdf.h"
#include "reference/embree/solid.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using glm::dvec3;
using glm::vec3;

// The CSG operands of run_all.
const dvec3 kBox(0.5, 0.35, 0.3), kCentre(0.45, 0.25, 0.1);
constexpr double kRadius = 0.4;

sdfcheck::Options small_options(int samples) {
    sdfcheck::Options o;
    o.samples = samples;
    o.seed = 7;
    return o;
}

// Exact box distance in double (outside: length of the positive part; inside: max of q).
double box_distance(dvec3 p, dvec3 b) {
    const dvec3 q = glm::abs(p) - b;
    return glm::length(glm::max(q, dvec3(0.0))) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}

dvec3 random_point(std::mt19937& rng, dvec3 lo, dvec3 hi) {
    dvec3 p;
    for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<double>(lo[a], hi[a])(rng);
    return dvec3(vec3(p)); // a float point, as the checker uses
}

sdfcheck::Case sphere_case(std::function<float(vec3)> sdf, const std::string& name) {
    sdfcheck::Case c;
    c.name = name;
    c.documented = sdfcheck::Claim::Exact;
    c.sdf = std::move(sdf);
    c.truth = [](dvec3 p) { return glm::length(p) - 0.5; };
    c.lo = dvec3(-0.8), c.hi = dvec3(0.8);
    return c;
}

} // namespace

TEST_CASE("sdfcheck tells an exact SDF, a bound and an over-estimate apart", "[sdfcheck]") {
    const sdfcheck::Options o = small_options(500);

    const auto exact = sdfcheck::check(
        sphere_case([](vec3 p) { return marcher::sdSphere(p, 0.5f); }, "sdSphere"), o);
    CAPTURE(exact.max_err_rel, exact.max_over_rel);
    CHECK(exact.verdict == sdfcheck::Verdict::Exact);
    CHECK(exact.documented_ok);
    CHECK_FALSE(exact.failed);
    CHECK(exact.samples == 500);
    CHECK(exact.outside + exact.inside == 500);
    CHECK(exact.mean_ratio == Approx(1.0).epsilon(1e-6));

    // Half the distance: never above it, so a bound (and a mismatch with "exact").
    const auto half = sdfcheck::check(
        sphere_case([](vec3 p) { return 0.5f * marcher::sdSphere(p, 0.5f); }, "half"), o);
    CAPTURE(half.max_over_rel, half.mean_ratio);
    CHECK(half.verdict == sdfcheck::Verdict::Bound);
    CHECK_FALSE(half.documented_ok);
    CHECK_FALSE(half.failed);
    CHECK(half.mean_ratio == Approx(0.5).epsilon(1e-5));
    CHECK(half.ratio_p01 == Approx(0.5).epsilon(1e-5)); // every ratio is 0.5
    CHECK(half.ratio_max == Approx(0.5).epsilon(1e-5));
    CHECK(half.ratio_over_share == 0.0);

    // Twice the distance: sphere tracing would step through the surface.
    const auto twice = sdfcheck::check(
        sphere_case([](vec3 p) { return 2.0f * marcher::sdSphere(p, 0.5f); }, "twice"), o);
    CAPTURE(twice.max_over_abs, twice.max_over_rel, twice.worst_point.x, twice.worst_point.y,
            twice.worst_point.z);
    CHECK(twice.verdict == sdfcheck::Verdict::Violation);
    CHECK(twice.failed);
    CHECK(twice.max_over_abs == Approx(o.shell).epsilon(0.05)); // d at the shell's edge
    CHECK(twice.mean_ratio == Approx(2.0).epsilon(1e-5));
    CHECK(twice.ratio_median == Approx(2.0).epsilon(1e-5));
    CHECK(twice.ratio_over_share > 0.95); // all but the points within rel_floor's rounding

    // An undocumented reference row is reported but never fails.
    auto ref = sphere_case([](vec3 p) { return 2.0f * marcher::sdSphere(p, 0.5f); }, "ref");
    ref.documented = sdfcheck::Claim::None;
    const auto r = sdfcheck::check(ref, o);
    CHECK(r.verdict == sdfcheck::Verdict::Violation);
    CHECK_FALSE(r.failed);

    // A surface in the wrong place (radius 0.45 for 0.5) has sign errors.
    const auto shifted = sdfcheck::check(
        sphere_case([](vec3 p) { return marcher::sdSphere(p, 0.45f); }, "shifted"), o);
    CHECK(shifted.sign_errors > 0);
    CHECK(shifted.verdict == sdfcheck::Verdict::Violation);
}

TEST_CASE("sdfcheck's sampling is deterministic and stays in the shell", "[sdfcheck]") {
    sdfcheck::Options o = small_options(300);
    o.shell = 0.1;
    const auto c = sphere_case([](vec3 p) { return 2.0f * marcher::sdSphere(p, 0.5f); }, "s");
    const auto a = sdfcheck::check(c, o), b = sdfcheck::check(c, o);
    CHECK(a.outside == b.outside);
    CHECK(a.max_over_rel == b.max_over_rel);
    CHECK(a.mean_ratio == b.mean_ratio);
    CHECK(a.worst_point == b.worst_point);
    // Shell points are within 0.1 of the sphere: the worst one too, near the shell's edge.
    CHECK(std::abs(glm::length(a.worst_point) - 0.5) <= 0.1 + 1e-6);
    CHECK(a.max_over_abs == Approx(0.1).epsilon(0.05));
    o.seed = 8;
    CHECK(sdfcheck::check(c, o).worst_point != a.worst_point);
}

TEST_CASE("Embree's point query on a mesh equals brute force over its triangles", "[sdfcheck]") {
    reference::SimilarityD xf;
    xf.translate = dvec3(0.1, -0.2, 0.05);
    const sdfcheck::MeshDistance mesh(reference::make_solid(scene::Pyramid{0.9f, 0.7f}, xf));
    std::mt19937 rng(3);
    for (int i = 0; i < 2000; ++i) {
        const dvec3 p = random_point(rng, dvec3(-1.0), dvec3(1.0));
        CAPTURE(p.x, p.y, p.z);
        REQUIRE(mesh(p) == Approx(mesh.brute_force(p)).margin(1e-12));
    }
    // A point straight above the apex: the distance to the apex.
    CHECK(mesh(dvec3(0.1, -0.2 + 0.7 + 0.3, 0.05)) == Approx(0.3).margin(1e-12));
    CHECK(mesh.signed_distance(dvec3(0.1, -0.2 + 0.01, 0.05)) == Approx(-0.01).margin(1e-12));
}

TEST_CASE("The exact box-sphere CSG distance agrees with the cases that have closed forms",
          "[sdfcheck]") {
    using sdfcheck::CsgOp;
    std::mt19937 rng(5);
    int checked[3] = {0, 0, 0};
    for (int i = 0; i < 20000; ++i) {
        const dvec3 p = random_point(rng, dvec3(-0.9), dvec3(1.0));
        const double a = box_distance(p, kBox), b = glm::length(p - kCentre) - kRadius;
        CAPTURE(p.x, p.y, p.z, a, b);
        // Outside a union the distance is min(a, b); inside an intersection max(a, b); inside a
        // difference max(a, -b) (set identities; the other sides have no closed form).
        if (a > 0.0 && b > 0.0) {
            REQUIRE(sdfcheck::box_sphere_csg_distance(p, kBox, kCentre, kRadius, CsgOp::Union) ==
                    Approx(std::min(a, b)).margin(1e-12));
            ++checked[0];
        }
        if (a < 0.0 && b < 0.0) {
            REQUIRE(
                sdfcheck::box_sphere_csg_distance(p, kBox, kCentre, kRadius, CsgOp::Intersection) ==
                Approx(std::max(a, b)).margin(1e-12));
            ++checked[1];
        }
        if (a < 0.0 && b > 0.0) {
            REQUIRE(
                sdfcheck::box_sphere_csg_distance(p, kBox, kCentre, kRadius, CsgOp::Difference) ==
                Approx(std::max(a, -b)).margin(1e-12));
            ++checked[2];
        }
        // Everywhere: never farther than the hard SDFs claim from the surface they bound
        // (their zero sets are the same surface and they are 1-Lipschitz).
        const double u = sdfcheck::box_sphere_csg_distance(p, kBox, kCentre, kRadius, CsgOp::Union);
        REQUIRE(std::abs(u) >= std::abs(std::min(a, b)) - 1e-12);
        REQUIRE((u < 0.0) == (std::min(a, b) < 0.0));
    }
    CHECK(checked[0] > 1000);
    CHECK(checked[1] > 100);
    CHECK(checked[2] > 100);
}

TEST_CASE("The numeric zero-set distance matches the exact CSG distance", "[sdfcheck]") {
    using sdfcheck::CsgOp;
    const dvec3 lo = glm::min(-kBox, kCentre - kRadius) - 0.25;
    const dvec3 hi = glm::max(kBox, kCentre + kRadius) + 0.25;
    for (CsgOp op : {CsgOp::Union, CsgOp::Intersection, CsgOp::Difference}) {
        const sdfcheck::ZeroSetDistance zs(
            [op](vec3 p) {
                const float a = marcher::sdBox(p, vec3(kBox));
                const float b = marcher::sdSphere(p - vec3(kCentre), float(kRadius));
                return op == CsgOp::Union          ? marcher::opUnion(a, b)
                       : op == CsgOp::Intersection ? marcher::opIntersection(a, b)
                                                   : marcher::opDifference(a, b);
            },
            lo, hi, 0.01);
        REQUIRE(zs.seed_count() > 1000);
        std::mt19937 rng(9 + int(op));
        for (int n = 0; n < 150;) {
            const dvec3 p = random_point(rng, lo, hi);
            const double exact = sdfcheck::box_sphere_csg_distance(p, kBox, kCentre, kRadius, op);
            if (std::abs(exact) > 0.25) continue;
            ++n;
            const double numeric = zs(p);
            CAPTURE(int(op), p.x, p.y, p.z, exact, numeric);
            // Float evaluation puts the zero set within ~1e-7 of the exact surface.
            REQUIRE(std::abs(numeric - exact) <= 1e-6);
        }
    }
}

TEST_CASE("Every marcher SDF documented exact or bound never over-estimates the distance",
          "[sdfcheck]") {
    const sdfcheck::Options o = small_options(1000);
    const std::vector<sdfcheck::Result> results = sdfcheck::run_all(o);
    REQUIRE(results.size() >= 14);
    int primitives = 0, operators = 0;
    for (const auto& r : results) {
        CAPTURE(r.name, r.parameters, sdfcheck::to_string(r.documented),
                sdfcheck::to_string(r.verdict), r.max_over_abs, r.max_over_rel, r.max_err_rel,
                r.sign_errors, r.worst_point.x, r.worst_point.y, r.worst_point.z, r.truth_error);
        CHECK(r.samples == (r.name.rfind("Mandelbulb", 0) == 0 ? o.samples / 50 : o.samples));
        if (r.documented == sdfcheck::Claim::None) continue;
        REQUIRE(r.max_over_rel <= 1e-5);
        REQUIRE(r.sign_errors == 0);
        REQUIRE_FALSE(r.failed);
        CHECK(r.documented_ok);
        if (r.name.rfind("sd", 0) == 0 || r.name.rfind("ud", 0) == 0) {
            CHECK(r.verdict == sdfcheck::Verdict::Exact);
            ++primitives;
        } else {
            // min/max CSG is exact on one side only, and the displaced spheres are divided by
            // their Lipschitz bounds, so these must come out bounds; the numeric truth of the
            // smooth and displaced rows is accurate far below the tolerance.
            CHECK(r.verdict == sdfcheck::Verdict::Bound);
            CHECK(r.truth_error <= 1e-6);
            ++operators;
        }
    }
    CHECK(primitives == 8);
    CHECK(operators == 8); // 3 hard and 3 smooth CSG operators, the two displaced spheres

    // The paper's prism formula with its centre off the origin mixes world and local
    // coordinates: a gross violation; Quilez's bound it came from is a bound.
    auto row = [&](const std::string& name) {
        const auto it = std::find_if(results.begin(), results.end(),
                                     [&](const sdfcheck::Result& r) { return r.name == name; });
        REQUIRE(it != results.end());
        return *it;
    };
    CHECK(row("paper prism formula, C != 0").verdict == sdfcheck::Verdict::Violation);
    CHECK(row("paper prism formula, C != 0").max_over_rel > 0.1);
    CHECK(row("Quilez sdTriPrism bound (reference)").verdict == sdfcheck::Verdict::Bound);

    // The Perlin sphere divided by its Lipschitz bound is a bound, and a loose one (L counts
    // every octave's worst gradient at once).
    const auto perlin = row("Perlin sphere / L (compiled leaf)");
    CHECK(perlin.verdict == sdfcheck::Verdict::Bound);
    CHECK(perlin.ratio_max <= 1.0);
    CHECK(perlin.ratio_median < 0.5);
    // The Mandelbulb is reported, with the compiled step factor, never judged: an estimate,
    // below its true distance at most points and above it at some (its zero set is rough at
    // the scale of the seed grid, so the share above is only indicative at 20 points).
    const auto bulb = row("Mandelbulb x step factor (compiled leaf)");
    CHECK(bulb.documented == sdfcheck::Claim::None);
    CHECK_FALSE(bulb.failed);
    CHECK(bulb.parameters.find("step factor = 0.") != std::string::npos);
    CHECK(bulb.ratio_median > 0.0);
    CHECK(bulb.ratio_median < 1.0);
}

TEST_CASE("sdfcheck's report lists every function with its verdict and provenance", "[sdfcheck]") {
    sdfcheck::Options o = small_options(100);
    o.truth_self_check = false;
    sdfcheck::Case c = sphere_case([](vec3 p) { return marcher::sdSphere(p, 0.5f); }, "sdSphere");
    const std::vector<sdfcheck::Result> results = {sdfcheck::check(c, o)};
    sdfcheck::Provenance prov;
    prov.command = "marchlab sdfcheck --samples 100";
    prov.build = R"({"commit":"abc"})";
    prov.host = "testhost";
    prov.options = o;
    const std::string md = sdfcheck::to_markdown(results, prov);
    CHECK(md.find("`sdSphere`") != std::string::npos);
    CHECK(md.find("| exact | exact | yes |") != std::string::npos);
    CHECK(md.find("marchlab sdfcheck --samples 100") != std::string::npos);
    CHECK(md.find("abc") != std::string::npos);
    CHECK(md.find("testhost") != std::string::npos);
    CHECK(md.find("samples = 100") != std::string::npos);
}
