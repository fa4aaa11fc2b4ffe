#include "reference/povray/isosurface_writer.h"

#include "reference/common/similarity.h"
#include "reference/povray/expression_writer.h"
#include "reference/povray/material_writer.h"
#include "reference/povray/sdl_format.h"
#include "reference/povray/unsupported.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace reference::povray {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Axis-aligned box; infinite sides for unbounded solids; lo > hi on an axis: empty.
struct Aabb {
    glm::dvec3 lo{-kInf}, hi{kInf};

    static Aabb cube(glm::dvec3 c, double r) { return {c - r, c + r}; }
    Aabb grown(double d) const { return {lo - d, hi + d}; }
    Aabb join(const Aabb& o) const { return {glm::min(lo, o.lo), glm::max(hi, o.hi)}; }
    Aabb meet(const Aabb& o) const { return {glm::max(lo, o.lo), glm::min(hi, o.hi)}; }
    bool bounded() const {
        for (int i = 0; i < 3; ++i)
            if (std::isinf(lo[i]) || std::isinf(hi[i])) return false;
        return true;
    }
    // The box of the image of this box under p -> t + s R p (interval arithmetic, 0 inf = 0).
    Aabb mapped(const scene::Transform& t) const {
        const glm::dmat3 r = rotation_deg(glm::dvec3(t.rotate_deg)) * double(t.scale);
        Aabb out{glm::dvec3(t.translate), glm::dvec3(t.translate)};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const double m = r[j][i]; // row i, column j
                if (m == 0.0) continue;
                out.lo[i] += std::min(m * lo[j], m * hi[j]);
                out.hi[i] += std::max(m * lo[j], m * hi[j]);
            }
        return out;
    }
};

// The box of {f <= c} for the node's function f in its parent's frame (c >= 0). Exact leaves
// grow by c; a smooth union lies within k/4 of the hard one (smin >= min - k/4), and a smooth
// intersection or difference inside the hard one (smax >= max).
Aabb bounds(const scene::Node& n, double c) {
    const double cl = c / double(n.transform.scale); // f = s f_local: the local level is c / s
    Aabb b;
    if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        const double k = csg->smooth ? double(csg->k) : 0.0;
        const size_t m = csg->children.size();
        for (size_t i = 0; i < m; ++i) {
            if (csg->op == scene::CsgOp::Union) {
                // Left fold: child i sits under m - max(i, 1) smooth mins.
                const Aabb ci =
                    bounds(csg->children[i], cl + double(m - std::max<size_t>(i, 1)) * k / 4);
                b = i == 0 ? ci : b.join(ci);
            } else if (csg->op == scene::CsgOp::Intersection) {
                b = b.meet(bounds(csg->children[i], cl));
            } else if (i == 0) {
                b = bounds(csg->children[0], cl);
            }
        }
    } else if (const auto* p = std::get_if<scene::Sphere>(&n.shape)) {
        b = Aabb::cube({0, 0, 0}, double(p->radius) + cl);
    } else if (const auto* p = std::get_if<scene::PerturbedSphere>(&n.shape)) {
        b = Aabb::cube({0, 0, 0}, double(p->radius) + std::abs(double(p->amplitude)) + cl);
    } else if (const auto* p = std::get_if<scene::Box>(&n.shape)) {
        b = {-glm::dvec3(p->half_extents) - cl, glm::dvec3(p->half_extents) + cl};
    } else if (const auto* p = std::get_if<scene::CappedCylinder>(&n.shape)) {
        const glm::dvec3 h(p->radius, 0.5 * double(p->height), p->radius);
        b = {-h - cl, h + cl};
    } else if (const auto* p = std::get_if<scene::InfiniteCylinder>(&n.shape)) {
        const double r = double(p->radius) + cl;
        b = {{-r, -kInf, -r}, {r, kInf, r}};
    } else if (const auto* p = std::get_if<scene::TriangularPrism>(&n.shape)) {
        const double h = p->height, l = 0.5 * double(p->length);
        b = {glm::dvec3(-h / std::sqrt(3.0), -h / 3, -l) - cl,
             glm::dvec3(h / std::sqrt(3.0), 2 * h / 3, l) + cl};
    } else if (const auto* p = std::get_if<scene::Pyramid>(&n.shape)) {
        const double hb = 0.5 * double(p->base);
        b = {glm::dvec3(-hb, 0, -hb) - cl, glm::dvec3(hb, p->height, hb) + cl};
    } else if (const auto* p = std::get_if<scene::Plane>(&n.shape)) {
        // Bounded along an axis only when the normal is that axis.
        for (int i = 0; i < 3; ++i)
            if (std::abs(double(p->normal[i])) == 1.0) {
                const double edge = (double(p->offset) + cl) * double(p->normal[i]);
                (p->normal[i] > 0 ? b.hi[i] : b.lo[i]) = edge;
            }
    } else if (const auto* p = std::get_if<scene::FunctionSurface>(&n.shape)) {
        // Outside the ball the value is >= |p| - R (function_leaf), so {f <= c} lies within R + c.
        b = Aabb::cube({0, 0, 0}, double(p->bound_radius) + cl);
    } // Perlin sphere, Mandelbulb: refused before their bounds are wanted.
    return b.mapped(n.transform);
}

// Helpers shared by the leaf functions, declared once before the first isosurface. Each is
// the closed form of scenes/scene_desc.h's shape, written as the marcher's exact SDF.
const char* const kHelpers = R"(// Helpers of the isosurface functions (sdl_writer.h).
#declare ML_Len2 = function(a, b) { sqrt(a * a + b * b) }
#declare ML_Len3 = function(a, b, c) { sqrt(a * a + b * b + c * c) }
// a where a <= 0, else outside: an exact SDF's inside and outside branches.
#declare ML_InsideOr = function(a, outside) { select(a, a, a, outside) }
// The paper's polynomial smooth min and its mirror, -smin(-a, -b, k).
#declare ML_SMin = function(a, b, k) { min(a, b) - pow(max(k - abs(a - b), 0), 2) / (4 * k) }
#declare ML_SMax = function(a, b, k) { max(a, b) + pow(max(k - abs(a - b), 0), 2) / (4 * k) }
// Box from q = |p| - half extents; a 2D SDF (a) extruded over |z| - half length (b).
#declare ML_Box = function(qx, qy, qz) { ML_Len3(max(qx, 0), max(qy, 0), max(qz, 0)) + min(max(qx, qy, qz), 0) }
#declare ML_Extrude = function(a, b) { min(max(a, b), 0) + ML_Len2(max(a, 0), max(b, 0)) }
// Distance from (px, py) to the segment from the origin to (ex, ey).
#declare ML_Seg2H = function(px, py, ex, ey, h) { ML_Len2(px - h * ex, py - h * ey) }
#declare ML_Seg2 = function(px, py, ex, ey) { ML_Seg2H(px, py, ex, ey, min(max((px * ex + py * ey) / (ex * ex + ey * ey), 0), 1)) }
// Equilateral triangle of inradius r, centroid at the origin, apex +y, at (|x|, y).
#declare ML_Tri = function(px, py, r) { ML_InsideOr(max(-py - r, 0.8660254037844386 * px + 0.5 * py - r), min(ML_Seg2(px, py + r, 1.7320508075688772 * r, 0), ML_Seg2(px - 1.7320508075688772 * r, py + r, -1.7320508075688772 * r, 3 * r))) }
// Pyramid folded to px >= pz >= 0: the +x side face (unit normal (nx, ny, 0), slant height
// L, in-plane coordinates (pz, fv), distance side from its plane) and the base.
#declare ML_PyrFace = function(fu, fv, hb, L) { select(max(-fv, (fu - hb) * L + fv * hb), 0, 0, min(ML_Seg2(fu, fv, hb, 0), ML_Seg2(fu - hb, fv, -hb, L))) }
#declare ML_PyrSV = function(px, py, pz, hb, L, side, fv) { ML_InsideOr(max(side, -py), min(ML_Len2(side, ML_PyrFace(pz, fv, hb, L)), ML_Len3(max(px - hb, 0), py, max(pz - hb, 0)))) }
#declare ML_Pyr = function(px, py, pz, hb, L, nx, ny) { ML_PyrSV(px, py, pz, hb, L, (px - hb) * nx + py * ny, py * nx - (px - hb) * ny) }
// A displaced sphere's bound: far = |p| - (r + reach) where far > reach, near = d / L where
// far <= 0, clamped between the two in between (continuous and 1-Lipschitz).
#declare ML_Displaced = function(far, reach, near) { select(reach - far, far, select(far, near, near, min(max(far, near), 2 * reach - far))) }
)";

// Appends c var (var "" for a constant) to the sum `out`: "x", "-x", "0.5 * x", " - 2", ...
void term(std::string& out, double c, const char* var) {
    if (c == 0.0) return;
    const std::string mag = !*var                ? num(std::abs(c))
                            : std::abs(c) == 1.0 ? std::string(var)
                                                 : num(std::abs(c)) + " * " + var;
    if (out.empty())
        out = (c < 0 ? "-" : "") + mag;
    else
        out += (c < 0 ? " - " : " + ") + mag;
}
std::string or_zero(const std::string& sum) {
    return sum.empty() ? "0" : sum;
}

// The call of a node's local function F from its parent's frame:
// s F(R^T (p - t) / s), each coordinate written as an affine form of x, y, z.
std::string call(const std::string& f, const scene::Transform& t) {
    const double s = t.scale;
    const glm::dmat3 m = glm::transpose(rotation_deg(glm::dvec3(t.rotate_deg))) / s; // to local
    const glm::dvec3 d = -(m * glm::dvec3(t.translate));
    std::string args;
    for (int i = 0; i < 3; ++i) {
        std::string a;
        term(a, m[0][i], "x"), term(a, m[1][i], "y"), term(a, m[2][i], "z");
        term(a, d[i], "");
        args += (i ? ", " : "") + or_zero(a);
    }
    return (s == 1.0 ? "" : num(s) + " * ") + f + "(" + args + ")";
}

// Writes one top-level surface as declared functions, one per node in its own frame, children
// before parents, and returns the world-frame function's body.
class FunctionWriter {
public:
    FunctionWriter(const scene::Scene& s, std::ostream& out, size_t surface)
        : s_(s), out_(out), surface_(std::to_string(surface)), prefix_("ML_F" + surface_ + "_") {}

    std::string surface(const scene::Node& n) { return call(node(n, -1), n.transform); }

    // The one material of the leaves (an isosurface has one texture).
    int material() const { return material_; }

private:
    std::string node(const scene::Node& n, int inherited) {
        const int material = n.material ? *n.material : inherited;
        std::string body;
        if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
            std::vector<std::string> c;
            for (const auto& child : csg->children)
                c.push_back(call(node(child, material), child.transform));
            body = fold(*csg, c);
        } else {
            const auto* f = std::get_if<scene::FunctionSurface>(&n.shape);
            body = f ? function_leaf(n, *f) : leaf(n);
            use_material(n, material);
        }
        const std::string name = prefix_ + std::to_string(count_++);
        out_ << "#declare " << name << " = function(x, y, z) { " << body << " } // " << n.path
             << "\n";
        return name;
    }

    // Left fold, as the marcher's program evaluates an n-ary node.
    static std::string fold(const scene::Csg& csg, const std::vector<std::string>& c) {
        if (c.size() == 1) return c[0];
        std::string acc;
        if (!(csg.smooth && csg.k > 0.0f)) { // min / max take any number of arguments
            acc = csg.op == scene::CsgOp::Union ? "min(" : "max(";
            for (size_t i = 0; i < c.size(); ++i)
                acc +=
                    (i ? ", " : "") + (i && csg.op == scene::CsgOp::Difference ? "-" + c[i] : c[i]);
            return acc + ")";
        }
        const std::string k = num(double(csg.k));
        acc = c[0];
        for (size_t i = 1; i < c.size(); ++i)
            acc = csg.op == scene::CsgOp::Union ? "ML_SMin(" + acc + ", " + c[i] + ", " + k + ")"
                  : csg.op == scene::CsgOp::Intersection
                      ? "ML_SMax(" + acc + ", " + c[i] + ", " + k + ")"
                      : "ML_SMax(" + acc + ", -" + c[i] + ", " + k + ")";
        return acc;
    }

    // A function surface as the marcher evaluates it (marcher/eval.h, Op::Function), with
    // R = bound_radius, len = |p| and far = len - R: far beyond 0.1 R; max(far, f(q) / L
    // (1 - far / 0.1 R)), q = R p / len the ball's nearest point, for 0 < far <= 0.1 R (f(q)
    // faded out across the shell, so the value is continuous); f(p) / L inside the ball.
    // Declares the expression as ML_E<surface>_<k> and the three regimes as ML_B<surface>_<k>(x,
    // y, z, len), whose selects are evaluated lazily (f is not evaluated far from the ball, nor
    // R / len at len = 0), and returns the leaf's body, ML_B<surface>_<k>(x, y, z, |p|).
    std::string function_leaf(const scene::Node& n, const scene::FunctionSurface& f) {
        if (!f.lipschitz)
            throw Unsupported(n.path +
                              ": \"lipschitz\": \"auto\" must be resolved to the certified "
                              "bound before export (the POV-Ray isosurface is f / L and "
                              "needs the number L)");
        const std::string k = surface_ + "_" + std::to_string(count_); // the leaf's ML_F's
        const std::string e = "ML_E" + k, b = "ML_B" + k;
        std::string sdf = f.sdf; // as a line comment
        std::replace_if(
            sdf.begin(), sdf.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
        out_ << "#declare " << e << " = function(x, y, z) { "
             << expression_body(f.expression, n.path) << " } // " << n.path << ": " << sdf << "\n";
        const std::string r = num(double(f.bound_radius)), far = "(len - " + r + ")";
        const std::string inv_l = " / " + num(double(*f.lipschitz));
        const std::string q = " * (" + r + " / len)";
        out_ << "#declare " << b << " = function(x, y, z, len) { select("
             << num(double(0.1f * f.bound_radius)) << " - " << far << ", " << far << ", select("
             << r << " - len, max(" << far << ", " << e << "(x" << q << ", y" << q << ", z" << q
             << ")" << inv_l << " * (1 - " << far << " * " << num(double(10.0f / f.bound_radius))
             << ")), " << e << "(x, y, z)" << inv_l << ")) }\n";
        return b + "(x, y, z, ML_Len3(x, y, z))";
    }

    void use_material(const scene::Node& n, int material) {
        require_texture(s_, n, material);
        if (material_ < 0)
            material_ = material, first_leaf_ = n.path;
        else if (material != material_)
            throw Unsupported(n.path + ": material \"" + s_.materials[size_t(material)].name +
                              "\" differs from \"" + s_.materials.at(size_t(material_)).name +
                              "\" of " + first_leaf_ + ", but an isosurface has one texture");
    }

    static std::string leaf(const scene::Node& n) {
        const scene::Shape& sh = n.shape;
        if (const auto* p = std::get_if<scene::Sphere>(&sh))
            return "ML_Len3(x, y, z) - " + num(p->radius);
        if (const auto* p = std::get_if<scene::Box>(&sh))
            return "ML_Box(abs(x) - " + num(p->half_extents.x) + ", abs(y) - " +
                   num(p->half_extents.y) + ", abs(z) - " + num(p->half_extents.z) + ")";
        if (const auto* p = std::get_if<scene::CappedCylinder>(&sh))
            return "ML_Extrude(ML_Len2(x, z) - " + num(p->radius) + ", abs(y) - " +
                   num(0.5 * double(p->height)) + ")";
        if (const auto* p = std::get_if<scene::InfiniteCylinder>(&sh))
            return "ML_Len2(x, z) - " + num(p->radius);
        if (const auto* p = std::get_if<scene::Plane>(&sh)) {
            std::string e;
            term(e, p->normal.x, "x"), term(e, p->normal.y, "y"), term(e, p->normal.z, "z");
            term(e, -double(p->offset), "");
            return or_zero(e);
        }
        if (const auto* p = std::get_if<scene::TriangularPrism>(&sh))
            return "ML_Extrude(ML_Tri(abs(x), y, " + num(double(p->height) / 3.0) + "), abs(z) - " +
                   num(0.5 * double(p->length)) + ")";
        if (const auto* p = std::get_if<scene::Pyramid>(&sh)) {
            const double hb = 0.5 * double(p->base), H = p->height, L = std::hypot(H, hb);
            return "ML_Pyr(max(abs(x), abs(z)), y, min(abs(x), abs(z)), " + num(hb) + ", " +
                   num(L) + ", " + num(H / L) + ", " + num(hb / L) + ")";
        }
        if (const auto* p = std::get_if<scene::PerturbedSphere>(&sh)) {
            // The value the marcher uses: d / L near the shell, the distance to the bounding
            // sphere far from it (marcher/sdf_procedural.h's displaced_bound), so that blends
            // with it agree; both are 1-Lipschitz with the same zero set.
            const auto sine = [&](const char* v) {
                std::string a;
                term(a, p->phase, ""), term(a, p->frequency, v);
                return "sin(" + or_zero(a) + ")";
            };
            const double reach = std::abs(double(p->amplitude));
            const double lipschitz = 1.0 + reach * double(p->frequency);
            return "ML_Displaced(ML_Len3(x, y, z) - " + num(double(p->radius) + reach) + ", " +
                   num(reach) + ", (ML_Len3(x, y, z) - " + num(p->radius) + " + " +
                   num(p->amplitude) + " * " + sine("x") + " * " + sine("y") + " * " + sine("z") +
                   ") / " + num(lipschitz) + ")";
        }
        throw Unsupported(n.path + ": " + scene::shape_type_name(sh) +
                          " has no POV-Ray isosurface function (only exact objects, smooth CSG, "
                          "the perturbed sphere and function surfaces are written)");
    }

    const scene::Scene& s_;
    std::ostream& out_;
    std::string surface_; // the surface's index, as written in the names
    std::string prefix_;
    int count_ = 0;
    int material_ = -1;
    std::string first_leaf_;
};

} // namespace

bool needs_function(const scene::Node& n) {
    if (std::holds_alternative<scene::PerturbedSphere>(n.shape) ||
        std::holds_alternative<scene::FunctionSurface>(n.shape))
        return true;
    const auto* csg = std::get_if<scene::Csg>(&n.shape);
    if (!csg) return false;
    if (csg->smooth && csg->k > 0.0f) return true;
    for (const auto& c : csg->children)
        if (needs_function(c)) return true;
    return false;
}

IsosurfaceWriter::Limits IsosurfaceWriter::limits_of(const scene::Scene& s) {
    Aabb all{glm::dvec3(kInf), glm::dvec3(-kInf)};
    bool any = false;
    for (const auto& n : s.surfaces)
        if (const Aabb b = bounds(n, 0.0); b.bounded()) all = all.join(b), any = true;
    const glm::dvec3 eye(s.camera.lookfrom);
    double extent = 1.0, reach = 0.0;
    if (any) {
        extent = std::max(glm::length(all.hi - all.lo), 1e-30);
        for (int i = 0; i < 8; ++i)
            reach = std::max(reach, glm::length(glm::dvec3(i & 1 ? all.hi.x : all.lo.x,
                                                           i & 2 ? all.hi.y : all.lo.y,
                                                           i & 4 ? all.hi.z : all.lo.z) -
                                                eye));
    }
    const Aabb far = Aabb::cube(eye, std::max(1000.0, 10.0 * reach));
    return {1e-7 * extent, 1e-3 * extent, far.lo, far.hi};
}

void IsosurfaceWriter::surface(size_t i) {
    if (!limits_) out_ << kHelpers << expression_helpers(), limits_ = limits_of(s_);
    const Limits& l = *limits_;
    const scene::Node& n = s_.surfaces[i];
    FunctionWriter f(s_, out_, i);
    const std::string body = f.surface(n);
    Aabb box = bounds(n, 0.0).grown(l.margin).meet({l.far_lo, l.far_hi});
    box.hi = glm::max(box.hi, box.lo); // an empty solid: a flat container, no hits
    out_ << "#declare " << surface_name(i) << " =\n  isosurface {\n    function { " << body
         << " }\n    contained_by { box { " << vec(box.lo) << ", " << vec(box.hi)
         << " } }\n    threshold 0\n    accuracy " << num(l.accuracy)
         << "\n    max_gradient 1\n    texture { " << material_name(f.material()) << " }\n  }\n";
}

} // namespace reference::povray
