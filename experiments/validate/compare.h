// Per-pixel comparison of two renders of one scene (each with AOVs, pixel-centre rays): where
// only one hits, where both hit but different top-level surfaces (the id AOV), how far apart
// their depths and normals are where both hit the same surface, and colour PSNR. When b is a
// tessellated renderer (Blender), also how many of those hits lie within the depth error its
// tessellation explains. When a is the marcher and compare() is given its ray rounding
// (ray_rounding.h), also how far its depths are from b's once the shift that rounding its ray
// to float explains is taken off: its error on its own ray.
//
// A pixel where a hits the table and b the floor behind it is a disagreement about what the
// ray meets, as a one-sided hit is, not a depth error of either surface: counted apart
// (different_surface) and left out of dz, normal_deg and the bound, so that one lost table top
// neither hides in the mask (both hit) nor swamps the depth statistics of every other pixel.
#pragma once

#include "experiments/validate/ray_rounding.h"
#include "image/aov_image.h"
#include "scenes/scene_desc.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <vector>

namespace validate {

struct Spread {
    double median = 0.0, p99 = 0.0, max = 0.0;
};

// Median, 99th percentile (nearest rank) and maximum; zeros for no values (Comparison says
// where there were none: measured()).
Spread spread(std::vector<double> values);

struct Comparison {
    long long pixels = 0;
    long long only_a = 0, only_b = 0; // pixels where only one renderer hits
    long long both = 0;               // common hits, whichever surfaces
    long long different_surface = 0;  // common hits on different top-level surfaces (ids)
    double extent = 1.0;              // the scene's size, for relative depth errors
    // The rest over common hits on the same surface (both - different_surface); with none
    // (!measured()) they are absent: zeros here, null in to_json, "n/a" in reports, and no
    // depth, normal or in-bound limit judges the pair.
    Spread dz;          // |Z_a - Z_b|
    Spread dz_relative; // dz / extent
    Spread normal_deg;  // angle between the normals, degrees
    double psnr = 0.0;  // colour, over all pixels, in dB (OpenImageIO's)
    // b tessellated (Blender: compare() was given its depth bound): % of same-surface hits with
    // |dZ| within b's depth bound (none without same-surface hits), that bound / extent, and
    // the part of it that tessellation alone explains / extent.
    bool tessellated = false;
    std::optional<double> within_bound_percent;
    Spread bound_relative, tessellation_relative;
    // a's ray rounding given (a is the marcher): over the same-surface hits with a first-order
    // shift (depth_shift() from b's normal and depth; ray_shifted of them), the residual
    // (Z_a - Z_b) - shift, as |residual| in float spacings of Z_b (float_spacing()) and as
    // |residual| / extent. Both depths are floats within half a spacing of their exact values,
    // so a marcher exact on its own ray still leaves up to about one spacing. Absent (null in
    // to_json, empty cells in reports) without the rounding, and "n/a" with it but no shifted
    // hit (!ray_measured()).
    bool ray_rounding = false;
    long long ray_shifted = 0;
    Spread dz_ulps, dz_ray_relative;

    long long same_surface() const { return both - different_surface; }
    bool measured() const { return same_surface() > 0; } // dz, normal_deg and the bound are
    bool ray_measured() const { return ray_rounding && ray_shifted > 0; } // dz_ulps, ...
    // Of all pixels, as the mask disagreement.
    double mask_disagreement_percent() const { return percent(only_a + only_b); }
    double different_surface_percent() const { return percent(different_surface); }
    double percent(long long n) const { return pixels ? 100.0 * double(n) / double(pixels) : 0.0; }
    nlohmann::json to_json() const;
};

// a and b: same size, both with AOVs; b_depth_bound and b_tessellation_bound: empty, or per
// pixel the depth error that b's meshes explain, all told and by tessellation alone
// (render::Outcome); a_rounding: empty, or per pixel a's ray less b's (ray_rounding(), when a
// is the marcher and b a reference). Throws std::invalid_argument.
Comparison compare(const image::AovImage& a, const image::AovImage& b, double extent,
                   const std::vector<float>& b_depth_bound = {},
                   const std::vector<float>& b_tessellation_bound = {},
                   const std::vector<RayRounding>& a_rounding = {});

// The scene's size, which relative depth errors are divided by: the diagonal of the world-space
// axis-aligned box around every bounded leaf of every surface (each leaf's local box, through
// its transforms, corner by corner). Every CSG operand counts, a difference's subtracted ones
// too, and smooth blends' growth is ignored. Unbounded leaves (planes, infinite cylinders) are
// left out; 1 when the scene has no bounded leaf.
double scene_extent(const scene::Scene& s);

// That definition in one sentence, for reports.
extern const char* const kExtentDefinition;

} // namespace validate
