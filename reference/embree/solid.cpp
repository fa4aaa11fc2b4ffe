#include "reference/embree/solid.h"

#include <cmath>

namespace reference {
namespace {

// Convex polyhedron from local vertices and triangles; orients every face outward.
void set_mesh(Solid& s, const std::vector<glm::dvec3>& local, std::vector<glm::ivec3> tris) {
    glm::dvec3 centre(0.0);
    for (const auto& v : local) centre += v / double(local.size());
    for (const auto& v : local) s.vertices.push_back(s.xf.to_world(v));
    const glm::dvec3 c = s.xf.to_world(centre);
    for (auto& t : tris) {
        const glm::dvec3 a = s.vertices[t.x], b = s.vertices[t.y], e = s.vertices[t.z];
        glm::dvec3 n = glm::normalize(glm::cross(b - a, e - a));
        if (glm::dot(n, (a + b + e) / 3.0 - c) < 0.0) std::swap(t.y, t.z), n = -n;
        s.face_normals.push_back(n);
    }
    s.triangles = std::move(tris);
}

// Interval of the line inside a slab lo <= o + t d <= hi along one axis; normals +-axis.
std::optional<Interval> slab(double o, double d, double lo, double hi, glm::dvec3 axis) {
    if (d == 0.0) {
        if (o < lo || o > hi) return std::nullopt;
        return Interval{{-kInf, {}, -1}, {kInf, {}, -1}};
    }
    double t0 = (lo - o) / d, t1 = (hi - o) / d;
    glm::dvec3 n0 = -axis, n1 = axis;
    if (t0 > t1) std::swap(t0, t1), std::swap(n0, n1);
    return Interval{{t0, n0, -1}, {t1, n1, -1}};
}

// Interval inside x^2 + z^2 <= r^2 (local), with radial normals.
std::optional<Interval> tube(glm::dvec3 o, glm::dvec3 d, double r) {
    const double a = d.x * d.x + d.z * d.z;
    const double c = o.x * o.x + o.z * o.z - r * r;
    if (a == 0.0) {
        if (c > 0.0) return std::nullopt;
        return Interval{{-kInf, {}, -1}, {kInf, {}, -1}};
    }
    const double b = o.x * d.x + o.z * d.z;
    const double disc = b * b - a * c;
    if (disc < 0.0) return std::nullopt;
    const double s = std::sqrt(disc);
    // Numerically stable roots.
    const double q = b >= 0.0 ? -(b + s) : -(b - s);
    double t0 = q / a, t1 = q != 0.0 ? c / q : -t0;
    if (t0 > t1) std::swap(t0, t1);
    auto radial = [&](double t) {
        const glm::dvec3 p = o + t * d;
        return glm::normalize(glm::dvec3(p.x, 0.0, p.z));
    };
    return Interval{{t0, radial(t0), -1}, {t1, radial(t1), -1}};
}

std::optional<Interval> intersect(const std::optional<Interval>& a,
                                  const std::optional<Interval>& b) {
    if (!a || !b) return std::nullopt;
    Interval r;
    r.enter = a->enter.t >= b->enter.t ? a->enter : b->enter;
    r.exit = a->exit.t <= b->exit.t ? a->exit : b->exit;
    if (r.enter.t > r.exit.t) return std::nullopt;
    return r;
}

} // namespace

Solid make_solid(const scene::Shape& shape, const SimilarityD& xf) {
    Solid s;
    s.kind = Solid::Kind::Mesh;
    s.xf = xf;
    if (const auto* b = std::get_if<scene::Box>(&shape)) {
        const glm::dvec3 h(b->half_extents);
        std::vector<glm::dvec3> v;
        for (int i = 0; i < 8; ++i)
            v.push_back({i & 1 ? h.x : -h.x, i & 2 ? h.y : -h.y, i & 4 ? h.z : -h.z});
        set_mesh(s, v,
                 {{0, 1, 3},
                  {0, 3, 2},
                  {4, 5, 7},
                  {4, 7, 6},
                  {0, 1, 5},
                  {0, 5, 4},
                  {2, 3, 7},
                  {2, 7, 6},
                  {0, 2, 6},
                  {0, 6, 4},
                  {1, 3, 7},
                  {1, 7, 5}});
    } else if (const auto* p = std::get_if<scene::TriangularPrism>(&shape)) {
        // Equilateral triangle, centroid at the origin, apex up: inradius r = height / 3.
        const double r = p->height / 3.0, half_side = r * std::sqrt(3.0), hz = 0.5 * p->length;
        std::vector<glm::dvec3> v;
        for (double z : {-hz, hz})
            v.push_back({0, 2 * r, z}), v.push_back({-half_side, -r, z}),
                v.push_back({half_side, -r, z});
        set_mesh(s, v,
                 {{0, 1, 2},
                  {3, 4, 5},
                  {0, 1, 4},
                  {0, 4, 3},
                  {1, 2, 5},
                  {1, 5, 4},
                  {2, 0, 3},
                  {2, 3, 5}});
    } else if (const auto* py = std::get_if<scene::Pyramid>(&shape)) {
        const double hb = 0.5 * py->base;
        const std::vector<glm::dvec3> v = {
            {-hb, 0, -hb}, {hb, 0, -hb}, {hb, 0, hb}, {-hb, 0, hb}, {0, py->height, 0}};
        set_mesh(s, v, {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
    } else if (const auto* sp = std::get_if<scene::Sphere>(&shape)) {
        s.kind = Solid::Kind::Sphere, s.radius = sp->radius;
    } else if (const auto* c = std::get_if<scene::CappedCylinder>(&shape)) {
        s.kind = Solid::Kind::CappedCylinder, s.radius = c->radius, s.height = c->height;
    } else if (const auto* ic = std::get_if<scene::InfiniteCylinder>(&shape)) {
        s.kind = Solid::Kind::InfiniteCylinder, s.radius = ic->radius;
    } else if (const auto* pl = std::get_if<scene::Plane>(&shape)) {
        s.kind = Solid::Kind::HalfSpace, s.normal = glm::dvec3(pl->normal), s.offset = pl->offset;
    }
    return s;
}

std::optional<Interval> analytic_interval(const Solid& s, glm::dvec3 wo, glm::dvec3 wd, int leaf) {
    // Same t in both frames: the local direction is not renormalised.
    const glm::dvec3 o = s.xf.to_local(wo), d = s.xf.dir_to_local(wd);
    std::optional<Interval> in;
    switch (s.kind) {
    case Solid::Kind::Sphere: {
        const double a = glm::dot(d, d), b = glm::dot(o, d),
                     c = glm::dot(o, o) - s.radius * s.radius;
        const double disc = b * b - a * c;
        if (disc < 0.0) return std::nullopt;
        const double sq = std::sqrt(disc);
        const double q = b >= 0.0 ? -(b + sq) : -(b - sq);
        double t0 = q / a, t1 = q != 0.0 ? c / q : -t0;
        if (t0 > t1) std::swap(t0, t1);
        in = Interval{{t0, glm::normalize(o + t0 * d), -1}, {t1, glm::normalize(o + t1 * d), -1}};
        break;
    }
    case Solid::Kind::InfiniteCylinder:
        in = tube(o, d, s.radius);
        break;
    case Solid::Kind::CappedCylinder:
        in = intersect(tube(o, d, s.radius),
                       slab(o.y, d.y, -0.5 * s.height, 0.5 * s.height, {0, 1, 0}));
        break;
    case Solid::Kind::HalfSpace: {
        const double dn = glm::dot(d, s.normal), on = glm::dot(o, s.normal) - s.offset;
        if (dn == 0.0) {
            if (on > 0.0) return std::nullopt;
            in = Interval{{-kInf, {}, -1}, {kInf, {}, -1}};
        } else if (dn > 0.0) {
            in = Interval{{-kInf, {}, -1}, {-on / dn, s.normal, -1}};
        } else {
            in = Interval{{-on / dn, s.normal, -1}, {kInf, {}, -1}};
        }
        break;
    }
    default:
        return std::nullopt;
    }
    if (!in) return in;
    for (Boundary* b : {&in->enter, &in->exit}) {
        if (std::isinf(b->t)) continue;
        b->normal = glm::normalize(s.xf.rotate * b->normal);
        b->leaf = leaf;
    }
    return in;
}

double triangle_t(const Solid& s, int tri, glm::dvec3 o, glm::dvec3 d) {
    const glm::dvec3 n = s.face_normals[size_t(tri)];
    return glm::dot(s.vertices[size_t(s.triangles[size_t(tri)].x)] - o, n) / glm::dot(d, n);
}

bool contains(const Solid& s, glm::dvec3 p) {
    if (s.kind == Solid::Kind::Mesh) {
        for (size_t i = 0; i < s.triangles.size(); ++i)
            if (glm::dot(p - s.vertices[size_t(s.triangles[i].x)], s.face_normals[i]) > 0.0)
                return false;
        return true;
    }
    const glm::dvec3 q = s.xf.to_local(p);
    switch (s.kind) {
    case Solid::Kind::Sphere:
        return glm::dot(q, q) <= s.radius * s.radius;
    case Solid::Kind::InfiniteCylinder:
        return q.x * q.x + q.z * q.z <= s.radius * s.radius;
    case Solid::Kind::CappedCylinder:
        return q.x * q.x + q.z * q.z <= s.radius * s.radius && std::abs(q.y) <= 0.5 * s.height;
    default:
        return glm::dot(q, s.normal) <= s.offset;
    }
}

} // namespace reference
