// Per-pixel comparison of two renders of one scene (each with AOVs, pixel-centre rays): where
// only one hits, how far apart their depths and normals are where both hit, and colour PSNR.
// When b is a tessellated renderer (Blender), also how many common hits lie within the depth
// error its tessellation explains.
#pragma once

#include "image/aov_image.h"
#include "scenes/scene_desc.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <vector>

namespace validate {

struct Spread {
    double median = 0.0, p99 = 0.0, max = 0.0;
};

// Median, 99th percentile (nearest rank) and maximum; zeros for no values.
Spread spread(std::vector<double> values);

struct Comparison {
    long long pixels = 0;
    long long only_a = 0, only_b = 0; // pixels where only one renderer hits
    long long both = 0;               // common hits
    double extent = 1.0;              // the scene's size, for relative depth errors
    Spread dz;                        // |Z_a - Z_b| over common hits
    Spread dz_relative;               // dz / extent
    Spread normal_deg;                // angle between the normals over common hits, degrees
    double psnr = 0.0;                // colour, over all pixels, in dB (OpenImageIO's)
    // b tessellated: % of common hits with |dZ| within b's depth bound, that bound / extent,
    // and the part of it that tessellation alone explains / extent.
    std::optional<double> within_bound_percent;
    Spread bound_relative, tessellation_relative;

    double mask_disagreement_percent() const {
        return pixels ? 100.0 * double(only_a + only_b) / double(pixels) : 0.0;
    }
    nlohmann::json to_json() const;
};

// a and b: same size, both with AOVs; b_depth_bound and b_tessellation_bound: empty, or per
// pixel the depth error that b's meshes explain, all told and by tessellation alone
// (render::Outcome). Throws std::invalid_argument.
Comparison compare(const image::AovImage& a, const image::AovImage& b, double extent,
                   const std::vector<float>& b_depth_bound = {},
                   const std::vector<float>& b_tessellation_bound = {});

// The scene's size: the diagonal of the world bounding box of its bounded primitives (planes
// and infinite cylinders left out); 1 when it has none.
double scene_extent(const scene::Scene& s);

} // namespace validate
