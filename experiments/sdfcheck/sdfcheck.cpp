#include "experiments/sdfcheck/sdfcheck.h"

#include "marcher/csg.h"
#include "marcher/sdf.h"
#include "marcher/sdf_procedural.h"

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace sdfcheck {
namespace {

using glm::dvec3;
using glm::vec3;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Counter-based randomness: each coordinate of each attempt of each sample is a hash of
// (seed, case, sample, attempt, axis), so the points do not depend on the thread count.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}
double uniform01(std::uint64_t seed, std::uint64_t key, std::uint64_t i, std::uint64_t j,
                 std::uint64_t axis) {
    const std::uint64_t h = mix(seed ^ mix(key ^ mix(i ^ mix(j * 4 + axis))));
    return double(h >> 11) * 0x1p-53;
}
std::uint64_t fnv1a(const std::string& s) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char ch : s) h = (h ^ ch) * 0x100000001b3ULL;
    return h;
}

// Points (float, as the SDF takes them) uniform in the shell |shell_distance| <= o.shell.
std::vector<vec3> sample_shell(const Case& c, const Options& o, int n) {
    const auto& shell = c.shell_distance ? c.shell_distance : c.truth;
    const std::uint64_t key = fnv1a(c.name + "|" + c.parameters);
    std::vector<vec3> pts(size_t(std::max(n, 0)));
    tbb::parallel_for(0, n, [&](int i) {
        for (std::uint64_t j = 0; j < 100000; ++j) {
            dvec3 u;
            for (int a = 0; a < 3; ++a) u[a] = uniform01(o.seed, key, std::uint64_t(i), j, a);
            const vec3 p(c.lo + u * (c.hi - c.lo));
            if (std::abs(shell(dvec3(p))) <= o.shell) {
                pts[size_t(i)] = p;
                return;
            }
        }
        throw std::runtime_error("sdfcheck: no shell point found for " + c.name);
    });
    return pts;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class... T>
std::string fmt(const char* f, T... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, f, args...);
    return buf;
}
std::string fmt3(dvec3 v) {
    return fmt("(%g, %g, %g)", v.x, v.y, v.z);
}

// --- Closed-form truths ---

double segment_distance_2d(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
}

// Capped cylinder (axis y, radius r, |y| <= h/2): in the meridian half-plane (rho, y) the
// surface is the polyline (0, H) - (r, H) - (r, -H) - (0, -H).
double capped_cylinder_truth(dvec3 p, double r, double height) {
    const double H = 0.5 * height, rho = std::hypot(p.x, p.z);
    const glm::dvec2 q(rho, p.y);
    const double d =
        std::min({segment_distance_2d(q, {0, H}, {r, H}), segment_distance_2d(q, {r, H}, {r, -H}),
                  segment_distance_2d(q, {r, -H}, {0, -H})});
    return rho <= r && std::abs(p.y) <= H ? -d : d;
}

} // namespace

const char* to_string(Claim c) {
    switch (c) {
    case Claim::Exact:
        return "exact";
    case Claim::Bound:
        return "bound";
    default:
        return "-";
    }
}
const char* to_string(Verdict v) {
    switch (v) {
    case Verdict::Exact:
        return "exact";
    case Verdict::Bound:
        return "bound";
    default:
        return "violation";
    }
}

// --- Embree closest-point query on a mesh ---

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

dvec3 closest_point_on_triangle(dvec3 p, dvec3 a, dvec3 b, dvec3 c) {
    const dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
    const dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

// --- Hard CSG of a box and a sphere, exactly ---

double box_sphere_csg_distance(dvec3 p, dvec3 b, dvec3 c, double r, CsgOp op) {
    const double tol = 1e-12 * (1.0 + r + glm::length(b) + glm::length(c));
    auto in_box = [&](dvec3 x) {
        return std::abs(x.x) <= b.x + tol && std::abs(x.y) <= b.y + tol &&
               std::abs(x.z) <= b.z + tol;
    };
    auto in_box_interior = [&](dvec3 x) {
        return std::abs(x.x) < b.x - tol && std::abs(x.y) < b.y - tol && std::abs(x.z) < b.z - tol;
    };
    auto in_ball = [&](dvec3 x) { return glm::length(x - c) <= r + tol; };
    auto in_ball_interior = [&](dvec3 x) { return glm::length(x - c) < r - tol; };
    // Which parts of each surface bound the result: the box's outside the ball (union,
    // difference) or inside it (intersection); the sphere's outside the box (union) or inside
    // it (intersection, difference).
    auto box_part_kept = [&](dvec3 x) {
        return op == CsgOp::Intersection ? in_ball(x) : !in_ball_interior(x);
    };
    auto sphere_part_kept = [&](dvec3 x) {
        return op == CsgOp::Union ? !in_box_interior(x) : in_box(x);
    };
    double best2 = kInf;
    auto consider = [&](dvec3 x) { best2 = std::min(best2, glm::dot(x - p, x - p)); };

    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        for (double s : {-1.0, 1.0}) {
            // Face x_i = s b_i: the foot point.
            dvec3 x = p;
            x[i] = s * b[i];
            if (std::abs(x[j]) <= b[j] && std::abs(x[k]) <= b[k] && box_part_kept(x)) consider(x);
            // The circle where the sphere cuts the face plane: its point nearest p.
            const double off = s * b[i] - c[i];
            if (std::abs(off) < r) {
                const double rho = std::sqrt(r * r - off * off);
                dvec3 cc = c;
                cc[i] = s * b[i];
                const dvec3 v = x - cc;
                const double len = glm::length(v);
                if (len > 0.0) {
                    const dvec3 y = cc + (rho / len) * v;
                    if (std::abs(y[j]) <= b[j] + tol && std::abs(y[k]) <= b[k] + tol) consider(y);
                }
            }
        }
        // The four edges along axis i: clamped foot point, corners, sphere crossings.
        for (double sj : {-1.0, 1.0})
            for (double sk : {-1.0, 1.0}) {
                dvec3 x(0.0);
                x[j] = sj * b[j], x[k] = sk * b[k];
                x[i] = std::clamp(p[i], -b[i], b[i]);
                if (box_part_kept(x)) consider(x);
                for (double si : {-1.0, 1.0}) {
                    x[i] = si * b[i];
                    if (box_part_kept(x)) consider(x);
                }
                const double q =
                    r * r - (x[j] - c[j]) * (x[j] - c[j]) - (x[k] - c[k]) * (x[k] - c[k]);
                if (q >= 0.0)
                    for (double si : {-1.0, 1.0}) {
                        x[i] = c[i] + si * std::sqrt(q);
                        if (std::abs(x[i]) <= b[i] + tol) consider(x);
                    }
            }
    }
    // The sphere: the radial point.
    const dvec3 v = p - c;
    if (const double len = glm::length(v); len > 0.0) {
        const dvec3 y = c + (r / len) * v;
        if (sphere_part_kept(y)) consider(y);
    }
    const double d = std::sqrt(best2);
    const bool a_in = in_box(p), b_in = in_ball(p);
    const bool inside = op == CsgOp::Union          ? a_in || b_in
                        : op == CsgOp::Intersection ? a_in && b_in
                                                    : a_in && !in_ball_interior(p);
    return inside ? -d : d;
}

// --- Numeric distance to a zero set ---

ZeroSetDistance::ZeroSetDistance(std::function<float(vec3)> f, dvec3 lo, dvec3 hi, double h)
    : f_(std::move(f)), h_(h), cell_(4.0 * h), lo_(lo - 2.0 * h) {
    const dvec3 top = hi + 2.0 * h;
    const glm::ivec3 n = glm::ivec3(glm::ceil((top - lo_) / h)) + 1;
    const auto at = [&](int i, int j, int k) { return lo_ + h * dvec3(i, j, k); };
    std::vector<float> val(size_t(n.x) * size_t(n.y) * size_t(n.z));
    const auto idx = [&](int i, int j, int k) {
        return (size_t(i) * size_t(n.y) + size_t(j)) * size_t(n.z) + size_t(k);
    };
    tbb::parallel_for(0, n.x, [&](int i) {
        for (int j = 0; j < n.y; ++j)
            for (int k = 0; k < n.z; ++k) val[idx(i, j, k)] = f_(vec3(at(i, j, k)));
    });
    // Every grid edge with a sign change: bisect to the zero (points are float, as in f).
    std::vector<std::vector<dvec3>> slabs(size_t(n.x));
    tbb::parallel_for(0, n.x, [&](int i) {
        auto& out = slabs[size_t(i)];
        for (int j = 0; j < n.y; ++j)
            for (int k = 0; k < n.z; ++k) {
                const float v0 = val[idx(i, j, k)];
                const glm::ivec3 nb[3] = {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}};
                for (const auto& q : nb) {
                    if (q.x >= n.x || q.y >= n.y || q.z >= n.z) continue;
                    const float v1 = val[idx(q.x, q.y, q.z)];
                    if ((v0 < 0.0f) == (v1 < 0.0f)) continue;
                    dvec3 a = at(i, j, k), b = at(q.x, q.y, q.z);
                    const bool a_neg = v0 < 0.0f;
                    for (int it = 0; it < 40; ++it) {
                        const dvec3 m = 0.5 * (a + b);
                        ((f_(vec3(m)) < 0.0f) == a_neg ? a : b) = m;
                    }
                    out.push_back(0.5 * (a + b));
                }
            }
    });
    std::vector<dvec3> all;
    for (auto& s : slabs) all.insert(all.end(), s.begin(), s.end());
    // Bucket by cell (counting sort): a uniform grid for nearest-seed lookups.
    dims_ = glm::ivec3(glm::ceil((top - lo_) / cell_)) + 1;
    const size_t cells = size_t(dims_.x) * size_t(dims_.y) * size_t(dims_.z);
    auto cell_of = [&](dvec3 x) {
        const glm::ivec3 c =
            glm::clamp(glm::ivec3(glm::floor((x - lo_) / cell_)), glm::ivec3(0), dims_ - 1);
        return (size_t(c.x) * size_t(dims_.y) + size_t(c.y)) * size_t(dims_.z) + size_t(c.z);
    };
    starts_.assign(cells + 1, 0);
    for (const auto& x : all) ++starts_[cell_of(x) + 1];
    for (size_t i = 0; i < cells; ++i) starts_[i + 1] += starts_[i];
    seeds_.resize(all.size());
    std::vector<std::uint32_t> fill(starts_.begin(), starts_.end() - 1);
    for (const auto& x : all) seeds_[fill[cell_of(x)]++] = x;
}

namespace {

// Golden-section minimisation of g on [a, b]; exact for any unimodal g, kinks included.
template <class G>
double golden_min(G&& g, double a, double b, double tol, double& arg) {
    constexpr double kR = 0.6180339887498949;
    double x1 = b - kR * (b - a), x2 = a + kR * (b - a);
    double f1 = g(x1), f2 = g(x2);
    while (b - a > tol) {
        if (f1 <= f2) {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - kR * (b - a), f1 = g(x1);
        } else {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + kR * (b - a), f2 = g(x2);
        }
    }
    arg = f1 <= f2 ? x1 : x2;
    return std::min(f1, f2);
}

// A scan of 9 points and a hint, then golden sections within one scan spacing of the best:
// robust to plateaus (rays that miss) and jumps (occlusion boundaries), where plain golden
// sections would pick a side at random; the hint (the previous minimum) keeps track of a thin
// basin that the scan may step over.
template <class G>
double scan_golden_min(G&& g, double a, double b, double tol, double hint, double& arg) {
    constexpr int n = 9;
    double best = g(std::clamp(hint, a, b));
    arg = std::clamp(hint, a, b);
    for (int i = 0; i < n; ++i) {
        const double x = a + (b - a) * i / (n - 1), v = g(x);
        if (v < best) best = v, arg = x;
    }
    const double spacing = (b - a) / (n - 1);
    const double lo = std::max(arg - spacing, a), hi = std::min(arg + spacing, b);
    double garg;
    if (const double gv = golden_min(g, lo, hi, tol, garg); gv < best) best = gv, arg = garg;
    return best;
}

void tangent_basis(dvec3 w, dvec3& e1, dvec3& e2) {
    const dvec3 a = std::abs(w.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    e1 = glm::normalize(glm::cross(w, a)), e2 = glm::cross(w, e1);
}

// The zero set seen from p along rays: every distance returned is that of a point across it.
struct Probe {
    const std::function<float(vec3)>& f;
    dvec3 p;
    double sp; // sign of f(p)

    double g(double t, dvec3 u) const { return sp * double(f(vec3(p + t * u))); }
    bool across(double t, dvec3 u) const { return g(t, u) <= 0.0; }

    // A zero on the ray along v in (0, cap], the first one beyond min(guess, cap) if the ray is
    // not across there: the scan steps away from it geometrically (dense near the guess, where
    // near a crease a ray may cross only a thin sliver of the solid). Bracketed, then Illinois
    // (regula falsi with halving), returning the across end; cap when none is found.
    double hit(dvec3 v, double cap, double guess) const {
        const double t0 = std::min(guess, cap);
        double lo = 0.0, hi = t0;
        if (across(t0, v)) {
            for (double s = 1e-7 * t0; s < t0; s *= 2.0) {
                if (!across(t0 - s, v)) {
                    lo = t0 - s;
                    break;
                }
                hi = t0 - s;
            }
        } else {
            lo = t0;
            for (double s = 1e-7 * t0;; s *= 2.0) {
                const double t = std::min(t0 + s, cap);
                if (across(t, v)) {
                    hi = t;
                    break;
                }
                lo = t;
                if (t >= cap) return cap;
            }
        }
        double glo = g(lo, v), ghi = g(hi, v);
        int side = 0;
        for (int it = 0; it < 80 && hi - lo > 1e-13 * (1.0 + hi) && ghi < 0.0; ++it) {
            double t = hi - ghi * (hi - lo) / (ghi - glo);
            if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
            const double gt = g(t, v);
            if (gt <= 0.0) {
                hi = t, ghi = gt;
                if (side == -1) glo *= 0.5;
                side = -1;
            } else {
                lo = t, glo = gt;
                if (side == 1) ghi *= 0.5;
                side = 1;
            }
        }
        return hi;
    }

    // Compass search over ray directions from a seed: fast on smooth parts of the zero set.
    // Returns the distance (inf if the seed is unusable) and the direction u.
    double compass(dvec3 x0, double h, dvec3& u) const {
        double best = glm::length(x0 - p);
        if (best == 0.0) return 0.0;
        u = (x0 - p) / best;
        for (double step = 1e-9; !across(best, u); step *= 2.0) {
            if (step > 4.0 * h) return kInf;
            best += step;
        }
        double theta = std::clamp(2.0 * h / best, 1e-4, 0.5), rot = 0.0;
        constexpr int kDirs = 8;
        for (int iter = 0; iter < 400 && theta > 1e-6; ++iter) {
            dvec3 e1, e2;
            tangent_basis(u, e1, e2);
            double bt = best;
            dvec3 bu = u;
            for (int k = 0; k < kDirs; ++k) {
                const double phi = rot + 2.0 * M_PI * k / kDirs;
                const dvec3 u2 =
                    glm::normalize(u + theta * (std::cos(phi) * e1 + std::sin(phi) * e2));
                const double t2 = hit(u2, best, best);
                if (t2 < bt) bt = t2, bu = u2;
            }
            if (bt < best) {
                best = bt, u = bu;
                theta = std::min(theta * 1.25, 0.5);
            } else {
                theta *= 0.5;
            }
            rot += 2.399963229728653; // golden angle: a fresh set of directions each round
        }
        return best;
    }

    // Whether the compass result sits where the distance is not smooth. At a smooth minimum
    // every direction rises quadratically (by ~t theta^2 / 2 = 5e-7 t at theta = 1e-3); at a
    // crease or an occlusion boundary some rise linearly.
    bool kinked(double t, dvec3 u) const {
        dvec3 e1, e2;
        tangent_basis(u, e1, e2);
        for (int k = 0; k < 8; ++k) {
            const double phi = 2.0 * M_PI * k / 8;
            const dvec3 v = glm::normalize(u + 1e-3 * (std::cos(phi) * e1 + std::sin(phi) * e2));
            if (hit(v, t * 1.01, t) - t > 2e-5 * t) return true;
        }
        return false;
    }

    // At a crease of the zero set the distance has a V-shaped valley in direction space, where
    // polling stalls. Nested golden sections over a window of directions find the minimum of
    // any such valley whatever its orientation: the inner search the valley floor on each
    // line, the outer one the lowest point along the floor. Each pass resolves its window to
    // 1e-4 of its size; the next one is 10 of those steps wide around the new minimum (4 times
    // wider if the minimum sat at the window's edge), down to ~1e-8 rad.
    double polish(double best, dvec3 u) const {
        double w = 0.08;
        for (int pass = 0; pass < 10 && w > 1e-6; ++pass) {
            const double tol = 1e-4 * w;
            dvec3 e1, e2;
            tangent_basis(u, e1, e2);
            const double cap = best * (1.0 + 2.0 * w) + 1e-9, guess = best;
            double bt = best;
            dvec3 bu = u;
            auto value = [&](double a, double b) {
                const dvec3 v = glm::normalize(u + a * e1 + b * e2);
                const double t = hit(v, cap, guess);
                if (t < bt) bt = t, bu = v;
                return t;
            };
            double arg_a = 0.0, hint_b = 0.0;
            scan_golden_min(
                [&](double a) {
                    return scan_golden_min([&](double b) { return value(a, b); }, -w, w, tol,
                                           hint_b, hint_b);
                },
                -w, w, tol, 0.0, arg_a);
            const double shift = glm::length(bu - u);
            best = bt, u = bu;
            w = shift < 0.5 * w ? 10.0 * tol : std::min(4.0 * w, 0.08);
        }
        return best;
    }
};

} // namespace

double ZeroSetDistance::operator()(dvec3 p) const {
    const float fp = f_(vec3(p));
    if (fp == 0.0f) return 0.0;
    const Probe probe{f_, p, fp > 0.0f ? 1.0 : -1.0};
    // Nearest seeds: scan cube rings of cells around p's cell; after ring R every unscanned
    // seed is farther than R cells, so ring R + 1 is needed while R cells < best + margin.
    const glm::ivec3 pc = glm::ivec3(glm::floor((p - lo_) / cell_));
    const double margin = 2.0 * h_;
    const int max_ring =
        std::max({dims_.x, dims_.y, dims_.z}) + std::abs(pc.x) + std::abs(pc.y) + std::abs(pc.z);
    double best = kInf;
    std::vector<std::pair<double, std::uint32_t>> near;
    for (int R = 0; R <= max_ring && (R - 1) * cell_ < best + margin; ++R) {
        for (int dx = -R; dx <= R; ++dx)
            for (int dy = -R; dy <= R; ++dy)
                for (int dz = -R; dz <= R; ++dz) {
                    if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != R) continue;
                    const glm::ivec3 c = pc + glm::ivec3(dx, dy, dz);
                    if (glm::any(glm::lessThan(c, glm::ivec3(0))) ||
                        glm::any(glm::greaterThanEqual(c, dims_)))
                        continue;
                    const size_t ci =
                        (size_t(c.x) * size_t(dims_.y) + size_t(c.y)) * size_t(dims_.z) +
                        size_t(c.z);
                    for (std::uint32_t s = starts_[ci]; s < starts_[ci + 1]; ++s) {
                        const double d = glm::length(seeds_[s] - p);
                        if (d > best + margin) continue;
                        best = std::min(best, d);
                        near.push_back({d, s});
                    }
                }
    }
    if (near.empty()) throw std::runtime_error("ZeroSetDistance: no zero-set seed near the point");
    std::sort(near.begin(), near.end());
    // One compass search per basin of the distance: per seed within `margin` of the nearest
    // that is a discrete local minimum (no nearer seed within 1.2 h, the seeds' spacing on the
    // surface), however close the basins (a box corner poking a little out of a sphere).
    struct Basin {
        double t;
        dvec3 u;
    };
    std::vector<std::uint32_t> minima;
    for (size_t i = 0; i < near.size() && near[i].first <= best + margin; ++i) {
        bool is_min = true;
        for (size_t j = 0; j < i && is_min; ++j)
            is_min = glm::length(seeds_[near[j].second] - seeds_[near[i].second]) >= 1.2 * h_;
        if (is_min) minima.push_back(near[i].second);
        if (minima.size() == 12) break;
    }
    std::vector<Basin> basins;
    for (std::uint32_t s : minima) {
        Basin b;
        b.t = probe.compass(seeds_[s], h_, b.u);
        if (b.t < kInf) basins.push_back(b);
    }
    if (basins.empty()) throw std::runtime_error("ZeroSetDistance: no seed could be refined");
    auto by_t = [](const Basin& a, const Basin& b) { return a.t < b.t; };
    std::sort(basins.begin(), basins.end(), by_t);
    // A feature thinner than the seed spacing next to another surface (a box edge poking
    // 0.003 out of a sphere) may have no seed of its own. On the sphere of the best distance
    // about p it shows as a dip of f: scan a fan of directions there; from each local minimum
    // of the scan other than the best basin's own, descend f on that sphere; one that gets
    // across the zero set starts a new search, nearer than the best.
    {
        const Basin b0 = basins.front();
        dvec3 e1, e2;
        tangent_basis(b0.u, e1, e2);
        const double R = std::clamp(3.0 * h_ / b0.t, 0.02, 0.6);
        constexpr int n = 21;
        const double step = 2.0 * R / (n - 1);
        auto dir = [&](double a, double b) { return glm::normalize(b0.u + a * e1 + b * e2); };
        std::vector<double> gv(n * n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                gv[size_t(i * n + j)] = probe.g(b0.t, dir(-R + step * i, -R + step * j));
        std::vector<std::pair<double, glm::dvec2>> dips;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double v = gv[size_t(i * n + j)];
                bool is_min = !(i == n / 2 && j == n / 2);
                for (int di = -1; di <= 1 && is_min; ++di)
                    for (int dj = -1; dj <= 1 && is_min; ++dj) {
                        const int a = i + di, b = j + dj;
                        if ((di || dj) && a >= 0 && a < n && b >= 0 && b < n)
                            is_min = v < gv[size_t(a * n + b)];
                    }
                if (is_min) dips.push_back({v, glm::dvec2(-R + step * i, -R + step * j)});
            }
        std::sort(dips.begin(), dips.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        for (size_t k = 0; k < dips.size() && k < 3; ++k) {
            glm::dvec2 q = dips[k].second;
            double v = dips[k].first;
            for (double th = 0.5 * step; th > 1e-6 && v > 0.0;) {
                double bv = v;
                glm::dvec2 bq = q;
                for (int m = 0; m < 8; ++m) {
                    const glm::dvec2 q2 =
                        q + th * glm::dvec2(std::cos(M_PI * m / 4), std::sin(M_PI * m / 4));
                    const double v2 = probe.g(b0.t, dir(q2.x, q2.y));
                    if (v2 < bv) bv = v2, bq = q2;
                }
                if (bv < v)
                    v = bv, q = bq;
                else
                    th *= 0.5;
            }
            if (v > 0.0) continue;
            const dvec3 u = dir(q.x, q.y);
            Basin b;
            b.t = probe.compass(p + probe.hit(u, b0.t, b0.t) * u, h_, b.u);
            if (b.t < basins.front().t) basins.insert(basins.begin(), b);
        }
    }
    double t = basins.front().t;
    // A stalled compass search ends at most ~1e-3 t above its basin's minimum; those within
    // that of the best are polished, once per place (searches from seeds of one basin stall
    // along the same valley, within ~0.1 rad of each other).
    std::vector<dvec3> polished;
    for (const Basin& b : basins) {
        if (b.t > basins.front().t * (1.0 + 2e-3) + 1e-9) break;
        bool done = false;
        for (const auto& v : polished) done |= glm::length(v - b.u) < 0.2;
        if (done || !probe.kinked(b.t, b.u)) continue;
        polished.push_back(b.u);
        t = std::min(t, probe.polish(b.t, b.u));
    }
    return probe.sp * t;
}

// --- Measuring one case ---

Result check(const Case& c, const Options& o) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<vec3> pts = sample_shell(c, o, o.samples);
    const size_t n = pts.size();
    std::vector<double> truth(n), value(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        truth[i] = c.truth(dvec3(pts[i]));
        value[i] = double(c.sdf(pts[i]));
    });

    Result r;
    r.name = c.name, r.parameters = c.parameters, r.truth_method = c.truth_method;
    r.documented = c.documented;
    r.truth_error = c.truth_error;
    r.samples = int(n);
    r.max_over_abs = r.max_over_rel = -kInf;
    double sum_out = 0.0, sum_in = 0.0;
    int n_out = 0, n_in = 0;
    for (size_t i = 0; i < n; ++i) {
        const double s = truth[i], f = value[i];
        const double den = std::max(std::abs(s), o.rel_floor);
        (s >= 0.0 ? r.outside : r.inside) += 1;
        const double over = s >= 0.0 ? f - s : s - f;
        r.max_over_abs = std::max(r.max_over_abs, over);
        if (over / den > r.max_over_rel) r.max_over_rel = over / den, r.worst_point = pts[i];
        const double err = std::abs(f - s) / den;
        r.max_err_rel = std::max(r.max_err_rel, err);
        if (err > o.rel_tol && ((s > 0.0 && f < 0.0) || (s < 0.0 && f > 0.0))) ++r.sign_errors;
        if (s >= o.ratio_min) sum_out += f / s, ++n_out;
        if (s <= -o.ratio_min) sum_in += f / s, ++n_in;
    }
    r.mean_ratio = n_out ? sum_out / n_out : std::nan("");
    r.mean_ratio_inside = n_in ? sum_in / n_in : std::nan("");
    if (r.sign_errors > 0 || r.max_over_rel > o.rel_tol)
        r.verdict = Verdict::Violation;
    else if (r.max_err_rel <= o.rel_tol)
        r.verdict = Verdict::Exact;
    else
        r.verdict = Verdict::Bound;
    switch (c.documented) {
    case Claim::Exact:
        r.documented_ok = r.verdict == Verdict::Exact;
        break;
    case Claim::Bound:
        r.documented_ok = r.verdict != Verdict::Violation;
        break;
    default:
        r.documented_ok = true;
    }
    r.failed = c.documented != Claim::None && r.verdict == Verdict::Violation;
    r.seconds = seconds_since(t0);
    return r;
}

// --- The catalogue ---

namespace {

constexpr const char* kEmbree =
    "Embree rtcPointQuery on make_solid's exact mesh, closest point in double";

// The CSG operands: a box and a sphere that cuts three of its faces and contains one corner,
// so every stratum of the boundary (faces, edges, arcs, corners, edge crossings) occurs.
const dvec3 kCsgBox(0.5, 0.35, 0.3);
const dvec3 kCsgCentre(0.45, 0.25, 0.1);
constexpr double kCsgRadius = 0.4;
constexpr float kSmoothK = 0.15f;
constexpr double kZeroSetH = 0.01; // grid spacing of the zero-set seeds

dvec3 csg_lo(double shell) {
    return glm::min(-kCsgBox, kCsgCentre - kCsgRadius) - shell;
}
dvec3 csg_hi(double shell) {
    return glm::max(kCsgBox, kCsgCentre + kCsgRadius) + shell;
}

float hard_csg(vec3 p, CsgOp op) {
    const float a = marcher::sdBox(p, vec3(kCsgBox));
    const float b = marcher::sdSphere(p - vec3(kCsgCentre), float(kCsgRadius));
    switch (op) {
    case CsgOp::Union:
        return marcher::opUnion(a, b);
    case CsgOp::Intersection:
        return marcher::opIntersection(a, b);
    default:
        return marcher::opDifference(a, b);
    }
}
float smooth_csg(vec3 p, CsgOp op) {
    const float a = marcher::sdBox(p, vec3(kCsgBox));
    const float b = marcher::sdSphere(p - vec3(kCsgCentre), float(kCsgRadius));
    switch (op) {
    case CsgOp::Union:
        return marcher::opSmoothUnion(a, b, kSmoothK);
    case CsgOp::Intersection:
        return marcher::opSmoothIntersection(a, b, kSmoothK);
    default:
        return marcher::opSmoothDifference(a, b, kSmoothK);
    }
}
const char* op_name(CsgOp op) {
    return op == CsgOp::Union ? "Union" : op == CsgOp::Intersection ? "Intersection" : "Difference";
}
std::string csg_parameters() {
    return "box b = " + fmt3(kCsgBox) + "; sphere c = " + fmt3(kCsgCentre) +
           fmt(", r = %g", kCsgRadius);
}

// The paper's triangular prism (2.2.3): q = |p - C|,
// d = max(q_z - H_y, max(q_x * 0.866 + p_y / 2, -p_y) - H_x / 2), i.e. Inigo Quilez's bound
// with world p mixed in. In Quilez's convention H_x = 2/3 of the altitude, H_y = length / 2.
float paper_tri_prism(vec3 p, vec3 centre, float height, float length, float cos30) {
    const vec3 q = glm::abs(p - centre);
    const float hx = 2.0f * height / 3.0f, hy = 0.5f * length;
    return glm::max(q.z - hy, glm::max(q.x * cos30 + p.y * 0.5f, -p.y) - hx * 0.5f);
}

Case mesh_case(std::string name, std::string params, const scene::Shape& shape,
               std::function<float(vec3)> sdf, double shell, dvec3 translate = dvec3(0.0)) {
    reference::SimilarityD xf;
    xf.translate = translate;
    const reference::Solid solid = reference::make_solid(shape, xf);
    auto mesh = std::make_shared<MeshDistance>(solid);
    dvec3 lo(kInf), hi(-kInf);
    for (const auto& v : solid.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    Case c;
    c.name = std::move(name), c.parameters = std::move(params), c.truth_method = kEmbree;
    c.sdf = std::move(sdf);
    c.truth = [mesh](dvec3 p) { return mesh->signed_distance(p); };
    c.lo = lo - shell, c.hi = hi + shell;
    c.truth_error = 1e-12;
    return c;
}

std::vector<Case> primitive_cases(const Options& o) {
    const double sh = o.shell;
    std::vector<Case> cases;
    {
        const float r = 0.5f;
        Case c;
        c.name = "sdSphere", c.parameters = fmt("r = %g", r);
        c.truth_method = "closed form: |p| - r";
        c.sdf = [r](vec3 p) { return marcher::sdSphere(p, r); };
        c.truth = [r](dvec3 p) { return glm::length(p) - double(r); };
        c.lo = dvec3(-r - sh), c.hi = dvec3(r + sh);
        cases.push_back(c);
    }
    {
        const vec3 b(0.5f, 0.35f, 0.25f);
        cases.push_back(mesh_case(
            "sdBox", "b = " + fmt3(b), scene::Box{b}, [b](vec3 p) { return marcher::sdBox(p, b); },
            sh));
    }
    {
        const float h = 0.9f, len = 0.8f;
        cases.push_back(mesh_case(
            "sdTriPrism", fmt("height = %g, length = %g", h, len), scene::TriangularPrism{h, len},
            [h, len](vec3 p) { return marcher::sdTriPrism(p, h, len); }, sh));
    }
    {
        const float r = 0.35f, h = 0.8f;
        Case c;
        c.name = "sdCappedCylinder", c.parameters = fmt("r = %g, height = %g", r, h);
        c.truth_method = "closed form: distance to the meridian polyline (3 segments)";
        c.sdf = [r, h](vec3 p) { return marcher::sdCappedCylinder(p, r, h); };
        c.truth = [r, h](dvec3 p) { return capped_cylinder_truth(p, r, h); };
        c.lo = -dvec3(r, 0.5 * h, r) - sh, c.hi = dvec3(r, 0.5 * h, r) + sh;
        cases.push_back(c);
    }
    {
        const float base = 0.9f, h = 0.7f;
        cases.push_back(mesh_case(
            "sdPyramid", fmt("base = %g, height = %g", base, h), scene::Pyramid{base, h},
            [base, h](vec3 p) { return marcher::sdPyramid(p, base, h); }, sh));
    }
    {
        const float r = 0.4f;
        Case c;
        c.name = "sdInfiniteCylinder", c.parameters = fmt("r = %g (sampled |y| <= 0.8)", r);
        c.truth_method = "closed form: hypot(x, z) - r";
        c.sdf = [r](vec3 p) { return marcher::sdInfiniteCylinder(p, r); };
        c.truth = [r](dvec3 p) { return std::hypot(p.x, p.z) - double(r); };
        c.lo = dvec3(-r - sh, -0.8, -r - sh), c.hi = dvec3(r + sh, 0.8, r + sh);
        cases.push_back(c);
    }
    {
        const vec3 n = glm::normalize(vec3(0.3f, 1.0f, -0.2f));
        const float off = 0.1f;
        Case c;
        c.name = "sdPlane", c.parameters = "n = " + fmt3(n) + fmt(", offset = %g", off);
        c.truth_method = "closed form: (n.p - offset) / |n| (sampled in [-0.8, 0.8]^3)";
        c.sdf = [n, off](vec3 p) { return marcher::sdPlane(p, n, off); };
        c.truth = [n, off](dvec3 p) {
            const dvec3 nd(n);
            return (glm::dot(p, nd) - double(off)) / glm::length(nd);
        };
        c.lo = dvec3(-0.8), c.hi = dvec3(0.8);
        cases.push_back(c);
    }
    {
        // udTriangle (sdf.h, used by sdPyramid): unsigned, so the truth is too.
        const vec3 a(-0.4f, -0.2f, 0.1f), b(0.5f, -0.1f, -0.2f), t(0.0f, 0.45f, 0.3f);
        reference::Solid tri;
        tri.vertices = {dvec3(a), dvec3(b), dvec3(t)};
        tri.triangles = {{0, 1, 2}};
        auto mesh = std::make_shared<MeshDistance>(tri);
        Case c;
        c.name = "udTriangle",
        c.parameters = "a = " + fmt3(a) + ", b = " + fmt3(b) + ", c = " + fmt3(t);
        c.truth_method = "Embree rtcPointQuery on the triangle, closest point in double";
        c.sdf = [a, b, t](vec3 p) { return marcher::udTriangle(p, a, b, t); };
        c.truth = [mesh](dvec3 p) { return (*mesh)(p); };
        c.lo = dvec3(glm::min(a, glm::min(b, t))) - sh;
        c.hi = dvec3(glm::max(a, glm::max(b, t))) + sh;
        cases.push_back(c);
    }
    return cases;
}

Case hard_csg_case(CsgOp op, const Options& o) {
    Case c;
    c.name = std::string("op") + op_name(op) + "(box, sphere)";
    c.parameters = csg_parameters();
    c.truth_method = "exact: critical points of the distance on the boundary strata";
    c.documented = Claim::Bound;
    c.sdf = [op](vec3 p) { return hard_csg(p, op); };
    c.truth = [op](dvec3 p) {
        return box_sphere_csg_distance(p, kCsgBox, kCsgCentre, kCsgRadius, op);
    };
    c.lo = csg_lo(o.shell), c.hi = csg_hi(o.shell);
    return c;
}

Case smooth_csg_case(CsgOp op, const Options& o) {
    Case c;
    c.name = std::string("opSmooth") + op_name(op) + "(box, sphere)";
    c.parameters = csg_parameters() + fmt(", k = %g", kSmoothK);
    c.truth_method = fmt("numeric distance to the function's zero set (ZeroSetDistance: grid "
                         "seeds h = %g, compass and nested golden-section searches over ray "
                         "directions, regula falsi on each ray); shell points taken about the "
                         "hard operation's surface",
                         kZeroSetH);
    c.documented = Claim::Bound;
    c.sdf = [op](vec3 p) { return smooth_csg(p, op); };
    c.lo = csg_lo(o.shell), c.hi = csg_hi(o.shell);
    auto zs = std::make_shared<ZeroSetDistance>([op](vec3 p) { return smooth_csg(p, op); }, c.lo,
                                                c.hi, kZeroSetH);
    c.truth = [zs](dvec3 p) { return (*zs)(p); };
    c.shell_distance = [op](dvec3 p) {
        return box_sphere_csg_distance(p, kCsgBox, kCsgCentre, kCsgRadius, op);
    };
    return c;
}

// The perturbed sphere as the marcher evaluates it (its raw value divided by the Lipschitz
// bound, the bounding sphere far away) against the distance to the raw function's zero set.
Case perturbed_sphere_case(const Options& o) {
    constexpr float r = 0.6f, c = 0.08f, f = 8.0f, phi = 0.3f;
    Case cs;
    cs.name = "perturbed sphere / L (compiled leaf)";
    cs.parameters = fmt("radius = %g, amplitude = %g", r, c) + fmt(", frequency = %g", f) +
                    fmt(", phase = %g", phi);
    cs.truth_method =
        fmt("numeric distance to the zero set of the raw displaced function (ZeroSetDistance, "
            "grid h = %g); shell points taken about the undisplaced sphere",
            kZeroSetH);
    cs.documented = Claim::Bound;
    const float inv_l = 1.0f / marcher::perturbed_sphere_lipschitz(c, f);
    cs.sdf = [=](vec3 p) {
        const float len = glm::length(p);
        return marcher::displaced_bound(len, r, c, marcher::sdPerturbedSphere(p, r, c, f, phi),
                                        inv_l);
    };
    const double reach = r + c + o.shell + 0.05;
    cs.lo = dvec3(-reach), cs.hi = dvec3(reach);
    auto zs = std::make_shared<ZeroSetDistance>(
        [=](vec3 p) { return marcher::sdPerturbedSphere(p, r, c, f, phi); }, cs.lo, cs.hi,
        kZeroSetH);
    cs.truth = [zs](dvec3 p) { return (*zs)(p); };
    cs.shell_distance = [=](dvec3 p) { return glm::length(p) - double(r); };
    return cs;
}

std::vector<Case> paper_cases(const Options& o) {
    const float h = 0.9f, len = 0.8f;
    std::vector<Case> cases;
    struct Variant {
        const char* name;
        vec3 centre;
        float cos30;
    };
    const Variant variants[] = {
        {"Quilez sdTriPrism bound (reference)", vec3(0.0f), 0.8660254f},
        {"paper prism formula, C = 0", vec3(0.0f), 0.866f},
        {"paper prism formula, C != 0", vec3(0.2f, 0.3f, -0.1f), 0.866f},
    };
    for (const auto& v : variants) {
        Case c = mesh_case(
            v.name,
            fmt("height = %g, length = %g, cos30 = %.7g", h, len, v.cos30) +
                ", C = " + fmt3(v.centre),
            scene::TriangularPrism{h, len},
            [v, h, len](vec3 p) { return paper_tri_prism(p, v.centre, h, len, v.cos30); }, o.shell,
            dvec3(v.centre));
        c.documented = Claim::None;
        cases.push_back(c);
    }
    return cases;
}

} // namespace

std::vector<Result> run_all(const Options& o) {
    std::vector<Result> out;
    for (const Case& c : primitive_cases(o)) out.push_back(check(c, o));
    const CsgOp ops[] = {CsgOp::Union, CsgOp::Intersection, CsgOp::Difference};
    for (CsgOp op : ops) out.push_back(check(hard_csg_case(op, o), o));

    // The numeric truth's accuracy: the same method on the hard operations, against the exact
    // truth, on a quarter of the sample count.
    double numeric_error = 0.0;
    if (o.truth_self_check) {
        for (CsgOp op : ops) {
            const Case hard = hard_csg_case(op, o);
            const ZeroSetDistance zs(hard.sdf, hard.lo, hard.hi, kZeroSetH);
            const std::vector<vec3> pts = sample_shell(hard, o, std::max(o.samples / 4, 1));
            std::vector<double> err(pts.size());
            tbb::parallel_for(size_t(0), pts.size(), [&](size_t i) {
                err[i] = std::abs(zs(dvec3(pts[i])) - hard.truth(dvec3(pts[i])));
            });
            for (double e : err) numeric_error = std::max(numeric_error, e);
        }
    }
    for (CsgOp op : ops) {
        Case c = smooth_csg_case(op, o);
        c.truth_error = o.truth_self_check ? numeric_error : std::nan("");
        out.push_back(check(c, o));
    }
    {
        Case c = perturbed_sphere_case(o);
        c.truth_error = o.truth_self_check ? numeric_error : std::nan("");
        out.push_back(check(c, o));
    }
    if (o.paper_formulas)
        for (const Case& c : paper_cases(o)) out.push_back(check(c, o));
    return out;
}

// --- Report ---

std::string to_markdown(const std::vector<Result>& results, const Provenance& p) {
    const Options& o = p.options;
    std::string md = "# sdfcheck: the marcher's distance functions against true distances\n\n";
    md += "Generated by `marchlab sdfcheck`; do not edit by hand.\n\n";
    md += "- command: `" + p.command + "`\n";
    md += "- build: `" + p.build + "`\n";
    md += "- host: " + p.host + "\n";
    md += fmt("- parameters: samples = %d per function, shell |true distance| <= %g, ", o.samples,
              o.shell) +
          "seed = " + std::to_string(o.seed) + ", " +
          fmt("tolerance %g relative to max(|true|, %g), ", o.rel_tol, o.rel_floor) +
          fmt("ratios over |true| >= %g\n", o.ratio_min);
    md += fmt("- time: %.1f s\n\n", p.seconds);

    int failed = 0, mismatched = 0;
    for (const auto& r : results) failed += r.failed, mismatched += !r.documented_ok;
    md += failed ? fmt("**%d function(s) documented exact or bound over-estimate the distance.**",
                       failed)
                 : std::string("No function documented exact or bound over-estimates the "
                               "distance.");
    md += mismatched ? fmt(" %d verdict(s) differ from the documented class.\n\n", mismatched)
                     : std::string(" Every verdict matches the documented class.\n\n");

    auto ratio = [](double v) { return std::isnan(v) ? std::string("-") : fmt("%.6f", v); };
    md += "| function | documented | verdict | matches | samples (out/in) | max over-estimate "
          "| max over-estimate (rel) | max \\|error\\| (rel) | mean SDF/true outside | mean "
          "SDF/true inside | sign errors | truth error |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : results) {
        md += "| `" + r.name + "` | " + to_string(r.documented) + " | " + to_string(r.verdict) +
              " | " +
              (r.documented == Claim::None ? "n/a"
               : r.documented_ok           ? "yes"
                                           : "**NO**") +
              fmt(" | %d (%d/%d)", r.samples, r.outside, r.inside) +
              fmt(" | %.3g | %.3g | %.3g", r.max_over_abs, r.max_over_rel, r.max_err_rel) + " | " +
              ratio(r.mean_ratio) + " | " + ratio(r.mean_ratio_inside) +
              fmt(" | %d | %.1e |\n", r.sign_errors, r.truth_error);
    }
    md += "\n## Functions, parameters and truths\n\n";
    for (const auto& r : results) {
        md += "- `" + r.name + "` (" + r.parameters + "): " + r.truth_method;
        if (r.verdict == Verdict::Violation)
            md += "; worst over-estimate at p = " + fmt3(r.worst_point);
        md += "\n";
    }
    md += R"(
## Definitions

- Points are uniform in the shell |true distance| <= shell around the surface (inside and
  outside), drawn by a counter-based hash of (seed, function, sample), so they do not depend on
  the thread count. The SDF is evaluated in float as the marcher does; the truth in double at
  the same float point.
- Over-estimate = SDF - true outside, |SDF| - |true| inside; positive values let sphere
  tracing step through the surface. Relative values divide by max(|true|, floor): float
  rounding of coordinates of order 1 is ~1e-7, which would otherwise dominate near the surface.
- Verdict: exact if |SDF - true| <= tolerance everywhere; bound if SDF never over-estimates by
  more than the tolerance (and has the right sign); else violation. A documented bound that
  comes out exact is consistent; a documented exact function that comes out bound is not.
- Truths: polyhedra by Embree's closest-point query (rtcPointQuery) on the exact mesh from
  reference/embree (closest point per triangle in double), quadrics and the plane in closed
  form, hard CSG exactly by enumerating the critical points of the distance on the boundary
  strata (faces, edges, the circles where the sphere cuts the face planes, corners, edge-sphere
  crossings; no tessellation), smooth CSG numerically on the function's own zero set. The
  numeric truth's error is measured by running it on the hard operations against the exact
  truth (truth error column); it can only over-state the distance.
- Rows documented "-" are the paper's formulas (errata in shared/DESIGN.md), not marcher code:
  they are reported for the record and never fail the check.
)";
    return md;
}

} // namespace sdfcheck
