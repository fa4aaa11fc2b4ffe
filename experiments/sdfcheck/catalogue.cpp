#include "experiments/sdfcheck/catalogue.h"

#include "experiments/sdfcheck/format.h"
#include "experiments/sdfcheck/mesh_distance.h"
#include "experiments/sdfcheck/zero_set_distance.h"
#include "marcher/compile.h"
#include "marcher/csg.h"
#include "marcher/eval.h"
#include "marcher/sdf.h"
#include "marcher/sdf_procedural.h"
#include "reference/embree/solid.h"
#include "scenes/expression_parser.h"
#include "scenes/loader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace sdfcheck {
namespace {

using glm::dvec3;
using glm::vec3;
constexpr double kInf = std::numeric_limits<double>::infinity();

// --- Closed-form truths ---

double segment_distance_2d(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
}

// Capped cylinder (axis y, radius r, |y| <= h/2): in the meridian half-plane (rho, y) the
// surface is the polyline (0, H) - (r, H) - (r, -H) - (0, -H).
double capped_cylinder_truth(dvec3 p, double r, double height) {
    const double H = 0.5 * height, rho = std::hypot(p.x, p.z);
    const glm::dvec2 q(rho, p.y);
    const double d =
        std::min({segment_distance_2d(q, {0, H}, {r, H}), segment_distance_2d(q, {r, H}, {r, -H}),
                  segment_distance_2d(q, {r, -H}, {0, -H})});
    return rho <= r && std::abs(p.y) <= H ? -d : d;
}

constexpr const char* kEmbree =
    "Embree rtcPointQuery on make_solid's exact mesh, closest point in double";

// The CSG operands: a box and a sphere that cuts three of its faces and contains one corner,
// so every stratum of the boundary (faces, edges, arcs, corners, edge crossings) occurs.
const dvec3 kCsgBox(0.5, 0.35, 0.3);
const dvec3 kCsgCentre(0.45, 0.25, 0.1);
constexpr double kCsgRadius = 0.4;
constexpr float kSmoothK = 0.15f;

dvec3 csg_lo(double shell) {
    return glm::min(-kCsgBox, kCsgCentre - kCsgRadius) - shell;
}
dvec3 csg_hi(double shell) {
    return glm::max(kCsgBox, kCsgCentre + kCsgRadius) + shell;
}

float hard_csg(vec3 p, CsgOp op) {
    const float a = marcher::sdBox(p, vec3(kCsgBox));
    const float b = marcher::sdSphere(p - vec3(kCsgCentre), float(kCsgRadius));
    switch (op) {
    case CsgOp::Union:
        return marcher::opUnion(a, b);
    case CsgOp::Intersection:
        return marcher::opIntersection(a, b);
    default:
        return marcher::opDifference(a, b);
    }
}
float smooth_csg(vec3 p, CsgOp op) {
    const float a = marcher::sdBox(p, vec3(kCsgBox));
    const float b = marcher::sdSphere(p - vec3(kCsgCentre), float(kCsgRadius));
    switch (op) {
    case CsgOp::Union:
        return marcher::opSmoothUnion(a, b, kSmoothK);
    case CsgOp::Intersection:
        return marcher::opSmoothIntersection(a, b, kSmoothK);
    default:
        return marcher::opSmoothDifference(a, b, kSmoothK);
    }
}
const char* op_name(CsgOp op) {
    return op == CsgOp::Union ? "Union" : op == CsgOp::Intersection ? "Intersection" : "Difference";
}
std::string csg_parameters() {
    return "box b = " + fmt3(kCsgBox) + "; sphere c = " + fmt3(kCsgCentre) +
           fmt(", r = %g", kCsgRadius);
}

// The paper's triangular prism (2.2.3): q = |p - C|,
// d = max(q_z - H_y, max(q_x * 0.866 + p_y / 2, -p_y) - H_x / 2), i.e. Inigo Quilez's bound
// with world p mixed in. In Quilez's convention H_x = 2/3 of the altitude, H_y = length / 2.
float paper_tri_prism(vec3 p, vec3 centre, float height, float length, float cos30) {
    const vec3 q = glm::abs(p - centre);
    const float hx = 2.0f * height / 3.0f, hy = 0.5f * length;
    return glm::max(q.z - hy, glm::max(q.x * cos30 + p.y * 0.5f, -p.y) - hx * 0.5f);
}

Case mesh_case(std::string name, std::string params, const scene::Shape& shape,
               std::function<float(vec3)> sdf, double shell, dvec3 translate = dvec3(0.0)) {
    reference::SimilarityD xf;
    xf.translate = translate;
    const reference::Solid solid = reference::make_solid(shape, xf);
    auto mesh = std::make_shared<MeshDistance>(solid);
    dvec3 lo(kInf), hi(-kInf);
    for (const auto& v : solid.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    Case c;
    c.name = std::move(name), c.parameters = std::move(params), c.truth_method = kEmbree;
    c.sdf = std::move(sdf);
    c.truth = [mesh](dvec3 p) { return mesh->signed_distance(p); };
    c.lo = lo - shell, c.hi = hi + shell;
    c.truth_error = 1e-12;
    return c;
}

// One surface compiled as a scene of its own, without bounds or clipping: its leaf exactly as
// the marcher evaluates it, with the factor compile() gives it (returned in inv_lipschitz).
std::shared_ptr<const marcher::Program> compile_surface(const std::string& surface,
                                                        float& inv_lipschitz) {
    const std::string text =
        R"({"camera": {"lookfrom": [0, 0, 5], "lookat": [0, 0, 0], "vfov": 40}, "image": {"width": 8, "height": 8},
            "materials": {"m": {"type": "flat", "color": [1, 1, 1]}}, "surfaces": [)" +
        surface + "]}";
    std::shared_ptr<const marcher::Program> prog =
        marcher::compile(scene::parse_scene(text, "sdfcheck"), {.bounds = false, .clip = false});
    inv_lipschitz = prog->code[0].inv_lipschitz;
    return prog;
}

} // namespace

std::vector<Case> primitive_cases(const Options& o) {
    const double sh = o.shell;
    std::vector<Case> cases;
    {
        const float r = 0.5f;
        Case c;
        c.name = "sdSphere", c.parameters = fmt("r = %g", r);
        c.truth_method = "closed form: |p| - r";
        c.sdf = [r](vec3 p) { return marcher::sdSphere(p, r); };
        c.truth = [r](dvec3 p) { return glm::length(p) - double(r); };
        c.lo = dvec3(-r - sh), c.hi = dvec3(r + sh);
        cases.push_back(c);
    }
    {
        const vec3 b(0.5f, 0.35f, 0.25f);
        cases.push_back(mesh_case(
            "sdBox", "b = " + fmt3(b), scene::Box{b}, [b](vec3 p) { return marcher::sdBox(p, b); },
            sh));
    }
    {
        const float h = 0.9f, len = 0.8f;
        cases.push_back(mesh_case(
            "sdTriPrism", fmt("height = %g, length = %g", h, len), scene::TriangularPrism{h, len},
            [h, len](vec3 p) { return marcher::sdTriPrism(p, h, len); }, sh));
    }
    {
        const float r = 0.35f, h = 0.8f;
        Case c;
        c.name = "sdCappedCylinder", c.parameters = fmt("r = %g, height = %g", r, h);
        c.truth_method = "closed form: distance to the meridian polyline (3 segments)";
        c.sdf = [r, h](vec3 p) { return marcher::sdCappedCylinder(p, r, h); };
        c.truth = [r, h](dvec3 p) { return capped_cylinder_truth(p, r, h); };
        c.lo = -dvec3(r, 0.5 * h, r) - sh, c.hi = dvec3(r, 0.5 * h, r) + sh;
        cases.push_back(c);
    }
    {
        const float base = 0.9f, h = 0.7f;
        cases.push_back(mesh_case(
            "sdPyramid", fmt("base = %g, height = %g", base, h), scene::Pyramid{base, h},
            [base, h](vec3 p) { return marcher::sdPyramid(p, base, h); }, sh));
    }
    {
        const float r = 0.4f;
        Case c;
        c.name = "sdInfiniteCylinder", c.parameters = fmt("r = %g (sampled |y| <= 0.8)", r);
        c.truth_method = "closed form: hypot(x, z) - r";
        c.sdf = [r](vec3 p) { return marcher::sdInfiniteCylinder(p, r); };
        c.truth = [r](dvec3 p) { return std::hypot(p.x, p.z) - double(r); };
        c.lo = dvec3(-r - sh, -0.8, -r - sh), c.hi = dvec3(r + sh, 0.8, r + sh);
        cases.push_back(c);
    }
    {
        const vec3 n = glm::normalize(vec3(0.3f, 1.0f, -0.2f));
        const float off = 0.1f;
        Case c;
        c.name = "sdPlane", c.parameters = "n = " + fmt3(n) + fmt(", offset = %g", off);
        c.truth_method = "closed form: (n.p - offset) / |n| (sampled in [-0.8, 0.8]^3)";
        c.sdf = [n, off](vec3 p) { return marcher::sdPlane(p, n, off); };
        c.truth = [n, off](dvec3 p) {
            const dvec3 nd(n);
            return (glm::dot(p, nd) - double(off)) / glm::length(nd);
        };
        c.lo = dvec3(-0.8), c.hi = dvec3(0.8);
        cases.push_back(c);
    }
    {
        // udTriangle (sdf.h, used by sdPyramid): unsigned, so the truth is too.
        const vec3 a(-0.4f, -0.2f, 0.1f), b(0.5f, -0.1f, -0.2f), t(0.0f, 0.45f, 0.3f);
        reference::Solid tri;
        tri.vertices = {dvec3(a), dvec3(b), dvec3(t)};
        tri.triangles = {{0, 1, 2}};
        auto mesh = std::make_shared<MeshDistance>(tri);
        Case c;
        c.name = "udTriangle",
        c.parameters = "a = " + fmt3(a) + ", b = " + fmt3(b) + ", c = " + fmt3(t);
        c.truth_method = "Embree rtcPointQuery on the triangle, closest point in double";
        c.sdf = [a, b, t](vec3 p) { return marcher::udTriangle(p, a, b, t); };
        c.truth = [mesh](dvec3 p) { return (*mesh)(p); };
        c.lo = dvec3(glm::min(a, glm::min(b, t))) - sh;
        c.hi = dvec3(glm::max(a, glm::max(b, t))) + sh;
        cases.push_back(c);
    }
    return cases;
}

Case hard_csg_case(CsgOp op, const Options& o) {
    Case c;
    c.name = std::string("op") + op_name(op) + "(box, sphere)";
    c.parameters = csg_parameters();
    c.truth_method = "exact: critical points of the distance on the boundary strata";
    c.documented = Claim::Bound;
    c.sdf = [op](vec3 p) { return hard_csg(p, op); };
    c.truth = [op](dvec3 p) {
        return box_sphere_csg_distance(p, kCsgBox, kCsgCentre, kCsgRadius, op);
    };
    c.lo = csg_lo(o.shell), c.hi = csg_hi(o.shell);
    return c;
}

Case smooth_csg_case(CsgOp op, const Options& o) {
    Case c;
    c.name = std::string("opSmooth") + op_name(op) + "(box, sphere)";
    c.parameters = csg_parameters() + fmt(", k = %g", kSmoothK);
    c.truth_method = fmt("numeric distance to the function's zero set (ZeroSetDistance: grid "
                         "seeds h = %g, compass and nested golden-section searches over ray "
                         "directions, regula falsi on each ray); shell points taken about the "
                         "hard operation's surface",
                         kZeroSetH);
    c.documented = Claim::Bound;
    c.sdf = [op](vec3 p) { return smooth_csg(p, op); };
    c.lo = csg_lo(o.shell), c.hi = csg_hi(o.shell);
    auto zs = std::make_shared<ZeroSetDistance>([op](vec3 p) { return smooth_csg(p, op); }, c.lo,
                                                c.hi, kZeroSetH);
    c.truth = [zs](dvec3 p) { return (*zs)(p); };
    c.shell_distance = [op](dvec3 p) {
        return box_sphere_csg_distance(p, kCsgBox, kCsgCentre, kCsgRadius, op);
    };
    return c;
}

Case perturbed_sphere_case(const Options& o) {
    constexpr float r = 0.6f, c = 0.08f, f = 8.0f, phi = 0.3f;
    Case cs;
    cs.name = "perturbed sphere / L (compiled leaf)";
    cs.parameters = fmt("radius = %g, amplitude = %g", r, c) + fmt(", frequency = %g", f) +
                    fmt(", phase = %g", phi);
    cs.truth_method =
        fmt("numeric distance to the zero set of the raw displaced function (ZeroSetDistance, "
            "grid h = %g); shell points taken about the undisplaced sphere",
            kZeroSetH);
    cs.documented = Claim::Bound;
    const float inv_l = 1.0f / marcher::perturbed_sphere_lipschitz(c, f);
    cs.sdf = [=](vec3 p) {
        const float len = glm::length(p);
        return marcher::displaced_bound(len, r, c, marcher::sdPerturbedSphere(p, r, c, f, phi),
                                        inv_l);
    };
    const double reach = r + c + o.shell + 0.05;
    cs.lo = dvec3(-reach), cs.hi = dvec3(reach);
    auto zs = std::make_shared<ZeroSetDistance>(
        [=](vec3 p) { return marcher::sdPerturbedSphere(p, r, c, f, phi); }, cs.lo, cs.hi,
        kZeroSetH);
    cs.truth = [zs](dvec3 p) { return (*zs)(p); };
    cs.shell_distance = [=](dvec3 p) { return glm::length(p) - double(r); };
    return cs;
}

Case perlin_sphere_case(const Options& o) {
    // scenes/displacement.json's Perlin sphere scaled by 0.6 (to the other cases' size).
    constexpr float r = 0.6f, a = 0.09f, f = 5.0f;
    constexpr int octaves = 4;
    Case cs;
    cs.name = "Perlin sphere / L (compiled leaf)";
    cs.parameters = fmt("radius = %g, amplitude = %g", r, a) +
                    fmt(", frequency = %g, octaves = %d, noise seed 0", f, octaves);
    float inv_l = 0.0f;
    const auto prog = compile_surface(
        fmt(R"({"type": "perlin_sphere", "radius": %g, "amplitude": %g, "frequency": %g, )", r, a,
            f) +
            fmt(R"("octaves": %d, "material": "m"})", octaves),
        inv_l);
    cs.parameters += fmt(", 1/L = %.4g", inv_l);
    cs.truth_method =
        fmt("numeric distance to the zero set of the raw displaced function (ZeroSetDistance, "
            "grid h = %g); shell points taken about the undisplaced sphere",
            kZeroSetH);
    cs.documented = Claim::Bound;
    cs.sdf = [prog](vec3 p) { return marcher::evaluate(*prog, p).d; };
    const double reach = r + a * marcher::kPerlinBound + o.shell + 0.05;
    cs.lo = dvec3(-reach), cs.hi = dvec3(reach);
    auto zs = std::make_shared<ZeroSetDistance>(
        [prog](vec3 p) { return marcher::sdPerlinSphere(prog->noise, p, r, a, f, octaves); }, cs.lo,
        cs.hi, kZeroSetH);
    cs.truth = [zs](dvec3 p) { return (*zs)(p); };
    cs.shell_distance = [=](dvec3 p) { return glm::length(p) - double(r); };
    return cs;
}

Case mandelbulb_case(const Options& o) {
    // scenes/mandelbulb.json's bulb.
    constexpr float power = 8.0f, bailout = 2.0f;
    constexpr int iterations = 10;
    Case cs;
    cs.name = "Mandelbulb x step factor (compiled leaf)";
    float k = 0.0f;
    const auto prog = compile_surface(
        fmt(R"({"type": "mandelbulb", "power": %g, "iterations": %d, "bailout": %g, )", power,
            iterations, bailout) +
            R"("material": "m"})",
        k);
    cs.parameters = fmt("power = %g, iterations = %d, ", power, iterations) +
                    fmt("bailout = %g, step factor = %g", bailout, k);
    cs.truth_method =
        fmt("numeric distance to the zero set of the raw estimator (ZeroSetDistance, grid h = "
            "%g: parts of the zero set thinner than that may be missed, which over-states the "
            "truth); shell points taken about the estimator's own values",
            kZeroSetH);
    cs.documented = Claim::None;
    // Each query polishes its result over a rough zero set (~0.1 s): 1 in 50 points.
    cs.sample_share = 0.02;
    cs.sdf = [prog](vec3 p) { return marcher::evaluate(*prog, p).d; };
    auto raw = [](vec3 p) { return marcher::sdMandelbulb(p, power, iterations, bailout); };
    const double r_set = std::pow(2.0, 1.0 / (double(power) - 1.0));
    cs.lo = dvec3(-(r_set + o.shell + 0.05)), cs.hi = dvec3(r_set + o.shell + 0.05);
    // The seeds' grid need only cover the zero set, which lies in the ball of radius r_set.
    auto zs = std::make_shared<ZeroSetDistance>(raw, dvec3(-r_set), dvec3(r_set), kZeroSetH);
    cs.truth = [zs](dvec3 p) { return (*zs)(p); };
    cs.shell_distance = [raw](dvec3 p) { return double(raw(vec3(p))); };
    return cs;
}

scene::Scene readme_function_scene() {
    struct Example {
        const char* name;
        const char* sdf;
        float radius;
    };
    const Example examples[] = {
        {"torus", "length(length(x, z) - 1, y) - 0.25", 1.3f},
        {"rounded box",
         "length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
         "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0) - 0.1",
         0.8f},
        {"gyroid shell",
         "max(abs(sin(6*x)*cos(6*y) + sin(6*y)*cos(6*z) + sin(6*z)*cos(6*x))/12 - 0.02, "
         "length(x, y, z) - 1)",
         1.1f},
        {"capsule", "length(x, y - clamp(y, -0.5, 0.5), z) - 0.3", 0.9f},
    };
    scene::Scene s;
    s.source = "scenes/README.md";
    s.materials = {scene::Material{"m", scene::FlatMaterial{}}};
    for (const Example& e : examples) {
        scene::Node n;
        n.shape =
            scene::FunctionSurface{e.sdf, scene::parse_expression(e.sdf), std::nullopt, e.radius};
        n.material = 0;
        n.path = e.name;
        s.surfaces.push_back(n);
    }
    return s;
}

std::vector<FunctionCase> readme_function_cases() {
    return function_cases(readme_function_scene());
}

std::vector<Case> paper_cases(const Options& o) {
    const float h = 0.9f, len = 0.8f;
    std::vector<Case> cases;
    struct Variant {
        const char* name;
        vec3 centre;
        float cos30;
    };
    const Variant variants[] = {
        {"Quilez sdTriPrism bound (reference)", vec3(0.0f), 0.8660254f},
        {"paper prism formula, C = 0", vec3(0.0f), 0.866f},
        {"paper prism formula, C != 0", vec3(0.2f, 0.3f, -0.1f), 0.866f},
    };
    for (const auto& v : variants) {
        Case c = mesh_case(
            v.name,
            fmt("height = %g, length = %g, cos30 = %.7g", h, len, v.cos30) +
                ", C = " + fmt3(v.centre),
            scene::TriangularPrism{h, len},
            [v, h, len](vec3 p) { return paper_tri_prism(p, v.centre, h, len, v.cos30); }, o.shell,
            dvec3(v.centre));
        c.documented = Claim::None;
        cases.push_back(c);
    }
    return cases;
}

} // namespace sdfcheck
