#include "render/scene_check.h"

#include "marcher/compile.h"
#include "marcher/eval.h"
#include "marcher/expr_eval.h"
#include "marcher/frame.h"
#include "marcher/node_transform.h"
#include "marcher/sdf_procedural.h"
#include "reference/blender/scene_export.h"
#include "reference/common/run_program.h"
#include "reference/embree/tracer.h"
#include "reference/povray/isosurface_writer.h"
#include "reference/povray/sdl_writer.h"
#include "render/certified_scene.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

namespace render {

const char* to_string(DistanceClass d) {
    switch (d) {
    case DistanceClass::Exact:
        return "exact";
    case DistanceClass::Bound:
        return "bound";
    default:
        return "estimate";
    }
}

const char* to_string(WarningCode c) {
    switch (c) {
    case WarningCode::CameraInside:
        return "camera-inside";
    case WarningCode::TinyFov:
        return "tiny-fov";
    case WarningCode::UpNearView:
        return "up-near-view";
    case WarningCode::NoSurfaces:
        return "no-surfaces";
    case WarningCode::OutOfView:
        return "out-of-view";
    case WarningCode::BeyondTMax:
        return "beyond-t-max";
    case WarningCode::SubPixel:
        return "sub-pixel";
    case WarningCode::EmptyIntersection:
        return "empty-intersection";
    case WarningCode::NoLights:
        return "no-lights";
    case WarningCode::BallCutsSurface:
        return "ball-cuts-surface";
    default:
        return "nothing-hit";
    }
}

namespace {

// Numbers in messages: 4 significant digits, no trailing zeros.
std::string num(double x, int digits = 4) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    return buf;
}

constexpr double kPi = 3.14159265358979323846;
double degrees(double rad) {
    return rad * 180.0 / kPi;
}

DistanceClass worse(DistanceClass a, DistanceClass b) {
    return int(a) > int(b) ? a : b;
}

// The leaf's distance class, as marcher/sdf.h and sdf_procedural.h document it.
LeafInfo leaf_info(const scene::Node& n, const std::vector<marcher::FunctionReport>& functions) {
    LeafInfo info{n.path, scene::shape_type_name(n.shape), DistanceClass::Exact, ""};
    if (const auto* p = std::get_if<scene::PerturbedSphere>(&n.shape)) {
        info.distance = DistanceClass::Bound;
        info.why = "d / L, L = 1 + |amplitude| frequency = " +
                   num(marcher::perturbed_sphere_lipschitz(p->amplitude, p->frequency));
    } else if (const auto* q = std::get_if<scene::PerlinSphere>(&n.shape)) {
        info.distance = DistanceClass::Bound;
        info.why = "d / L, L = 1 + |amplitude| frequency L_fbm = " +
                   num(marcher::perlin_sphere_lipschitz(q->amplitude, q->frequency, q->octaves));
    } else if (const auto* f = std::get_if<scene::FunctionSurface>(&n.shape)) {
        info.distance = DistanceClass::Bound;
        const auto r = std::find_if(functions.begin(), functions.end(),
                                    [&](const auto& fr) { return fr.path == n.path; });
        if (f->lipschitz || r == functions.end())
            info.why = "f / L, L = " + num(f->lipschitz.value_or(0.0f)) + " (declared)";
        else
            info.why = "f / L, L = " + num(r->lipschitz) + " (\"auto\": " + r->certificate + ")";
    } else if (std::holds_alternative<scene::Mandelbulb>(n.shape)) {
        info.distance = DistanceClass::Estimate;
        info.why = "the distance estimator 0.5 ln(r) r / dr, not a proven bound";
    }
    return info;
}

// Why a CSG node of more than one child is a bound (marcher/csg.h).
std::string csg_why(const scene::Csg& c) {
    if (c.smooth && c.k > 0.0f)
        return "smooth blend, k = " + num(c.k) + ": below the true distance";
    const char* op = c.op == scene::CsgOp::Union          ? "union"
                     : c.op == scene::CsgOp::Intersection ? "intersection"
                                                          : "difference";
    return std::string(c.smooth ? "k = 0, a hard " : "hard ") + op + ": exact " +
           (c.op == scene::CsgOp::Union ? "outside" : "inside") + " it only";
}

struct Walk {
    const scene::Scene& s;
    SurfaceInfo& out;
    std::vector<const scene::Node*>& leaves; // every leaf of the scene, in program order
    const std::vector<marcher::FunctionReport>& functions; // compile()'s Lipschitz bounds

    // Returns the node's class and fills `why` with what makes it one.
    DistanceClass node(const scene::Node& n, int material, std::string& why) {
        material = n.material.value_or(material);
        const auto* csg = std::get_if<scene::Csg>(&n.shape);
        if (!csg) {
            leaves.push_back(&n);
            LeafInfo info = leaf_info(n, functions);
            const std::string& name = s.materials[size_t(material)].name;
            if (std::find(out.materials.begin(), out.materials.end(), name) == out.materials.end())
                out.materials.push_back(name);
            const DistanceClass d = info.distance;
            if (d != DistanceClass::Exact) why = n.path + ": " + info.type + ": " + info.why;
            out.leaves.push_back(std::move(info));
            return d;
        }
        DistanceClass d = DistanceClass::Exact;
        std::string inner;
        for (const auto& child : csg->children) {
            std::string w;
            const DistanceClass c = node(child, material, w);
            if (int(c) > int(d) || (inner.empty() && !w.empty())) inner = w;
            d = worse(d, c);
        }
        if (csg->children.size() == 1) { // no combinator: the child's own distance
            why = inner;
            return d;
        }
        if (d == DistanceClass::Estimate) {
            why = inner;
            return d;
        }
        why = n.path + ": " + csg_why(*csg);
        return DistanceClass::Bound;
    }
};

std::string surface_name(const scene::Node& n) {
    return n.path + " (" + scene::shape_type_name(n.shape) + ")";
}

class Warnings {
public:
    Warnings(const scene::Scene& s, std::vector<SceneWarning>& out) : s_(s), out_(out) {}
    void add(WarningCode code, const std::string& place, const std::string& text) {
        out_.push_back({code, s_.source + ": " + place + ": " + text});
    }

private:
    const scene::Scene& s_;
    std::vector<SceneWarning>& out_;
};

// Intersections anywhere in the tree whose children's balls are disjoint: their distance is
// the largest of the children's (or above it, smooth), so no point comes within eps of both.
void empty_intersections(const scene::Node& n, const marcher::Xf& parent, float eps,
                         Warnings& warn) {
    const auto* csg = std::get_if<scene::Csg>(&n.shape);
    if (!csg) return;
    const marcher::Xf xf = marcher::compose(parent, n.transform);
    for (const auto& child : csg->children) empty_intersections(child, xf, eps, warn);
    if (csg->op != scene::CsgOp::Intersection) return;
    std::vector<std::optional<marcher::Ball>> balls;
    for (const auto& child : csg->children) balls.push_back(marcher::bounding_ball(child, xf));
    for (size_t i = 0; i < balls.size(); ++i)
        for (size_t j = i + 1; j < balls.size(); ++j) {
            if (!balls[i] || !balls[j]) continue;
            const double gap = glm::length(glm::dvec3(balls[i]->c - balls[j]->c));
            const double reach = double(balls[i]->r) + balls[j]->r + 2.0 * eps;
            if (gap <= reach + 1e-5 * (gap + reach)) continue;
            warn.add(WarningCode::EmptyIntersection, n.path,
                     "the " + scene::shape_type_name(n.shape) + " is empty: the bounds of " +
                         surface_name(csg->children[i]) + " and " + surface_name(csg->children[j]) +
                         " do not overlap, so nothing of it will appear");
            return;
        }
}

// A plane's world half-space m . p <= rhs (m unit), for a top-level plane leaf.
struct HalfSpace {
    glm::dvec3 m;
    double rhs;
};
std::optional<HalfSpace> top_level_plane(const scene::Node& n) {
    const auto* p = std::get_if<scene::Plane>(&n.shape);
    if (!p) return std::nullopt;
    const marcher::Xf xf = marcher::compose(marcher::Xf{}, n.transform);
    const glm::dvec3 m = glm::dvec3(xf.r * p->normal);
    return HalfSpace{m, double(xf.s) * p->offset + glm::dot(m, glm::dvec3(xf.t))};
}

// The view frustum in the camera's frame: x right, y up, z forward (along -w).
struct Frustum {
    glm::dvec3 o, u, v, fwd;
    double hw, hh; // tan of the half angles: the image plane at z = 1 spans [-hw, hw] x [-hh, hh]

    glm::dvec3 local(glm::dvec3 p) const {
        const glm::dvec3 d = p - o;
        return {glm::dot(d, u), glm::dot(d, v), glm::dot(d, fwd)};
    }
    glm::dvec3 local_dir(glm::dvec3 d) const {
        return {glm::dot(d, u), glm::dot(d, v), glm::dot(d, fwd)};
    }
    // The corner directions of the image, counter-clockwise seen from the camera.
    std::vector<glm::dvec3> corners() const {
        return {{hw, hh, 1.0}, {-hw, hh, 1.0}, {-hw, -hh, 1.0}, {hw, -hh, 1.0}};
    }
};

Frustum frustum_of(const marcher::Camera& cam) {
    Frustum f;
    f.o = glm::dvec3(cam.pose.origin);
    f.u = glm::dvec3(cam.pose.u), f.v = glm::dvec3(cam.pose.v), f.fwd = -glm::dvec3(cam.pose.w);
    f.hw = cam.half_width, f.hh = cam.pose.half_height;
    return f;
}

// Which side of the view a ball (camera frame, centre c, radius r) lies wholly beyond, or "".
std::string outside_side(const Frustum& f, glm::dvec3 c, double r) {
    if (c.z < -r) return "behind the camera";
    const double nx = std::sqrt(1.0 + f.hw * f.hw), ny = std::sqrt(1.0 + f.hh * f.hh);
    if ((c.x - f.hw * c.z) / nx > r) return "right of the view";
    if ((-c.x - f.hw * c.z) / nx > r) return "left of the view";
    if ((c.y - f.hh * c.z) / ny > r) return "above the view";
    if ((-c.y - f.hh * c.z) / ny > r) return "below the view";
    return "";
}

// The largest cosine between the unit vector a (camera frame) and a direction of the frustum:
// 1 inside it, else the largest on its four faces (each an arc between two corner rays).
double max_cos_in_frustum(const Frustum& f, glm::dvec3 a) {
    if (a.z > 0.0 && std::abs(a.x) <= f.hw * a.z && std::abs(a.y) <= f.hh * a.z) return 1.0;
    const std::vector<glm::dvec3> cs = f.corners();
    double best = -1.0;
    for (size_t i = 0; i < cs.size(); ++i) {
        const glm::dvec3 c1 = glm::normalize(cs[i]), c2 = glm::normalize(cs[(i + 1) % cs.size()]);
        best = std::max({best, glm::dot(a, c1), glm::dot(a, c2)});
        const glm::dvec3 n = glm::normalize(glm::cross(c1, c2));
        const glm::dvec3 ap = a - glm::dot(a, n) * n;
        const double len = glm::length(ap);
        if (len < 1e-12) continue;
        const glm::dvec3 p = ap / len; // the arc's point nearest a, if it lies on the arc
        if (glm::dot(glm::cross(c1, p), n) >= 0.0 && glm::dot(glm::cross(p, c2), n) >= 0.0)
            best = std::max(best, len);
    }
    return best;
}

struct Analysis {
    SceneReport report;
    std::unique_ptr<marcher::CompiledProgram> prog;
    std::vector<const scene::Node*> leaves; // program order
    marcher::CompileReport compiled;
};

Analysis analyse(const scene::Scene& s, const scene::ImageSettings& image,
                 const CheckOptions& opt) {
    Analysis a;
    SceneReport& r = a.report;
    r.source = s.source;
    r.image = image;
    try {
        a.prog = marcher::compile(s, opt.preset.compile, &a.compiled);
    } catch (const marcher::CompileError& e) {
        throw Unsupported(e.what());
    }
    const marcher::Program& prog = *a.prog;
    r.instructions = prog.count, r.stack_depth = prog.stack_depth, r.compiled = prog.options;

    for (const auto& n : s.surfaces) {
        SurfaceInfo info;
        info.path = n.path;
        info.type = scene::shape_type_name(n.shape);
        if (const auto* csg = std::get_if<scene::Csg>(&n.shape); csg && csg->smooth)
            info.k = csg->k;
        Walk walk{s, info, a.leaves, a.compiled.functions};
        info.distance = walk.node(n, -1, info.why);
        info.bounds = marcher::bounding_ball(n, marcher::Xf{});
        r.leaves += int(info.leaves.size());
        r.surfaces.push_back(std::move(info));
    }
    for (size_t i = 0; i < r.surfaces.size(); ++i) {
        const auto& b = r.surfaces[i].bounds;
        if (!b) {
            r.unbounded.push_back(int(i));
            continue;
        }
        const glm::vec3 lo = b->c - glm::vec3(b->r), hi = b->c + glm::vec3(b->r);
        r.box_lo = r.bounds ? glm::min(r.box_lo, lo) : lo;
        r.box_hi = r.bounds ? glm::max(r.box_hi, hi) : hi;
        r.bounds = r.bounds ? marcher::enclose(*r.bounds, *b) : *b;
    }

    // The probe: pixel centres of the image itself, spread evenly over it, then one aimed at
    // each bounded surface in front of the camera.
    const marcher::MarchParams& mp = opt.preset.march;
    const marcher::Camera cam = marcher::make_frame(prog, image).camera; // checks the size
    const auto shoot = [&](int px, int py) {
        ++r.probe_rays;
        const marcher::Hit h = marcher::march(prog, mp, cam.ray(px + 0.5f, py + 0.5f));
        if (!h.hit || h.leaf < 0) return;
        ++r.probe_hits;
        const int surface = prog.code[h.leaf].surface;
        if (surface >= 0 && size_t(surface) < r.surfaces.size())
            ++r.surfaces[size_t(surface)].probe_hits;
    };
    r.probe_columns = std::max(1, std::min(image.width, opt.probe_columns));
    r.probe_rows = std::max(1, std::min(image.height, opt.probe_rows));
    for (int j = 0; j < r.probe_rows; ++j)
        for (int i = 0; i < r.probe_columns; ++i)
            shoot(int((i + 0.5) * image.width / r.probe_columns),
                  int((j + 0.5) * image.height / r.probe_rows));
    const Frustum f = frustum_of(cam);
    for (const auto& sf : r.surfaces) {
        if (!sf.bounds) continue;
        const glm::dvec3 c = f.local(glm::dvec3(sf.bounds->c));
        if (!(c.z > 0.0) || glm::length(c) <= sf.bounds->r) continue;
        const double x = (c.x / c.z / f.hw + 1.0) * 0.5 * image.width;
        const double y = (1.0 - c.y / c.z / f.hh) * 0.5 * image.height;
        if (!(x >= 0.0 && x < image.width && y >= 0.0 && y < image.height)) continue;
        ++r.probe_aimed;
        shoot(int(x), int(y));
    }
    r.camera_distance = marcher::evaluate(prog, s.camera.lookfrom).d;
    return a;
}

// The leaf of the scene that instruction `instr` evaluates: leaves are emitted in tree order.
const scene::Node* leaf_at(const Analysis& a, int instr) {
    int ordinal = 0;
    for (int i = 0; i < instr; ++i)
        if (marcher::is_leaf(a.prog->code[i].op)) ++ordinal;
    return size_t(ordinal) < a.leaves.size() ? a.leaves[size_t(ordinal)] : nullptr;
}

constexpr float kRadiansLikeFov = 3.2f; // degrees: just above pi

void camera_warnings(const scene::Scene& s, const Analysis& a, float eps, Warnings& warn) {
    const scene::Camera& c = s.camera;
    // Radians typed for degrees: any field of view up to pi (180 degrees) reads as under
    // 3.2 degrees, a telephoto extreme that is rarely meant.
    if (c.vfov_deg < kRadiansLikeFov)
        warn.add(WarningCode::TinyFov, "camera.vfov",
                 "vfov is " + num(c.vfov_deg) +
                     " degrees, under 3.2: vfov is in degrees (if it was meant in radians, "
                     "that is " +
                     num(degrees(c.vfov_deg)) + " degrees)");
    const glm::dvec3 view = glm::normalize(glm::dvec3(c.lookat - c.lookfrom));
    const double off = degrees(
        std::asin(std::min(1.0, glm::length(glm::cross(view, glm::normalize(glm::dvec3(c.vup)))))));
    if (off < 1.0)
        warn.add(WarningCode::UpNearView, "camera.vup",
                 "vup is " + num(off) +
                     " degrees from the line of view: the image's roll hangs on that small "
                     "angle; give a vup across the view");

    const marcher::Sample at = marcher::evaluate(*a.prog, c.lookfrom);
    if (!(at.d < eps) || at.leaf < 0) return;
    const scene::Node* leaf = leaf_at(a, at.leaf);
    const int surface = a.prog->code[at.leaf].surface;
    std::string where = "surfaces[" + std::to_string(surface) + "]";
    if (surface >= 0 && size_t(surface) < s.surfaces.size())
        where = surface_name(s.surfaces[size_t(surface)]);
    if (leaf && surface >= 0 && leaf != &s.surfaces[size_t(surface)])
        where += " at " + surface_name(*leaf);
    const std::string what = at.d < 0.0f ? "the camera is inside " + where
                                         : "the camera is on " + where + " (distance " + num(at.d) +
                                               ", under eps " + num(eps) + ")";
    warn.add(WarningCode::CameraInside, "camera.lookfrom",
             what + ": the marcher hits at t = 0 on every ray, so its image is the shading of "
                    "that one point, with Z = 0 everywhere");
}

void surface_warnings(const scene::Scene& s, const Analysis& a, const CheckOptions& opt,
                      Warnings& warn) {
    const marcher::MarchParams& mp = opt.preset.march;
    const scene::ImageSettings& image = a.report.image;
    const Frustum f = frustum_of(marcher::make_camera(a.prog->camera, image.width, image.height));
    const double eps = mp.eps, t_max = mp.t_max;
    for (size_t i = 0; i < s.surfaces.size(); ++i) {
        const scene::Node& n = s.surfaces[i];
        const std::string type = scene::shape_type_name(n.shape);
        empty_intersections(n, marcher::Xf{}, mp.eps, warn);
        if (const auto& b = a.report.surfaces[i].bounds) {
            const glm::dvec3 c = f.local(glm::dvec3(b->c));
            const double dist = glm::length(c);
            // grown by eps (a hit needs d < eps) and by float rounding
            const double r = double(b->r) + eps + 1e-5 * (dist + b->r);
            const std::string side = outside_side(f, c, r);
            if (!side.empty()) {
                warn.add(WarningCode::OutOfView, n.path,
                         "the " + type + " lies wholly " + side + ": it will not appear");
                continue;
            }
            if (dist - r >= t_max) {
                warn.add(WarningCode::BeyondTMax, n.path,
                         "the " + type + " is at least " + num(dist - r) +
                             " from the camera, beyond the march's t_max (" + num(t_max) +
                             "): it will not appear (raise --t-max)");
                continue;
            }
            const double shown = double(b->r) + eps; // what a hit can reach
            if (dist <= shown) continue;
            const double alpha = std::asin(shown / dist);
            const double theta = std::acos(std::clamp(c.z / dist, -1.0, 1.0));
            if (theta + alpha >= 0.5 * kPi) continue;
            const double across =
                (std::tan(theta + alpha) - std::tan(theta - alpha)) * image.height / (2.0 * f.hh);
            if (across < 1.0)
                warn.add(WarningCode::SubPixel, n.path,
                         "the " + type + " is at most " + num(across, 2) + " pixels across at " +
                             std::to_string(image.width) + "x" + std::to_string(image.height) +
                             ": it may fall between the pixel centres");
            continue;
        }
        const auto h = top_level_plane(n);
        if (!h) continue; // an infinite cylinder or unbounded CSG: not tested
        const double gap = glm::dot(h->m, f.o) - h->rhs;
        if (gap < eps) continue; // the camera is in it: camera-inside says so
        const double toward = max_cos_in_frustum(f, f.local_dir(-h->m));
        if (toward <= 0.0)
            warn.add(WarningCode::OutOfView, n.path,
                     "no ray of the image heads toward the plane: it will not appear");
        else if ((gap - eps) / toward >= t_max)
            warn.add(WarningCode::BeyondTMax, n.path,
                     "the plane is at least " + num((gap - eps) / toward) +
                         " from the camera along every ray of the image, beyond the march's "
                         "t_max (" +
                         num(t_max) + "): it will not appear (raise --t-max)");
    }
}

bool has_diffuse_leaf(const scene::Scene& s, const scene::Node& n, int material,
                      std::string& which) {
    material = n.material.value_or(material);
    if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        for (const auto& child : csg->children)
            if (has_diffuse_leaf(s, child, material, which)) return true;
        return false;
    }
    const scene::Material& m = s.materials[size_t(material)];
    if (!std::holds_alternative<scene::DiffuseMaterial>(m.model)) return false;
    which = surface_name(n) + " has the diffuse material \"" + m.name + "\"";
    return true;
}

// Function surfaces whose f is <= 0 or NaN on their ball's sphere, at 2562 points of a
// Fibonacci lattice there (evenly spread), evaluated as the marcher does (expr_eval).
void ball_warnings(const Analysis& a, Warnings& warn) {
    const marcher::Program& prog = *a.prog;
    size_t leaf = 0;
    constexpr int kPoints = 2562;
    for (int i = 0; i < prog.count; ++i) {
        const marcher::Instr& in = prog.code[i];
        if (!marcher::is_leaf(in.op)) continue;
        const scene::Node* n = leaf < a.leaves.size() ? a.leaves[leaf] : nullptr;
        ++leaf;
        if (in.op != marcher::Op::Function || !n) continue;
        const float r = in.param.x;
        float worst = INFINITY;
        bool nan = false;
        glm::vec3 at(0.0f);
        for (int k = 0; k < kPoints && !nan; ++k) {
            const float z = 1.0f - 2.0f * (float(k) + 0.5f) / float(kPoints);
            const float phi = 2.39996323f * float(k); // the golden angle
            const float rho = std::sqrt(std::max(0.0f, 1.0f - z * z));
            const glm::vec3 q = r * glm::vec3(rho * std::cos(phi), rho * std::sin(phi), z);
            const float f =
                marcher::expr_eval(prog.expr, marcher::function_code(in), prog.noise, q);
            nan = std::isnan(f);
            if (nan || f < worst) worst = f, at = q;
        }
        if (!nan && worst > 0.0f) continue;
        warn.add(WarningCode::BallCutsSurface, n->path,
                 std::string(nan ? "f is NaN" : "f = " + num(worst)) + " at (" + num(at.x) + ", " +
                     num(at.y) + ", " + num(at.z) + ") on the sphere of radius " + num(r) +
                     " of its bound (local frame): the surface reaches past its ball, which "
                     "clips it there (`marchlab sdfcheck --scene` checks it more closely)");
    }
}

std::vector<SceneWarning> warnings_of(const scene::Scene& s, const Analysis& a,
                                      const CheckOptions& opt) {
    std::vector<SceneWarning> out;
    Warnings warn(s, out);
    camera_warnings(s, a, opt.preset.march.eps, warn);
    const bool inside = !out.empty() && out.back().code == WarningCode::CameraInside;
    if (s.surfaces.empty()) {
        warn.add(WarningCode::NoSurfaces, "surfaces",
                 "the scene has no surfaces: the image is the background alone");
        return out;
    }
    if (s.lights.empty()) {
        std::string which;
        for (const auto& n : s.surfaces)
            if (has_diffuse_leaf(s, n, -1, which)) break;
        if (!which.empty())
            warn.add(WarningCode::NoLights, "lights",
                     "there are no lights, and " + which +
                         ": diffuse surfaces show only their ambient term ka la, a flat "
                         "silhouette");
    }
    surface_warnings(s, a, opt, warn);
    ball_warnings(a, warn);
    if (!inside && a.report.probe_hits == 0)
        warn.add(WarningCode::NothingHit, "camera",
                 "none of the probe's " + std::to_string(a.report.probe_rays) +
                     " pixel-centre rays (" + std::to_string(a.report.probe_columns) + "x" +
                     std::to_string(a.report.probe_rows) + " spread over the image" +
                     (a.report.probe_aimed
                          ? ", " + std::to_string(a.report.probe_aimed) + " aimed at surfaces"
                          : std::string()) +
                     ") hits a surface: the image is probably the background alone");
    return out;
}

template <class Error, class Dry>
ReferenceSupport dry_run(Backend b, Dry dry) {
    ReferenceSupport r;
    r.backend = b;
    try {
        dry();
        r.renders = true;
    } catch (const Error& e) {
        r.refusal = e.what();
    }
    return r;
}

} // namespace

SceneReport check_scene(const scene::Scene& s, const scene::ImageSettings& image,
                        const CheckOptions& opt) {
    Analysis a = analyse(s, image, opt);
    a.report.warnings = warnings_of(s, a, opt);
    scene::Scene sized = s;
    sized.image = image;
    a.report.references = reference_support(sized);
    return std::move(a.report);
}

std::vector<SceneWarning> scene_warnings(const scene::Scene& s, const scene::ImageSettings& image,
                                         const CheckOptions& opt) {
    try {
        return warnings_of(s, analyse(s, image, opt), opt);
    } catch (const Unsupported&) {
        return {};
    }
}

std::vector<ReferenceSupport> reference_support(const scene::Scene& s) {
    std::vector<ReferenceSupport> out;
    out.push_back(dry_run<std::runtime_error>(Backend::Embree, [&] {
        const reference::EmbreeTracer tracer(s); // refuses in its constructor
    }));
    // std::runtime_error: the writer's Unsupported, and an "auto" bound not certified.
    out.push_back(dry_run<std::runtime_error>(Backend::Povray, [&] {
        reference::povray::SdlOptions o;
        o.trace_file.clear(); // the scene alone
        (void)reference::povray::to_sdl(with_certified_lipschitz(s), o);
    }));
    if (out.back().renders)
        for (size_t i = 0; i < s.surfaces.size(); ++i)
            if (reference::povray::needs_function(s.surfaces[i]))
                out.back().isosurfaces.push_back(int(i));
    out.back().installed = !reference::find_program("povray").empty();
    out.push_back(dry_run<reference::blender::Unsupported>(Backend::Blender, [&] {
        // The coarsest meshes: what is refused does not depend on them.
        reference::blender::ExportOptions o;
        o.tessellation = {.sphere_segments = 4,
                          .sphere_rings = 2,
                          .cylinder_segments = 3,
                          .band_length = 1e30,
                          .plane_cells = 1};
        (void)reference::blender::export_scene(s, o);
    }));
    out.back().installed = !reference::find_program("blender").empty();
    return out;
}

CheckOptions check_options(const Request& req) {
    CheckOptions opt;
    opt.preset = {req.compile, req.march};
    const bool marcher =
        req.backend == Backend::Cpu || req.backend == Backend::Cuda || req.backend == Backend::Auto;
    if (!marcher) opt.preset.march.t_max = float(std::min(req.max_distance, double(FLT_MAX)));
    return opt;
}

} // namespace render
