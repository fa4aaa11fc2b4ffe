// Signed distance functions of the primitives, in their local frame (centred at the origin,
// y up), in the naming of hg_sdf and Inigo Quilez. Negative inside.
//
// "Exact" means the value is the Euclidean distance to the surface, inside and outside; such a
// function has Lipschitz constant 1 and |grad| = 1 almost everywhere. All primitives here are
// exact. The paper's prism and pyramid formulas are garbled (shared/DESIGN.md, errata); these
// are derived from the geometry instead, as documented per function.
//
// Each function is a template over the number type (marcher/dual.h): with float and glm
// vectors it is the plain SDF; with Dual and DualVec3 the same formula also yields its exact
// gradient. Parameters (radii, extents, vertices) are always float: they are constants.
#pragma once

#include "marcher/dual.h"
#include "marcher/hd.h"

namespace marcher {

// Sphere of radius r. Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdSphere(V3 p, float r) {
    return math::length(p) - r;
}

// Axis-aligned box with half extents b (the paper's formula). Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdBox(V3 p, glm::vec3 b) {
    const V3 q = math::abs(p) - b;
    return math::length(math::max(q, 0.0f)) + math::min(math::max(q.x, math::max(q.y, q.z)), 0.0f);
}

// Distance from p to the segment ab (2D). Exact, Lipschitz 1. (Two functions, not one template
// over the dimension: forced inline in the prism's lane loop, as the merged one was, GCC 12
// stops vectorising that loop, 5.6x slower batched: results/perf/.)
template <Real2 V2>
MARCH_HD inline scalar_of<V2> udSegment(V2 p, glm::vec2 a, glm::vec2 b) {
    const V2 pa = p - a;
    const glm::vec2 ba = b - a;
    const scalar_of<V2> h = math::clamp(math::dot(pa, ba) / glm::dot(ba, ba), 0.0f, 1.0f);
    return math::length(pa - h * ba);
}

// Distance from p to the segment ab (3D). Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD MARCH_INLINE scalar_of<V3> udSegment(V3 p, glm::vec3 a, glm::vec3 b) {
    const V3 pa = p - a;
    const glm::vec3 ba = b - a;
    const scalar_of<V3> h = math::clamp(math::dot(pa, ba) / glm::dot(ba, ba), 0.0f, 1.0f);
    return math::length(pa - h * ba);
}

// Distance from p to the filled triangle abc: the plane distance where p projects inside the
// triangle, else the nearest edge. Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD MARCH_INLINE scalar_of<V3> udTriangle(V3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 n = glm::cross(b - a, c - a);
    const bool inside = math::dot(glm::cross(b - a, n), p - a) <= 0.0f &&
                        math::dot(glm::cross(c - b, n), p - b) <= 0.0f &&
                        math::dot(glm::cross(a - c, n), p - c) <= 0.0f;
    if (inside) return math::abs(math::dot(p - a, n)) / glm::length(n);
    return math::min(udSegment(p, a, b), math::min(udSegment(p, b, c), udSegment(p, c, a)));
}

// Equilateral triangle in 2D with its centroid at the origin, apex toward +y and altitude
// `height` (inradius r = height/3). Folding x to |x| leaves two edges to consider: the base
// and the right edge, whose outward normal is (sqrt(3)/2, 1/2) at distance r from the centre.
// Inside, the distance is the nearest edge line; outside, the nearest edge segment. Exact.
template <Real2 V2>
MARCH_HD inline scalar_of<V2> sdEquilateralTriangle(V2 p, float height) {
    using S = scalar_of<V2>;
    const float r = height / 3.0f;
    const float half_side = 1.7320508f * r; // side = 2*sqrt(3)*r
    p.x = math::abs(p.x);
    const S base = -p.y - r;
    const S right = 0.8660254f * p.x + 0.5f * p.y - r;
    if (base <= 0.0f && right <= 0.0f) return math::max(base, right);
    const glm::vec2 corner(half_side, -r), apex(0.0f, 2.0f * r);
    return math::min(udSegment(p, glm::vec2(0.0f, -r), corner), udSegment(p, corner, apex));
}

// Extrusion of a 2D distance d2 along z to |z| <= half_length. Exact when d2 is exact.
template <Real S>
MARCH_HD inline S opExtrude(S d2, S z, float half_length) {
    const vec2_of<S> w(d2, math::abs(z) - half_length);
    return math::min(math::max(w.x, w.y), 0.0f) + math::length(math::max(w, 0.0f));
}

// Triangular prism: the equilateral triangle above (altitude `height`) extruded along z over
// `length`. Exact, Lipschitz 1. (The paper's formula is Quilez's bound and mixes |p| with p.)
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdTriPrism(V3 p, float height, float length) {
    using V2 = vec2_of<scalar_of<V3>>;
    return opExtrude(sdEquilateralTriangle(V2(p.x, p.y), height), p.z, 0.5f * length);
}

// Capped cylinder, axis y, radius r, from y = -height/2 to height/2. Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdCappedCylinder(V3 p, float r, float height) {
    using V2 = vec2_of<scalar_of<V3>>;
    const V2 d = math::abs(V2(math::length(V2(p.x, p.z)), p.y)) - glm::vec2(r, 0.5f * height);
    return math::min(math::max(d.x, d.y), 0.0f) + math::length(math::max(d, 0.0f));
}

// Infinite cylinder, axis y, radius r. Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdInfiniteCylinder(V3 p, float r) {
    return math::length(vec2_of<scalar_of<V3>>(p.x, p.z)) - r;
}

// Half-space dot(p, n) <= offset for unit n. Exact, Lipschitz 1.
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdPlane(V3 p, glm::vec3 n, float offset) {
    return math::dot(p, n) - offset;
}

// Square pyramid: base of side `base` in y = 0 centred on the y axis, apex (0, height, 0).
// The solid is convex, so inside the distance is the nearest face plane and outside the
// nearest face. Folding to x >= z >= 0 (the solid's 8-fold symmetry) leaves one side face
// (+x) and the base. Exact, Lipschitz 1. (Replaces the paper's garbled formula.)
template <Real3 V3>
MARCH_HD inline scalar_of<V3> sdPyramid(V3 p, float base, float height) {
    using S = scalar_of<V3>;
    const float hb = 0.5f * base;
    p.x = math::abs(p.x);
    p.z = math::abs(p.z);
    if (p.z > p.x) {
        const S t = p.x;
        p.x = p.z;
        p.z = t;
    }
    const glm::vec3 n = glm::normalize(glm::vec3(height, hb, 0.0f)); // +x face's outward normal
    const S side = math::dot(p - glm::vec3(hb, 0.0f, 0.0f), n);
    if (side <= 0.0f && p.y >= 0.0f) return math::max(side, -p.y);
    const glm::vec3 apex(0.0f, height, 0.0f);
    const S to_side = udTriangle(p, glm::vec3(hb, 0.0f, -hb), glm::vec3(hb, 0.0f, hb), apex);
    const vec2_of<S> off(math::max(p.x - hb, 0.0f), math::max(p.z - hb, 0.0f));
    const S to_base = math::sqrt(math::dot(off, off) + p.y * p.y);
    return math::min(to_side, to_base);
}

} // namespace marcher
