#include "experiments/sdfcheck/csg_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sdfcheck {

using glm::dvec3;
constexpr double kInf = std::numeric_limits<double>::infinity();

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

} // namespace sdfcheck
