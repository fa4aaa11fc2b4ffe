#include "experiments/validate/compare.h"

#include "image/raster.h"
#include "reference/common/similarity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace validate {

Spread spread(std::vector<double> v) {
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    const size_t p99 = size_t(std::ceil(0.99 * double(n))) - 1; // nearest rank
    return {median, v[p99], v.back()};
}

nlohmann::json Comparison::to_json() const {
    const bool m = measured();
    auto j = [m](const Spread& s) {
        return m ? nlohmann::json{{"median", s.median}, {"p99", s.p99}, {"max", s.max}}
                 : nlohmann::json();
    };
    return {{"pixels", pixels},
            {"only_a", only_a},
            {"only_b", only_b},
            {"common_hits", both},
            {"different_surface", different_surface},
            {"different_surface_percent", different_surface_percent()},
            {"same_surface_hits", same_surface()},
            {"mask_disagreement_percent", mask_disagreement_percent()},
            {"extent", extent},
            {"dz", j(dz)},
            {"dz_relative", j(dz_relative)},
            {"normal_deg", j(normal_deg)},
            {"psnr_db", psnr},
            {"tessellated", tessellated},
            {"within_bound_percent",
             within_bound_percent ? nlohmann::json(*within_bound_percent) : nlohmann::json()},
            {"bound_relative", tessellated ? j(bound_relative) : nlohmann::json()},
            {"tessellation_relative", tessellated ? j(tessellation_relative) : nlohmann::json()},
            {"ray_rounding", ray_rounding},
            {"ray_shifted_hits", ray_rounding ? nlohmann::json(ray_shifted) : nlohmann::json()},
            {"dz_ulps", ray_measured() ? j(dz_ulps) : nlohmann::json()},
            {"dz_ray_relative", ray_measured() ? j(dz_ray_relative) : nlohmann::json()}};
}

Comparison compare(const image::AovImage& a, const image::AovImage& b, double extent,
                   const std::vector<float>& b_depth_bound,
                   const std::vector<float>& b_tessellation_bound,
                   const std::vector<RayRounding>& a_rounding) {
    const auto fits = [&](const auto& v) { return v.empty() || v.size() == b.pixels(); };
    if (a.width != b.width || a.height != b.height || !a.has_aovs() || !b.has_aovs() ||
        !fits(b_depth_bound) || !fits(b_tessellation_bound) || !fits(a_rounding))
        throw std::invalid_argument("compare: images differ in size or lack AOVs");
    Comparison c;
    c.pixels = (long long)a.pixels();
    c.extent = extent;
    std::vector<double> dz, rel, ang, bound, tess, ulps, ray_rel;
    long long within = 0;
    for (size_t i = 0; i < a.pixels(); ++i) {
        const bool ha = a.mask[i] > 0.5f, hb = b.mask[i] > 0.5f;
        if (ha != hb) {
            (ha ? c.only_a : c.only_b) += 1;
            continue;
        }
        if (!ha) continue;
        ++c.both;
        if (std::lround(a.id[i]) != std::lround(b.id[i])) { // both hit, not the same thing
            ++c.different_surface;
            continue;
        }
        const double d = std::abs(double(a.z[i]) - double(b.z[i]));
        dz.push_back(d);
        rel.push_back(d / extent);
        if (!b_depth_bound.empty()) {
            within += d <= double(b_depth_bound[i]);
            bound.push_back(double(b_depth_bound[i]) / extent);
        }
        if (!b_tessellation_bound.empty()) tess.push_back(double(b_tessellation_bound[i]) / extent);
        const glm::dvec3 na(a.normal[3 * i], a.normal[3 * i + 1], a.normal[3 * i + 2]);
        const glm::dvec3 nb(b.normal[3 * i], b.normal[3 * i + 1], b.normal[3 * i + 2]);
        if (!a_rounding.empty())
            if (const auto shift = depth_shift(a_rounding[i], nb, double(b.z[i]))) {
                const double residual = std::abs(double(a.z[i]) - double(b.z[i]) - *shift);
                ulps.push_back(residual / float_spacing(b.z[i]));
                ray_rel.push_back(residual / extent);
            }
        const double la = glm::length(na), lb = glm::length(nb);
        const double cosine =
            la > 0 && lb > 0 ? std::clamp(glm::dot(na, nb) / (la * lb), -1.0, 1.0) : -1.0;
        ang.push_back(std::acos(cosine) * 180.0 / M_PI);
    }
    c.dz = spread(dz), c.dz_relative = spread(rel), c.normal_deg = spread(ang);
    if (!b_depth_bound.empty()) {
        c.tessellated = true;
        if (c.measured())
            c.within_bound_percent = 100.0 * double(within) / double(c.same_surface());
        c.bound_relative = spread(bound);
        c.tessellation_relative = spread(tess);
    }
    c.ray_rounding = !a_rounding.empty();
    c.ray_shifted = (long long)ulps.size();
    c.dz_ulps = spread(ulps), c.dz_ray_relative = spread(ray_rel);

    c.psnr = image::compare_images(image::colour_of(a), image::colour_of(b), 1.0f, 1.0f).psnr;
    return c;
}

namespace {

// Local half-size box of a bounded primitive: {min, max}; false for unbounded ones.
bool local_box(const scene::Shape& s, glm::dvec3& lo, glm::dvec3& hi) {
    if (const auto* x = std::get_if<scene::PerturbedSphere>(&s)) {
        const double r = x->radius + std::abs(x->amplitude);
        return lo = glm::dvec3(-r), hi = glm::dvec3(r), true;
    }
    if (const auto* x = std::get_if<scene::PerlinSphere>(&s)) {
        const double r = x->radius + std::abs(x->amplitude);
        return lo = glm::dvec3(-r), hi = glm::dvec3(r), true;
    }
    if (const auto* x = std::get_if<scene::FunctionSurface>(&s)) {
        const double r = x->bound_radius; // the surface lies inside its ball
        return lo = glm::dvec3(-r), hi = glm::dvec3(r), true;
    }
    if (std::holds_alternative<scene::Mandelbulb>(s))
        return lo = glm::dvec3(-1.2), hi = glm::dvec3(1.2), true;
    if (const auto* x = std::get_if<scene::Sphere>(&s))
        return lo = glm::dvec3(-x->radius), hi = glm::dvec3(x->radius), true;
    if (const auto* x = std::get_if<scene::Box>(&s))
        return lo = -glm::dvec3(x->half_extents), hi = glm::dvec3(x->half_extents), true;
    if (const auto* x = std::get_if<scene::TriangularPrism>(&s)) {
        const double r = x->height / 3.0;
        lo = {-r * std::sqrt(3.0), -r, -0.5 * x->length},
        hi = {r * std::sqrt(3.0), 2 * r, 0.5 * x->length};
        return true;
    }
    if (const auto* x = std::get_if<scene::CappedCylinder>(&s))
        return lo = {-x->radius, -0.5 * x->height, -x->radius},
               hi = {x->radius, 0.5 * x->height, x->radius}, true;
    if (const auto* x = std::get_if<scene::Pyramid>(&s))
        return lo = {-0.5 * x->base, 0, -0.5 * x->base},
               hi = {0.5 * x->base, x->height, 0.5 * x->base}, true;
    return false;
}

// Transforms compose as the reference renderer composes them (world = T R S local).
void grow(const scene::Node& n, const reference::SimilarityD& parent, glm::dvec3& lo,
          glm::dvec3& hi, bool& any) {
    const reference::SimilarityD xf = parent.then(n.transform);
    if (const auto* c = std::get_if<scene::Csg>(&n.shape)) {
        for (const auto& child : c->children) grow(child, xf, lo, hi, any);
        return;
    }
    glm::dvec3 a, b;
    if (!local_box(n.shape, a, b)) return;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner(i & 1 ? b.x : a.x, i & 2 ? b.y : a.y, i & 4 ? b.z : a.z);
        const glm::dvec3 w = xf.to_world(corner);
        lo = any ? glm::min(lo, w) : w;
        hi = any ? glm::max(hi, w) : w;
        any = true;
    }
}

} // namespace

const char* const kExtentDefinition =
    "the diagonal of the world-space axis-aligned box around every bounded leaf of the scene "
    "(each leaf's local box through its transforms; every CSG operand counts, a difference's "
    "subtracted ones too); unbounded surfaces (planes, infinite cylinders) are left out, and a "
    "scene with no bounded leaf has extent 1";

double scene_extent(const scene::Scene& s) {
    glm::dvec3 lo(0.0), hi(0.0);
    bool any = false;
    for (const auto& n : s.surfaces) grow(n, reference::SimilarityD{}, lo, hi, any);
    return any ? glm::length(hi - lo) : 1.0;
}

} // namespace validate
