#include "reference/povray/sdl_writer.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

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

// The texture of a representable material, "" for one that is not (refused at its leaves).
std::string texture(const scene::Scene& s, const scene::Material& m) {
    if (const auto* flat = std::get_if<scene::FlatMaterial>(&m.model))
        return "texture { pigment { " + rgb(glm::dvec3(flat->color)) +
               " } finish { ambient 1 diffuse 0 } }";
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
        if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
            if (csg->smooth && csg->k > 0.0f)
                throw Unsupported(n.path + ": " + scene::shape_type_name(n.shape) +
                                  " with k > 0 has no exact POV-Ray form");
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
                              "\" has no POV-Ray equivalent (cloud and normals materials)");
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
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const std::string t = texture(s, s.materials[i]);
        if (!t.empty()) out << "#declare " << material_name(int(i)) << " = " << t << "\n";
    }
    Writer w(s, out);
    for (size_t i = 0; i < s.surfaces.size(); ++i) {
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
