#include "reference/povray/csg_writer.h"

#include "reference/povray/material_writer.h"
#include "reference/povray/sdl_format.h"
#include "reference/povray/unsupported.h"

#include <cmath>
#include <string>

namespace reference::povray {
namespace {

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
    // After the leaf's shape, so that a shape with no exact form is refused first.
    std::string texture_of(const scene::Node& n, int material) {
        require_texture(s_, n, material);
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

} // namespace

void write_exact_surface(const scene::Scene& s, size_t i, std::ostream& out) {
    out << "#declare " << surface_name(i) << " =\n";
    Writer(s, out).node(s.surfaces[i], -1, 1);
}

} // namespace reference::povray
