#include "scenes/surface_reader.h"

#include "scenes/expression_parser.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace scene {
using namespace detail;

namespace {

// The leaves' readers: each reads its type's fields (the table's keys) from a checked object.
Shape read_sphere(ObjectReader& r) {
    return Sphere{r.number("radius", Sign::Positive)};
}
Shape read_box(ObjectReader& r) {
    return Box{r.vec3("half_extents", Sign::Positive)};
}
Shape read_triangular_prism(ObjectReader& r) {
    return TriangularPrism{r.number("height", Sign::Positive), r.number("length", Sign::Positive)};
}
Shape read_capped_cylinder(ObjectReader& r) {
    return CappedCylinder{r.number("radius", Sign::Positive), r.number("height", Sign::Positive)};
}
Shape read_pyramid(ObjectReader& r) {
    Pyramid p;
    p.base = r.number("base", Sign::Positive, p.base);
    p.height = r.number("height", Sign::Positive);
    return p;
}
Shape read_infinite_cylinder(ObjectReader& r) {
    return InfiniteCylinder{r.number("radius", Sign::Positive)};
}
Shape read_plane(ObjectReader& r) {
    Plane p;
    if (const json* v = r.find("normal")) p.normal = r.ctx().direction(*v, r.at("normal"));
    p.offset = r.number("offset", Sign::Any, p.offset);
    return p;
}
Shape read_perturbed_sphere(ObjectReader& r) {
    PerturbedSphere p;
    p.radius = r.number("radius", Sign::Positive);
    p.amplitude = r.number("amplitude", Sign::Any, p.amplitude);
    p.frequency = r.number("frequency", Sign::Positive, p.frequency);
    p.phase = r.number("phase", Sign::Any, p.phase);
    return p;
}
Shape read_perlin_sphere(ObjectReader& r) {
    PerlinSphere p;
    p.radius = r.number("radius", Sign::Positive);
    p.amplitude = r.number("amplitude", Sign::Any, p.amplitude);
    p.frequency = r.number("frequency", Sign::Positive, p.frequency);
    p.octaves = r.integer("octaves", 1, 12, p.octaves);
    return p;
}
Shape read_mandelbulb(ObjectReader& r) {
    Mandelbulb m;
    m.power = r.number("power", Sign::Positive, m.power);
    if (m.power < 2.0f || m.power > 16.0f)
        r.ctx().fail(r.at("power"), "expected a power from 2 to 16, got " + show(*r.find("power")));
    m.iterations = r.integer("iterations", 1, 64, m.iterations);
    m.bailout = r.number("bailout", Sign::Positive, m.bailout);
    if (m.bailout < 1.5f)
        r.ctx().fail(r.at("bailout"),
                     "expected a bailout radius of at least 1.5, got " + show(*r.find("bailout")));
    // The last step before the bailout test raises |z| <= bailout to the power and squares it
    // for the length: beyond this, a float overflows, and inf - inf in the power makes a NaN
    // orbit that would read as a surface.
    const double most = std::exp((std::log(double(FLT_MAX)) - std::log(4.0)) / (2.0 * m.power));
    if (double(m.bailout) > most) {
        char limit[64];
        std::snprintf(limit, sizeof limit, "%.4g for power %g", most, double(m.power));
        r.ctx().fail(r.at("bailout"), "expected a bailout radius of at most " + std::string(limit) +
                                          " (beyond it |z|^(2 power) overflows a float), got " +
                                          show(*r.find("bailout")));
    }
    return m;
}

// sdf: parse errors keep their column, under the field's path. lipschitz: a positive number
// or "auto". bound: {"radius": r > 0}, the only shape of bound so far.
Shape read_function(ObjectReader& r) {
    FunctionSurface f;
    f.sdf = r.string("sdf");
    try {
        f.expression = parse_expression(f.sdf);
    } catch (const ExpressionError& e) {
        r.ctx().fail(r.at("sdf"), e.what());
    }
    const json& l = r.require("lipschitz", "a positive number or \"auto\"");
    if (!(l.is_string() && l.get<std::string>() == "auto")) {
        if (!l.is_number())
            r.ctx().fail(r.at("lipschitz"),
                         "expected a positive number or \"auto\", got " + show(l));
        f.lipschitz = r.ctx().number(l, r.at("lipschitz"), Sign::Positive);
    }
    ObjectReader b(r.ctx(), r.require("bound", "an object {\"radius\": r}"), r.at("bound"),
                   "a bound");
    b.keys({"radius"});
    f.bound_radius = b.number("radius", Sign::Positive);
    return f;
}

Shape csg(CsgOp op, bool smooth) {
    Csg c;
    c.op = op;
    c.smooth = smooth;
    return c;
}

// One surface type of the file format (surface_reader.h says what derives from these).
struct SurfaceType {
    const char* name;
    Shape shape;                     // the alternative it reads into; for CSG, op and smooth
    std::vector<std::string> fields; // keys besides type, material and transform
    Shape (*read)(ObjectReader& r);  // a leaf's reader; nullptr for CSG (NodeReader::read_csg)

    bool csg() const { return std::holds_alternative<Csg>(shape); }
};

// Function-local, so that shape_type_name works during other files' static initialisation.
const std::vector<SurfaceType>& surface_types() {
    static const std::vector<SurfaceType> types = {
        {"sphere", Sphere{}, {"radius"}, read_sphere},
        {"box", Box{}, {"half_extents"}, read_box},
        {"triangular_prism", TriangularPrism{}, {"height", "length"}, read_triangular_prism},
        {"capped_cylinder", CappedCylinder{}, {"radius", "height"}, read_capped_cylinder},
        {"pyramid", Pyramid{}, {"base", "height"}, read_pyramid},
        {"infinite_cylinder", InfiniteCylinder{}, {"radius"}, read_infinite_cylinder},
        {"plane", Plane{}, {"normal", "offset"}, read_plane},
        {"perturbed_sphere",
         PerturbedSphere{},
         {"radius", "amplitude", "frequency", "phase"},
         read_perturbed_sphere},
        {"perlin_sphere",
         PerlinSphere{},
         {"radius", "amplitude", "frequency", "octaves"},
         read_perlin_sphere},
        {"mandelbulb", Mandelbulb{}, {"power", "iterations", "bailout"}, read_mandelbulb},
        {"function", FunctionSurface{}, {"sdf", "lipschitz", "bound"}, read_function},
        {"union", csg(CsgOp::Union, false), {"children"}, nullptr},
        {"intersection", csg(CsgOp::Intersection, false), {"children"}, nullptr},
        {"difference", csg(CsgOp::Difference, false), {"children"}, nullptr},
        {"smooth_union", csg(CsgOp::Union, true), {"k", "children"}, nullptr},
        {"smooth_intersection", csg(CsgOp::Intersection, true), {"k", "children"}, nullptr},
        {"smooth_difference", csg(CsgOp::Difference, true), {"k", "children"}, nullptr},
    };
    return types;
}

const SurfaceType* find_surface_type(const std::string& name) {
    for (const SurfaceType& t : surface_types())
        if (name == t.name) return &t;
    return nullptr;
}

// "a, b, ... or z": every type name, in the table's order.
std::string surface_type_list() {
    const auto& types = surface_types();
    std::string list;
    for (size_t i = 0; i < types.size(); ++i)
        list += (i == 0 ? "" : i + 1 == types.size() ? " or " : ", ") + std::string(types[i].name);
    return list;
}

Transform read_transform(ObjectReader r) {
    r.keys({"translate", "rotate", "scale"});
    Transform t;
    t.translate = r.vec3("translate", Sign::Any, t.translate);
    t.rotate_deg = r.vec3("rotate", Sign::Any, t.rotate_deg);
    t.scale = r.number("scale", Sign::Positive, t.scale);
    return t;
}

class NodeReader {
public:
    NodeReader(const Context& ctx, const std::map<std::string, int>& materials)
        : ctx_(ctx), materials_(materials) {}

    // `inherited`: whether an enclosing CSG node names a material for this subtree.
    Node read(const json& j, const std::string& path, bool inherited, int depth) {
        if (depth > kMaxDepth)
            ctx_.fail(path, "CSG nesting deeper than " + std::to_string(kMaxDepth) + " levels");
        ObjectReader r(ctx_, j, path, "a surface");
        const std::string type = r.string("type");
        const SurfaceType* t = find_surface_type(type);
        if (!t)
            ctx_.fail(r.at("type"), "unknown surface type " + quote(type) + " (expected " +
                                        surface_type_list() + ")");
        std::vector<std::string> allowed = {"type", "material", "transform"};
        allowed.insert(allowed.end(), t->fields.begin(), t->fields.end());
        r.keys(allowed);
        Node n;
        n.path = path;
        if (const json* m = r.find("material")) {
            if (!m->is_string())
                ctx_.fail(r.at("material"), "expected a material name, got " + show(*m));
            const auto it = materials_.find(m->get<std::string>());
            if (it == materials_.end())
                ctx_.fail(r.at("material"), "unknown material " + quote(m->get<std::string>()) +
                                                " (not defined under \"materials\")");
            n.material = it->second;
        }
        if (const json* tr = r.find("transform"))
            n.transform = read_transform(ObjectReader(ctx_, *tr, r.at("transform"), "a transform"));
        if (t->csg()) {
            n.shape =
                read_csg(r, std::get<Csg>(t->shape), inherited || n.material.has_value(), depth);
        } else {
            n.shape = t->read(r);
            if (!n.material && !inherited)
                ctx_.fail(path, "no material: give \"material\" here or on an enclosing CSG node");
        }
        return n;
    }

private:
    static constexpr int kMaxDepth = 64;

    // `c` comes from the table with its op and smooth set.
    Csg read_csg(ObjectReader& r, Csg c, bool has_material, int depth) {
        if (c.smooth) c.k = r.number("k", Sign::NonNegative);
        const json& kids = r.require("children", "a non-empty array of surfaces");
        if (!kids.is_array() || kids.empty())
            ctx_.fail(r.at("children"),
                      "expected a non-empty array of surfaces, got " + show(kids));
        for (size_t i = 0; i < kids.size(); ++i)
            c.children.push_back(
                read(kids[i], index_path(r.at("children"), i), has_material, depth + 1));
        return c;
    }

    const Context& ctx_;
    const std::map<std::string, int>& materials_;
};

} // namespace

Node detail::read_surface(const Context& ctx, const std::map<std::string, int>& materials,
                          const json& j, const std::string& path) {
    return NodeReader(ctx, materials).read(j, path, false, 0);
}

std::string shape_type_name(const Shape& shape) {
    for (const SurfaceType& t : surface_types()) {
        if (t.shape.index() != shape.index()) continue;
        const Csg* c = std::get_if<Csg>(&shape);
        const Csg* row = std::get_if<Csg>(&t.shape);
        if (!c || (c->op == row->op && c->smooth == row->smooth)) return t.name;
    }
    throw std::logic_error("shape_type_name: no row in the table of surface types for this shape");
}

} // namespace scene
