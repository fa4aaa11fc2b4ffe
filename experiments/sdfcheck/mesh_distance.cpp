#include "experiments/sdfcheck/mesh_distance.h"

#include "reference/common/closest_point_on_triangle.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sdfcheck {

using glm::dvec3;
using reference::closest_point_on_triangle;

struct MeshDistance::Impl {
    reference::Solid solid;
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct PointQueryState {
    const reference::Solid* solid;
    dvec3 p;
    double best2;
};

// Called by rtcPointQuery for every triangle whose bounds meet the query sphere: the exact
// distance in double from the solid's double vertices; the sphere shrinks to the best so far
// (with a margin for Embree's float bounds).
bool point_query_callback(RTCPointQueryFunctionArguments* args) {
    auto* q = static_cast<PointQueryState*>(args->userPtr);
    const glm::ivec3 t = q->solid->triangles[args->primID];
    const auto& v = q->solid->vertices;
    const dvec3 x = closest_point_on_triangle(q->p, v[size_t(t.x)], v[size_t(t.y)], v[size_t(t.z)]);
    const double d2 = glm::dot(x - q->p, x - q->p);
    if (d2 >= q->best2) return false;
    q->best2 = d2;
    const float r = float(std::sqrt(d2) * (1.0 + 1e-6) + 1e-7);
    if (r >= args->query->radius) return false;
    args->query->radius = r;
    return true;
}

} // namespace

MeshDistance::MeshDistance(reference::Solid solid) {
    auto impl = std::make_shared<Impl>();
    impl->solid = std::move(solid);
    const auto& s = impl->solid;
    if (s.triangles.empty()) throw std::invalid_argument("MeshDistance: no triangles");
    impl->device = rtcNewDevice(nullptr); // "threads=1" would cap every TBB loop at one thread
    if (!impl->device) throw std::runtime_error("MeshDistance: rtcNewDevice failed");
    impl->scene = rtcNewScene(impl->device);
    RTCGeometry g = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), s.vertices.size()));
    for (size_t i = 0; i < s.vertices.size(); ++i)
        for (int a = 0; a < 3; ++a) vb[3 * i + size_t(a)] = float(s.vertices[i][a]);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), s.triangles.size()));
    for (size_t i = 0; i < s.triangles.size(); ++i)
        for (int a = 0; a < 3; ++a) ib[3 * i + size_t(a)] = unsigned(s.triangles[i][a]);
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl->scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(impl->scene);
    if (rtcGetDeviceError(impl->device) != RTC_ERROR_NONE)
        throw std::runtime_error("MeshDistance: Embree scene build failed");
    impl_ = std::move(impl);
}

double MeshDistance::operator()(dvec3 p) const {
    PointQueryState st{&impl_->solid, p, kInf};
    RTCPointQuery q;
    q.x = float(p.x), q.y = float(p.y), q.z = float(p.z);
    q.time = 0.0f;
    q.radius = std::numeric_limits<float>::infinity();
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    rtcPointQuery(impl_->scene, &q, &ctx, point_query_callback, &st);
    return std::sqrt(st.best2);
}

double MeshDistance::brute_force(dvec3 p) const {
    const auto& s = impl_->solid;
    double best2 = kInf;
    for (const auto& t : s.triangles) {
        const dvec3 x = closest_point_on_triangle(p, s.vertices[size_t(t.x)],
                                                  s.vertices[size_t(t.y)], s.vertices[size_t(t.z)]);
        best2 = std::min(best2, glm::dot(x - p, x - p));
    }
    return std::sqrt(best2);
}

double MeshDistance::signed_distance(dvec3 p) const {
    const double d = (*this)(p);
    return reference::contains(impl_->solid, p) ? -d : d;
}

} // namespace sdfcheck
