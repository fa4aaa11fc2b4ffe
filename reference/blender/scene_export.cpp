#include "reference/blender/scene_export.h"

#include "reference/common/similarity.h"
#include "reference/common/view.h"

#include <algorithm>
#include <cmath>

namespace reference::blender {

using nlohmann::json;

double polygon_deviation(int sides) {
    return 1.0 - std::cos(M_PI / sides);
}

double uv_sphere_deviation(int segments, int rings) {
    // Every face of a band has the same shape: the distance from the centre to the plane of
    // its vertices (pole bands: triangles) bounds how far inside the sphere the face reaches.
    auto vertex = [&](int i, int j) {
        const double theta = M_PI * i / rings, phi = 2.0 * M_PI * j / segments;
        return glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                          -std::sin(theta) * std::sin(phi));
    };
    double worst = 0.0;
    for (int i = 0; i < rings; ++i) {
        // Newell's normal: at the poles two of the four corners coincide, leaving the triangle.
        const glm::dvec3 q[4] = {vertex(i, 0), vertex(i + 1, 0), vertex(i + 1, 1), vertex(i, 1)};
        glm::dvec3 n(0.0);
        for (int k = 0; k < 4; ++k) n += glm::cross(q[k], q[(k + 1) % 4]);
        worst = std::max(worst, 1.0 - std::abs(glm::dot(glm::normalize(n), q[0])));
    }
    return worst;
}

namespace {

json vec(glm::dvec3 v) {
    return json::array({v.x, v.y, v.z});
}

json material(const scene::Scene& s, const scene::Material& m) {
    if (const auto* f = std::get_if<scene::FlatMaterial>(&m.model))
        return {{"type", "flat"}, {"color", vec(glm::dvec3(f->color))}};
    if (std::holds_alternative<scene::NormalsMaterial>(m.model)) return {{"type", "normals"}};
    if (const auto* d = std::get_if<scene::DiffuseMaterial>(&m.model))
        return {{"type", "phong"},
                {"ambient", vec(glm::dvec3(d->ka) * double(d->la) * glm::dvec3(s.ambient))},
                {"kd", vec(glm::dvec3(d->kd))},
                {"ks", vec(glm::dvec3(d->ks))},
                {"shininess", double(d->shininess)}};
    return nullptr; // clouds: refused at the leaves that use them
}

// A convex polyhedron from local vertices and faces, each face turned to wind
// counter-clockwise seen from outside (Blender's Boolean solver needs consistent normals).
json polyhedron(const std::vector<glm::dvec3>& v, std::vector<std::vector<int>> faces) {
    glm::dvec3 centre(0.0);
    for (const auto& p : v) centre += p / double(v.size());
    for (auto& f : faces) {
        glm::dvec3 n(0.0), mid(0.0); // Newell's normal
        for (size_t i = 0; i < f.size(); ++i) {
            n += glm::cross(v[size_t(f[i])], v[size_t(f[(i + 1) % f.size()])]);
            mid += v[size_t(f[i])] / double(f.size());
        }
        if (glm::dot(n, mid - centre) < 0.0) std::reverse(f.begin(), f.end());
    }
    json verts = json::array();
    for (const auto& p : v) verts.push_back(vec(p));
    return {{"type", "polyhedron"}, {"vertices", verts}, {"faces", faces}};
}

json box(glm::dvec3 lo, glm::dvec3 hi) {
    std::vector<glm::dvec3> v;
    for (int i = 0; i < 8; ++i)
        v.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
    return polyhedron(
        v, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
}

class Exporter {
public:
    Exporter(const scene::Scene& s, const ExportOptions& opt) : s_(s), opt_(opt), view_(s) {}

    // The node as JSON; `deviation` grows to the largest deviation among its leaves.
    json node(const scene::Node& n, const SimilarityD& parent, int inherited, double& deviation) {
        const SimilarityD xf = parent.then(n.transform);
        const int mat = n.material ? *n.material : inherited;
        if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
            if (csg->smooth && csg->k > 0.0f)
                throw Unsupported(n.path + ": " + scene::shape_type_name(n.shape) +
                                  " with k > 0 has no Boolean-modifier form");
            const char* op = csg->op == scene::CsgOp::Union          ? "union"
                             : csg->op == scene::CsgOp::Intersection ? "intersection"
                                                                     : "difference";
            json children = json::array();
            for (const auto& c : csg->children) children.push_back(node(c, xf, mat, deviation));
            return {{"path", n.path}, {"op", op}, {"children", children}};
        }
        const scene::Material& m = s_.materials.at(size_t(mat));
        if (material(s_, m).is_null())
            throw Unsupported(n.path + ": material \"" + m.name +
                              "\" has no Blender equivalent here (cloud materials)");
        double local_dev = 0.0;
        json mesh = leaf(n, xf, local_dev);
        deviation = std::max(deviation, local_dev * xf.scale);
        json matrix = json::array();
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) matrix.push_back(xf.rotate[c][r] * xf.scale);
            matrix.push_back(xf.translate[r]);
        }
        for (double x : {0.0, 0.0, 0.0, 1.0}) matrix.push_back(x);
        return {{"path", n.path}, {"mesh", mesh}, {"matrix", matrix}, {"material", mat}};
    }

private:
    json leaf(const scene::Node& n, const SimilarityD& xf, double& dev) {
        const Tessellation& t = opt_.tessellation;
        const scene::Shape& sh = n.shape;
        if (const auto* p = std::get_if<scene::Sphere>(&sh)) {
            dev = double(p->radius) * uv_sphere_deviation(t.sphere_segments, t.sphere_rings);
            return {{"type", "sphere"},
                    {"radius", double(p->radius)},
                    {"segments", t.sphere_segments},
                    {"rings", t.sphere_rings}};
        }
        if (const auto* p = std::get_if<scene::CappedCylinder>(&sh)) {
            dev = double(p->radius) * polygon_deviation(t.cylinder_segments);
            return cylinder(p->radius, -0.5 * double(p->height), 0.5 * double(p->height));
        }
        if (const auto* p = std::get_if<scene::InfiniteCylinder>(&sh)) {
            dev = double(p->radius) * polygon_deviation(t.cylinder_segments);
            const double foot = xf.to_local(view_.origin()).y, reach = opt_.far / xf.scale;
            return cylinder(p->radius, foot - reach, foot + reach);
        }
        if (const auto* p = std::get_if<scene::Box>(&sh))
            return box(-glm::dvec3(p->half_extents), glm::dvec3(p->half_extents));
        if (const auto* p = std::get_if<scene::Plane>(&sh)) return slab(*p, xf);
        if (const auto* p = std::get_if<scene::TriangularPrism>(&sh)) {
            // Equilateral triangle with its centroid at the origin, apex up; extruded along z.
            const double h = p->height, side = 2.0 * h / std::sqrt(3.0),
                         l = 0.5 * double(p->length);
            std::vector<glm::dvec3> v;
            for (double z : {-l, l})
                v.insert(v.end(), {{-0.5 * side, -h / 3.0, z},
                                   {0.5 * side, -h / 3.0, z},
                                   {0.0, 2.0 * h / 3.0, z}});
            return polyhedron(v, {{0, 1, 2}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}});
        }
        if (const auto* p = std::get_if<scene::Pyramid>(&sh)) {
            const double b = 0.5 * double(p->base);
            return polyhedron({{-b, 0, -b}, {b, 0, -b}, {b, 0, b}, {-b, 0, b}, {0, p->height, 0}},
                              {{0, 1, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
        }
        throw Unsupported(n.path + ": " + scene::shape_type_name(sh) + " has no Blender mesh here");
    }

    json cylinder(double radius, double y0, double y1) const {
        return {{"type", "cylinder"},
                {"radius", radius},
                {"y0", y0},
                {"y1", y1},
                {"segments", opt_.tessellation.cylinder_segments},
                {"bands", std::max(1, int(std::ceil((y1 - y0) / opt_.tessellation.band_length)))}};
    }

    // The half-space dot(p, n) <= offset as a box `far` across around the camera's foot on the
    // plane and `far` deep: all of it that a ray shorter than `far` can reach. Its top face is
    // a grid of plane_cells^2 squares (the side faces share the grid's border vertices, so the
    // solid stays closed): Cycles intersects in float, and triangles 2 far long lose depth
    // precision that small ones keep.
    json slab(const scene::Plane& p, const SimilarityD& xf) const {
        const glm::dvec3 n = glm::normalize(glm::dvec3(p.normal));
        const glm::dvec3 a = glm::normalize(
            glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
        const glm::dvec3 b = glm::cross(n, a);
        const glm::dvec3 eye = xf.to_local(view_.origin());
        const glm::dvec3 foot = eye - (glm::dot(n, eye) - double(p.offset)) * n;
        const double r = opt_.far / xf.scale;
        const int g = opt_.tessellation.plane_cells;
        std::vector<glm::dvec3> v;
        for (int j = 0; j <= g; ++j)
            for (int i = 0; i <= g; ++i)
                v.push_back(foot + (2.0 * r * i / g - r) * a + (2.0 * r * j / g - r) * b);
        auto top = [g](int i, int j) { return j * (g + 1) + i; };
        const int base = int(v.size()); // bottom corners, below top(0|g, 0|g)
        for (int c = 0; c < 4; ++c)
            v.push_back(v[size_t(top(c & 1 ? g : 0, c & 2 ? g : 0))] - r * n);
        std::vector<std::vector<int>> faces;
        for (int j = 0; j < g; ++j)
            for (int i = 0; i < g; ++i)
                faces.push_back({top(i, j), top(i + 1, j), top(i + 1, j + 1), top(i, j + 1)});
        faces.push_back({base, base + 1, base + 3, base + 2});
        // Each side: its two bottom corners, then the top border between them.
        const auto side = [&](int b0, int b1, auto border) {
            std::vector<int> f = {base + b0, base + b1};
            for (int k = g; k >= 0; --k) f.push_back(border(k));
            faces.push_back(f);
        };
        side(0, 1, [&](int k) { return top(k, 0); });
        side(2, 3, [&](int k) { return top(k, g); });
        side(0, 2, [&](int k) { return top(0, k); });
        side(1, 3, [&](int k) { return top(g, k); });
        return polyhedron(v, faces);
    }

    const scene::Scene& s_;
    const ExportOptions& opt_;
    const View view_;
};

json background(const scene::Background& bg) {
    if (const auto* sky = std::get_if<scene::SkyBackground>(&bg))
        return {{"type", "sky"},
                {"horizon", vec(glm::dvec3(sky->horizon))},
                {"zenith", vec(glm::dvec3(sky->zenith))}};
    return {{"type", "constant"},
            {"color", vec(glm::dvec3(std::get<scene::ConstantBackground>(bg).color))}};
}

} // namespace

Export export_scene(const scene::Scene& s, const ExportOptions& opt) {
    const View view(s);
    json materials = json::array();
    for (const auto& m : s.materials) materials.push_back(material(s, m));
    json lights = json::array();
    for (const auto& l : s.lights)
        lights.push_back({{"direction", vec(glm::normalize(glm::dvec3(l.direction)))},
                          {"radiance", vec(glm::dvec3(l.color) * double(l.intensity))}});
    Export out;
    Exporter ex(s, opt);
    json surfaces = json::array();
    for (const auto& n : s.surfaces) {
        double dev = 0.0;
        surfaces.push_back(ex.node(n, SimilarityD{}, -1, dev));
        out.deviation.push_back(dev);
    }
    out.scene = {{"format", "marchlab-blender-scene"},
                 {"version", 1},
                 {"source", s.source},
                 {"image",
                  {{"width", s.image.width},
                   {"height", s.image.height},
                   {"spp", s.image.spp},
                   {"seed", s.image.seed}}},
                 {"camera",
                  {{"origin", vec(view.origin())},
                   {"u", vec(view.u())},
                   {"v", vec(view.v())},
                   {"w", vec(view.w())},
                   {"vfov_deg", double(s.camera.vfov_deg)}}},
                 {"far", opt.far},
                 {"background", background(s.background)},
                 {"lights", lights},
                 {"materials", materials},
                 {"surfaces", surfaces}};
    for (size_t i = 0; i < out.deviation.size(); ++i)
        out.scene["surfaces"][i]["deviation"] = out.deviation[i];
    return out;
}

} // namespace reference::blender
