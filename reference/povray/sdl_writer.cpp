#include "reference/povray/sdl_writer.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

namespace reference::povray {
namespace {

// Enough digits that POV-Ray reads back the same double.
std::string num(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x == 0.0 ? 0.0 : x); // no "-0"
    return buf;
}
std::string vec(glm::dvec3 v) {
    std::string s(1, '<');
    s.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z));
    return s.append(">");
}
std::string rgb(glm::dvec3 c) {
    return "rgb " + vec(c);
}
std::string material_name(int i) {
    return "ML_Material" + std::to_string(i);
}
std::string surface_name(size_t i) {
    return "ML_Surface" + std::to_string(i);
}

// The normals material's colour (N + 1) / 2 from POV-Ray's slope pattern, whose value along a
// direction s is 1 - angle(N, s) / pi (measured): the colour maps ML_SlopeR/G/B turn it into
// (1 - cos(pi v)) / 2 = (N.s + 1) / 2, tripled because the three axes are averaged. Linear
// between 129 entries: within 4e-5 of the cosine.
constexpr int kSlopeSteps = 128;
std::string slope_maps() {
    std::string out;
    for (int axis = 0; axis < 3; ++axis) {
        out += "#declare ML_Slope" + std::string(1, "RGB"[axis]) + " = color_map {";
        for (int i = 0; i <= kSlopeSteps; ++i) {
            const double v = double(i) / kSlopeSteps;
            glm::dvec3 c(0.0);
            c[axis] = 3.0 * 0.5 * (1.0 - std::cos(M_PI * v));
            out += " [" + num(v) + " " + rgb(c) + "]";
        }
        out += " }\n";
    }
    return out;
}

// The texture of a representable material, "" for one that is not (refused at its leaves).
std::string texture(const scene::Scene& s, const scene::Material& m) {
    if (const auto* flat = std::get_if<scene::FlatMaterial>(&m.model))
        return "texture { pigment { " + rgb(glm::dvec3(flat->color)) +
               " } finish { ambient 1 diffuse 0 } }";
    if (std::holds_alternative<scene::NormalsMaterial>(m.model)) {
        // The slope direction is taken in world space, however the object is transformed
        // (measured: rotating a sphere does not change its colours).
        std::string maps;
        for (int axis = 0; axis < 3; ++axis) {
            glm::dvec3 dir(0.0);
            dir[axis] = 1.0;
            maps += " [1 slope { " + vec(dir) + " } color_map { ML_Slope" +
                    std::string(1, "RGB"[axis]) + " }]";
        }
        return "texture { pigment { average pigment_map {" + maps +
               " } } finish { ambient 1 diffuse 0 } }";
    }
    const auto* d = std::get_if<scene::DiffuseMaterial>(&m.model);
    if (!d) return "";
    // POV-Ray scales ambient and diffuse both by the pigment, so the pigment is kd and the
    // ambient is divided by it; a zero kd channel is nudged to keep that division finite.
    const glm::dvec3 kd = glm::max(glm::dvec3(d->kd), glm::dvec3(1e-6));
    const glm::dvec3 ambient = glm::dvec3(d->ka) * double(d->la) * glm::dvec3(s.ambient) / kd;
    const double phong = (double(d->ks.x) + double(d->ks.y) + double(d->ks.z)) / 3.0;
    return "texture { pigment { " + rgb(kd) + " } finish { ambient " + rgb(ambient) +
           " diffuse 1 phong " + num(phong) + " phong_size " + num(double(d->shininess)) + " } }";
}

// A face plane of a convex polyhedron: outward direction n (any length), at the distance
// `offset` from the origin measured along the unit n.
std::string face(glm::dvec3 n, double offset) {
    const double len = glm::length(n);
    return "plane { " + vec(n / len) + ", " + num(offset) + " } ";
}

std::string transform(const scene::Transform& t) {
    std::string out;
    if (t.scale != 1.0f) out += " scale " + num(double(t.scale));
    if (t.rotate_deg != glm::vec3(0.0f)) out += " rotate " + vec(glm::dvec3(t.rotate_deg));
    if (t.translate != glm::vec3(0.0f)) out += " translate " + vec(glm::dvec3(t.translate));
    return out;
}

class Writer {
public:
    Writer(const scene::Scene& s, std::ostream& out) : s_(s), out_(out) {}

    void node(const scene::Node& n, int inherited, int depth) {
        const int material = n.material ? *n.material : inherited;
        const std::string pad(size_t(2 * depth), ' ');
        if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) { // hard: no smooth blends here
            const char* op = csg->op == scene::CsgOp::Union          ? "union"
                             : csg->op == scene::CsgOp::Intersection ? "intersection"
                                                                     : "difference";
            // One operand: that operand (POV-Ray warns about one-object CSG).
            out_ << pad << (csg->children.size() == 1 ? "object" : op) << " {\n";
            for (const auto& c : csg->children) node(c, material, depth + 1);
            out_ << pad << "  " << transform(n.transform) << "\n" << pad << "}\n";
            return;
        }
        out_ << pad << leaf(n) << " texture { " << texture_of(n, material) << " }"
             << transform(n.transform) << " }\n";
    }

private:
    std::string texture_of(const scene::Node& n, int material) {
        const scene::Material& m = s_.materials.at(size_t(material));
        if (texture(s_, m).empty())
            throw Unsupported(n.path + ": material \"" + m.name +
                              "\" has no POV-Ray equivalent (cloud materials)");
        return material_name(material);
    }

    // The leaf's opening and body, without the closing brace.
    std::string leaf(const scene::Node& n) {
        const scene::Shape& sh = n.shape;
        if (const auto* p = std::get_if<scene::Sphere>(&sh))
            return "sphere { <0, 0, 0>, " + num(p->radius);
        if (const auto* p = std::get_if<scene::Box>(&sh))
            return "box { " + vec(-glm::dvec3(p->half_extents)) + ", " +
                   vec(glm::dvec3(p->half_extents));
        if (const auto* p = std::get_if<scene::CappedCylinder>(&sh)) {
            const double h = 0.5 * double(p->height);
            return "cylinder { <0, " + num(-h) + ", 0>, <0, " + num(h) + ", 0>, " + num(p->radius);
        }
        if (const auto* p = std::get_if<scene::InfiniteCylinder>(&sh)) // x^2 + z^2 - r^2 <= 0
            return "quadric { <1, 0, 1>, <0, 0, 0>, <0, 0, 0>, " +
                   num(-double(p->radius) * double(p->radius));
        if (const auto* p = std::get_if<scene::Plane>(&sh))
            return "plane { " + vec(glm::dvec3(p->normal)) + ", " + num(p->offset);
        if (const auto* p = std::get_if<scene::TriangularPrism>(&sh)) {
            // Equilateral triangle, centroid at the origin: each side lies at the inradius
            // h/3, with outward normals -y and (+-sqrt(3)/2, 1/2); caps at z = +-length/2.
            const double h = p->height, r = h / 3.0, l = 0.5 * double(p->length);
            return "intersection { " + face({0, -1, 0}, r) + face({std::sqrt(3.0), 1, 0}, r) +
                   face({-std::sqrt(3.0), 1, 0}, r) + face({0, 0, 1}, l) + face({0, 0, -1}, l);
        }
        if (const auto* p = std::get_if<scene::Pyramid>(&sh)) {
            // Base y >= 0; each side face holds an edge (+-b/2, 0, *) and the apex (0, H, 0):
            // normal (H, b/2, 0) (and its rotations), through (b/2, 0, 0).
            const double b = 0.5 * double(p->base), H = p->height;
            const double o = H * b / std::sqrt(H * H + b * b);
            return "intersection { " + face({0, -1, 0}, 0.0) + face({H, b, 0}, o) +
                   face({-H, b, 0}, o) + face({0, b, H}, o) + face({0, b, -H}, o);
        }
        throw Unsupported(n.path + ": " + scene::shape_type_name(sh) +
                          " has no analytic POV-Ray form");
    }

    const scene::Scene& s_;
    std::ostream& out_;
};

// ---- Isosurfaces -------------------------------------------------------------------------

constexpr double kInf = std::numeric_limits<double>::infinity();

bool needs_function(const scene::Node& n) {
    if (std::holds_alternative<scene::PerturbedSphere>(n.shape)) return true;
    const auto* csg = std::get_if<scene::Csg>(&n.shape);
    if (!csg) return false;
    if (csg->smooth && csg->k > 0.0f) return true;
    for (const auto& c : csg->children)
        if (needs_function(c)) return true;
    return false;
}

glm::dmat3 rotation(const scene::Transform& t) { // R = Rz Ry Rx, column-major
    const glm::dvec3 a = glm::dvec3(t.rotate_deg) * (M_PI / 180.0);
    const double cx = std::cos(a.x), sx = std::sin(a.x), cy = std::cos(a.y), sy = std::sin(a.y),
                 cz = std::cos(a.z), sz = std::sin(a.z);
    const glm::dmat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx), ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy),
        rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
    return rz * ry * rx;
}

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
        const glm::dmat3 r = rotation(t) * double(t.scale);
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
    const glm::dmat3 m = glm::transpose(rotation(t)) / s; // to local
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
        : s_(s), out_(out), prefix_("ML_F" + std::to_string(surface) + "_") {}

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
            body = leaf(n);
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

    void use_material(const scene::Node& n, int material) {
        const scene::Material& m = s_.materials.at(size_t(material));
        if (texture(s_, m).empty())
            throw Unsupported(n.path + ": material \"" + m.name +
                              "\" has no POV-Ray equivalent (cloud materials)");
        if (material_ < 0)
            material_ = material, first_leaf_ = n.path;
        else if (material != material_)
            throw Unsupported(n.path + ": material \"" + m.name + "\" differs from \"" +
                              s_.materials.at(size_t(material_)).name + "\" of " + first_leaf_ +
                              ", but an isosurface has one texture");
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
                          " has no POV-Ray isosurface function (only exact objects, smooth CSG "
                          "and the perturbed sphere are written)");
    }

    const scene::Scene& s_;
    std::ostream& out_;
    std::string prefix_;
    int count_ = 0;
    int material_ = -1;
    std::string first_leaf_;
};

// Container and accuracy shared by a scene's isosurfaces.
struct IsoLimits {
    double accuracy = 1e-7;
    double margin = 1e-3;
    Aabb far; // clips unbounded solids
};

IsoLimits iso_limits(const scene::Scene& s) {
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
    IsoLimits l;
    l.accuracy = 1e-7 * extent;
    l.margin = 1e-3 * extent;
    l.far = Aabb::cube(eye, std::max(1000.0, 10.0 * reach));
    return l;
}

void isosurface(const scene::Scene& s, size_t i, const IsoLimits& l, std::ostream& out) {
    const scene::Node& n = s.surfaces[i];
    FunctionWriter f(s, out, i);
    const std::string body = f.surface(n);
    Aabb box = bounds(n, 0.0).grown(l.margin).meet(l.far);
    box.hi = glm::max(box.hi, box.lo); // an empty solid: a flat container, no hits
    out << "#declare " << surface_name(i) << " =\n  isosurface {\n    function { " << body
        << " }\n    contained_by { box { " << vec(box.lo) << ", " << vec(box.hi)
        << " } }\n    threshold 0\n    accuracy " << num(l.accuracy)
        << "\n    max_gradient 1\n    texture { " << material_name(f.material()) << " }\n  }\n";
}

void camera(const scene::Scene& s, std::ostream& out) {
    const auto& c = s.camera;
    const glm::dvec3 w = glm::normalize(glm::dvec3(c.lookfrom) - glm::dvec3(c.lookat));
    const glm::dvec3 u = glm::normalize(glm::cross(glm::dvec3(c.vup), w));
    const glm::dvec3 v = glm::cross(w, u);
    const double half_h = std::tan(0.5 * double(c.vfov_deg) * M_PI / 180.0);
    const double half_w = half_h * double(s.image.width) / double(s.image.height);
    out << "camera {\n  perspective\n  location " << vec(glm::dvec3(c.lookfrom)) << "\n  direction "
        << vec(-w) << "\n  right " << vec(2.0 * half_w * u) << "\n  up " << vec(2.0 * half_h * v)
        << "\n}\n";
    // The same frame for the trace() loop.
    out << "#declare ML_Eye = " << vec(glm::dvec3(c.lookfrom)) << ";\n"
        << "#declare ML_U = " << vec(u) << ";\n#declare ML_V = " << vec(v)
        << ";\n#declare ML_W = " << vec(w) << ";\n#declare ML_HalfW = " << num(half_w)
        << ";\n#declare ML_HalfH = " << num(half_h) << ";\n";
}

void background(const scene::Scene& s, std::ostream& out) {
    if (const auto* sky = std::get_if<scene::SkyBackground>(&s.background)) {
        // gradient y is frac(y); scale 2 and translate -y make it (dir.y + 1) / 2 on the unit
        // sphere of directions.
        out << "sky_sphere { pigment { gradient y color_map { [0 " << rgb(glm::dvec3(sky->horizon))
            << "] [1 " << rgb(glm::dvec3(sky->zenith)) << "] } scale 2 translate -y } }\n";
        return;
    }
    out << "background { "
        << rgb(glm::dvec3(std::get<scene::ConstantBackground>(s.background).color)) << " }\n";
}

void trace_loop(const scene::Scene& s, const std::string& file, std::ostream& out) {
    out << "#fopen ML_Trace \"" << file << "\" write\n"
        << "#declare ML_J = 0;\n#while (ML_J < " << s.image.height << ")\n"
        << "  #declare ML_SY = (1 - 2 * (ML_J + 0.5) / " << s.image.height << ") * ML_HalfH;\n"
        << "  #declare ML_I = 0;\n  #while (ML_I < " << s.image.width << ")\n"
        << "    #declare ML_SX = (2 * (ML_I + 0.5) / " << s.image.width << " - 1) * ML_HalfW;\n"
        << "    #declare ML_D = vnormalize(ML_SX * ML_U + ML_SY * ML_V - ML_W);\n"
        << "    #declare ML_Best = -1;\n    #declare ML_BestT = 0;\n"
        << "    #declare ML_BestN = <0, 0, 0>;\n";
    for (size_t i = 0; i < s.surfaces.size(); ++i)
        out << "    #declare ML_N = <0, 0, 0>;\n"
            << "    #declare ML_P = trace(" << surface_name(i) << ", ML_Eye, ML_D, ML_N);\n"
            << "    #if (vlength(ML_N) > 0)\n"
            << "      #declare ML_T = vlength(ML_P - ML_Eye);\n"
            << "      #if (ML_Best < 0 | ML_T < ML_BestT)\n"
            << "        #declare ML_Best = " << i << ";\n"
            << "        #declare ML_BestT = ML_T;\n"
            << "        #declare ML_BestN = ML_N;\n"
            << "      #end\n    #end\n";
    out << "    #if (ML_Best < 0)\n      #write (ML_Trace, \"-1\\n\")\n    #else\n"
        << "      #write (ML_Trace, str(ML_Best, 0, 0), \" \", str(ML_BestT, 0, 14), \" \", "
           "vstr(3, ML_BestN, \" \", 0, 14), \"\\n\")\n"
        << "    #end\n    #declare ML_I = ML_I + 1;\n  #end\n"
        << "  #declare ML_J = ML_J + 1;\n#end\n#fclose ML_Trace\n";
}

} // namespace

void write_sdl(const scene::Scene& s, std::ostream& out, const SdlOptions& opt) {
    out << "// " << (s.source.empty() ? "scene" : s.source)
        << ", written by marchlab for POV-Ray 3.7 (reference/povray/sdl_writer.h)\n"
        << "#version 3.7;\n"
        << "global_settings { assumed_gamma 1.0 ambient_light rgb <1, 1, 1> }\n";
    camera(s, out);
    background(s, out);
    for (const auto& l : s.lights)
        out << "light_source { " << vec(1e6 * glm::normalize(glm::dvec3(l.direction))) << ", "
            << rgb(glm::dvec3(l.color) * double(l.intensity)) << " parallel point_at <0, 0, 0> }\n";
    for (const auto& m : s.materials)
        if (std::holds_alternative<scene::NormalsMaterial>(m.model)) {
            out << slope_maps();
            break;
        }
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const std::string t = texture(s, s.materials[i]);
        if (!t.empty()) out << "#declare " << material_name(int(i)) << " = " << t << "\n";
    }
    Writer w(s, out);
    const bool all_iso = opt.geometry == SdlOptions::Geometry::Isosurface;
    std::optional<IsoLimits> limits;
    for (size_t i = 0; i < s.surfaces.size(); ++i) {
        if (all_iso || needs_function(s.surfaces[i])) {
            if (!limits) out << kHelpers, limits = iso_limits(s);
            isosurface(s, i, *limits, out);
            continue;
        }
        out << "#declare " << surface_name(i) << " =\n";
        w.node(s.surfaces[i], -1, 1);
    }
    for (size_t i = 0; i < s.surfaces.size(); ++i)
        out << "object { " << surface_name(i) << " no_shadow }\n";
    if (!opt.trace_file.empty()) trace_loop(s, opt.trace_file, out);
}

std::string to_sdl(const scene::Scene& s, const SdlOptions& opt) {
    std::ostringstream out;
    write_sdl(s, out, opt);
    return out.str();
}

} // namespace reference::povray
