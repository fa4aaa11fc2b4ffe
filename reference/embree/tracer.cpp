#include "reference/embree/tracer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace reference {
namespace {

// Bounds of unbounded solids (planes, infinite cylinders): hits beyond 1e5 are not found.
// The precise preset has no t_max, so a validation relies on its scenes' hits lying far
// within (tests/data/far_ground.json reaches 173).
constexpr float kUnbounded = 1e5f;

struct Crossing {
    int leaf;
    double t;
    glm::dvec3 normal;
};

// The per-ray state behind Embree's context: Embree hands the context pointer to every
// callback, so it must be the first member.
struct Collector {
    RTCIntersectContext context;
    const std::vector<Solid>* solids;
    const std::vector<int>* geometry_leaf;
    glm::dvec3 o, d;
    std::vector<Crossing>* crossings;               // mesh hits
    std::vector<std::optional<Interval>>* analytic; // quadric and half-space intervals
    // First-hit mode (scenes without CSG): user geometry reports its nearest crossing at
    // t >= 0 to Embree as a hit, and meshes report theirs, so traversal stops early.
    bool first_hit = false;
    std::optional<Interval>* nearest = nullptr; // first-hit mode: the analytic solid hit
};

// Records every triangle hit, in double, and rejects it so that traversal goes on.
void collect_triangle(const RTCFilterFunctionNArguments* args) {
    auto* c = reinterpret_cast<Collector*>(args->context);
    const unsigned geom = RTCHitN_geomID(args->hit, args->N, 0);
    const unsigned prim = RTCHitN_primID(args->hit, args->N, 0);
    const int leaf = (*c->geometry_leaf)[geom];
    const Solid& s = (*c->solids)[size_t(leaf)];
    c->crossings->push_back({leaf, triangle_t(s, int(prim), c->o, c->d), s.face_normals[prim]});
    args->valid[0] = 0;
}

// What a user geometry (one analytic solid) carries.
struct UserShape {
    int leaf;
    RTCBounds bounds;
};

// User geometry: the closed-form interval, recorded without reporting a hit to Embree.
void intersect_analytic(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    auto* c = reinterpret_cast<Collector*>(args->context);
    const int leaf = static_cast<const UserShape*>(args->geometryUserPtr)->leaf;
    const auto iv = analytic_interval((*c->solids)[size_t(leaf)], c->o, c->d, leaf);
    if (!c->first_hit) {
        (*c->analytic)[size_t(leaf)] = iv;
        return;
    }
    // the t >= 0 crossing, 0 where the origin is inside
    if (!iv || iv->exit.t < 0.0) return;
    const double t = std::max(iv->enter.t, 0.0);
    RTCRayHit* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
    if (!(float(t) < rh->ray.tfar)) return;
    rh->ray.tfar = float(t);
    rh->hit.geomID = args->geomID;
    rh->hit.primID = args->primID;
    *c->nearest = iv;
}

void bounds_analytic(const RTCBoundsFunctionArguments* args) {
    *args->bounds_o = static_cast<const UserShape*>(args->geometryUserPtr)->bounds;
}

// The ray as Embree takes it: from t = 0, unbounded, no hit yet.
RTCRayHit embree_ray(const RayD& ray) {
    RTCRayHit rh{};
    rh.ray.org_x = float(ray.origin.x), rh.ray.org_y = float(ray.origin.y),
    rh.ray.org_z = float(ray.origin.z);
    rh.ray.dir_x = float(ray.dir.x), rh.ray.dir_y = float(ray.dir.y),
    rh.ray.dir_z = float(ray.dir.z);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

RTCBounds world_bounds(const Solid& s) {
    double r = 0.0;
    switch (s.kind) {
    case Solid::Kind::Sphere:
        r = s.radius * s.xf.scale;
        break;
    case Solid::Kind::CappedCylinder:
        r = std::hypot(s.radius, 0.5 * s.height) * s.xf.scale;
        break;
    default:
        return RTCBounds{-kUnbounded, -kUnbounded, -kUnbounded, 0.0f,
                         kUnbounded,  kUnbounded,  kUnbounded,  0.0f};
    }
    const glm::dvec3 c = s.xf.translate;
    // Widened by a float ulp or so: Embree compares in float.
    const float pad = float(1e-6 * (r + glm::length(c)));
    return RTCBounds{float(c.x - r) - pad, float(c.y - r) - pad, float(c.z - r) - pad, 0.0f,
                     float(c.x + r) + pad, float(c.y + r) + pad, float(c.z + r) + pad, 0.0f};
}

} // namespace

struct EmbreeTracer::Embree {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<int> geometry_leaf; // Embree geometry id -> leaf
    std::vector<UserShape> shapes;  // user data of the analytic solids (stable addresses)
    ~Embree() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

int EmbreeTracer::add(const scene::Node& n, const SimilarityD& parent, int material, int surface) {
    const SimilarityD xf = parent.then(n.transform);
    material = n.material.value_or(material);
    Node node;
    if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        if (csg->smooth && csg->k > 0.0f)
            throw UnsupportedScene(n.path + ": " + scene::shape_type_name(n.shape) +
                                   " with k > 0 has no analytic form");
        node.op = csg->op == scene::CsgOp::Union          ? BoolOp::Union
                  : csg->op == scene::CsgOp::Intersection ? BoolOp::Intersection
                                                          : BoolOp::Difference;
        for (const auto& child : csg->children)
            node.children.push_back(add(child, xf, material, surface));
    } else {
        if (std::holds_alternative<scene::PerturbedSphere>(n.shape) ||
            std::holds_alternative<scene::PerlinSphere>(n.shape) ||
            std::holds_alternative<scene::Mandelbulb>(n.shape) ||
            std::holds_alternative<scene::FunctionSurface>(n.shape))
            throw UnsupportedScene(n.path + ": " + scene::shape_type_name(n.shape) +
                                   " has no analytic form");
        const auto& model = materials_[size_t(material)].model;
        if (std::holds_alternative<scene::PerlinCloud>(model) ||
            std::holds_alternative<scene::GardnerCloud>(model))
            throw UnsupportedScene(
                n.path + ": cloud material \"" + materials_[size_t(material)].name +
                "\" needs the marcher's noise, which the reference does not share");
        Solid s = make_solid(n.shape, xf);
        s.material = material;
        s.surface = surface;
        node.leaf = int(solids_.size());
        solids_.push_back(std::move(s));
    }
    nodes_.push_back(std::move(node));
    return int(nodes_.size()) - 1;
}

EmbreeTracer::EmbreeTracer(const scene::Scene& scene)
    : materials_(scene.materials), embree_(std::make_unique<Embree>()) {
    for (size_t i = 0; i < scene.surfaces.size(); ++i)
        roots_.push_back(add(scene.surfaces[i], SimilarityD{}, -1, int(i)));
    csg_free_ = std::all_of(roots_.begin(), roots_.end(),
                            [&](int r) { return nodes_[size_t(r)].leaf >= 0; });

    Embree& e = *embree_;
    e.device =
        rtcNewDevice(nullptr); // "threads=1" would cap every TBB loop of the process at one thread
    if (!e.device) throw std::runtime_error("Embree: cannot create a device");
    e.scene = rtcNewScene(e.device);
    e.shapes.reserve(solids_.size());
    rtcSetSceneFlags(e.scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
    rtcSetSceneBuildQuality(e.scene, RTC_BUILD_QUALITY_HIGH);

    for (size_t leaf = 0; leaf < solids_.size(); ++leaf) {
        const Solid& s = solids_[leaf];
        RTCGeometry g;
        if (s.kind == Solid::Kind::Mesh) {
            g = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), s.vertices.size()));
            for (size_t i = 0; i < s.vertices.size(); ++i)
                v[3 * i] = float(s.vertices[i].x), v[3 * i + 1] = float(s.vertices[i].y),
                      v[3 * i + 2] = float(s.vertices[i].z);
            auto* idx = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                        3 * sizeof(unsigned), s.triangles.size()));
            for (size_t i = 0; i < s.triangles.size(); ++i)
                idx[3 * i] = unsigned(s.triangles[i].x),
                        idx[3 * i + 1] = unsigned(s.triangles[i].y),
                        idx[3 * i + 2] = unsigned(s.triangles[i].z);
        } else {
            g = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_USER);
            rtcSetGeometryUserPrimitiveCount(g, 1);
            e.shapes.push_back({int(leaf), world_bounds(s)});
            rtcSetGeometryUserData(g, &e.shapes.back());
            rtcSetGeometryIntersectFunction(g, intersect_analytic);
            rtcSetGeometryBoundsFunction(g, bounds_analytic, nullptr);
        }
        rtcCommitGeometry(g);
        const unsigned id = rtcAttachGeometry(e.scene, g);
        rtcReleaseGeometry(g);
        if (e.geometry_leaf.size() <= id) e.geometry_leaf.resize(id + 1, -1);
        e.geometry_leaf[id] = int(leaf);
    }
    rtcCommitScene(e.scene);
    if (const RTCError err = rtcGetDeviceError(e.device); err != RTC_ERROR_NONE)
        throw std::runtime_error("Embree: building the scene failed (error " +
                                 std::to_string(int(err)) + ")");
}

EmbreeTracer::~EmbreeTracer() = default;

IntervalList EmbreeTracer::evaluate(int index,
                                    const std::vector<std::optional<Interval>>& leaves) const {
    const Node& n = nodes_[size_t(index)];
    if (n.leaf >= 0) {
        if (!leaves[size_t(n.leaf)]) return {};
        return {*leaves[size_t(n.leaf)]};
    }
    IntervalList acc = evaluate(n.children[0], leaves);
    for (size_t i = 1; i < n.children.size(); ++i)
        acc = combine(acc, evaluate(n.children[i], leaves), n.op);
    return acc;
}

IntervalList EmbreeTracer::intervals(const RayD& ray) const {
    thread_local std::vector<Crossing> crossings;
    thread_local std::vector<std::optional<Interval>> leaves;
    crossings.clear();
    leaves.assign(solids_.size(), std::nullopt);

    Collector c;
    rtcInitIntersectContext(&c.context);
    c.context.filter = collect_triangle;
    c.solids = &solids_;
    c.geometry_leaf = &embree_->geometry_leaf;
    c.o = ray.origin, c.d = ray.dir;
    c.crossings = &crossings;
    c.analytic = &leaves;

    RTCRayHit rh = embree_ray(ray);
    rtcIntersect1(embree_->scene, &c.context, &rh);

    // Each mesh is convex: it spans from its first entry to its last exit along the ray. A
    // mesh whose only crossings are exits contains the ray's origin.
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
        return a.leaf != b.leaf ? a.leaf < b.leaf : a.t < b.t;
    });
    for (size_t i = 0; i < crossings.size();) {
        const int leaf = crossings[i].leaf;
        std::optional<Boundary> enter, exit;
        for (; i < crossings.size() && crossings[i].leaf == leaf; ++i) {
            const Crossing& x = crossings[i];
            const Boundary b{x.t, x.normal, leaf};
            if (glm::dot(x.normal, ray.dir) < 0.0) {
                if (!enter) enter = b;
            } else {
                exit = b;
            }
        }
        if (!enter) enter = Boundary{-kInf, {}, -1};
        if (!exit) exit = *enter; // a touch at a vertex or edge: an empty-width interval
        if (enter->t <= exit->t) leaves[size_t(leaf)] = Interval{*enter, *exit};
    }

    // Closed forms give the whole line: keep the t >= 0 part, in the meshes' convention.
    for (auto& leaf : leaves) {
        if (!leaf) continue;
        if (leaf->exit.t < 0.0)
            leaf.reset();
        else if (leaf->enter.t < 0.0)
            leaf->enter = Boundary{-kInf, {}, -1};
    }
    IntervalList all;
    for (int root : roots_) all = combine(all, evaluate(root, leaves), BoolOp::Union);
    return all;
}

RefHit EmbreeTracer::trace(const RayD& ray) const {
    return csg_free_ ? first_hit(ray) : crossing_hit(ray);
}

RefHit EmbreeTracer::crossing_hit(const RayD& ray) const {
    for (const Interval& i : intervals(ray)) {
        if (i.exit.t < 0.0) continue;
        RefHit h;
        h.hit = true;
        if (i.enter.t >= 0.0) {
            h.t = i.enter.t, h.normal = i.enter.normal, h.leaf = i.enter.leaf;
        } else { // the origin is inside: the marcher also hits at t = 0
            h.t = 0.0, h.normal = -ray.dir, h.leaf = i.exit.leaf;
        }
        return h;
    }
    return {};
}

RefHit EmbreeTracer::first_hit(const RayD& ray) const {
    std::optional<Interval> nearest;
    Collector c;
    rtcInitIntersectContext(&c.context); // no filter: Embree keeps the closest triangle
    c.solids = &solids_;
    c.geometry_leaf = &embree_->geometry_leaf;
    c.o = ray.origin, c.d = ray.dir;
    c.first_hit = true;
    c.nearest = &nearest;

    RTCRayHit rh = embree_ray(ray);
    rtcIntersect1(embree_->scene, &c.context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};

    RefHit h;
    h.hit = true;
    h.leaf = embree_->geometry_leaf[rh.hit.geomID];
    const Solid& s = solids_[size_t(h.leaf)];
    if (s.kind == Solid::Kind::Mesh) { // recomputed in double, as in the CSG path
        h.normal = s.face_normals[rh.hit.primID];
        // An exit face first: the origin is inside, or the ray grazes an edge where entry
        // and exit coincide. Rare; the crossing path sorts both out exactly.
        if (glm::dot(h.normal, ray.dir) >= 0.0) return crossing_hit(ray);
        h.t = triangle_t(s, int(rh.hit.primID), ray.origin, ray.dir);
    } else if (nearest->enter.t >= 0.0) {
        h.t = nearest->enter.t, h.normal = nearest->enter.normal;
    } else {
        h.t = 0.0, h.normal = -ray.dir;
    }
    return h;
}

} // namespace reference
