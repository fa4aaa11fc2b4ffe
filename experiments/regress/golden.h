// Golden-image regression: each scene's render compared with a stored reference render.
//
// The metric follows idiff and Blender's render tests: a pixel fails when any colour channel
// differs by more than `color_threshold`, and the image fails when more than
// `fail_percent` % of its pixels fail. Depth is judged apart from colour, where it is most
// sensitive to geometry: a pixel fails when |Z - Z_golden| / Z_golden > `z_relative` (a pixel
// that changed between hit and miss fails, since misses store Z = 1e10), with the same
// percentage. OpenImageIO's ImageBufAlgo computes both (compare, absdiff, div; image/raster.h).
#pragma once

#include "image/aov_image.h"

#include <string>

namespace regress {

struct Thresholds {
    float color_threshold = 0.02f; // per channel, colour in [0, 1]
    float z_relative = 1e-4f;      // per pixel, relative to the golden depth
    float fail_percent = 0.1f;     // of the image's pixels, for colour and for depth alike
};

struct Comparison {
    long long color_failures = 0, z_failures = 0, pixels = 0;
    double color_max = 0.0, color_psnr = 0.0, z_max_relative = 0.0;
    bool size_mismatch = false;
    bool failed = false;

    double color_fail_percent() const { return pixels ? 100.0 * color_failures / pixels : 0.0; }
    double z_fail_percent() const { return pixels ? 100.0 * z_failures / pixels : 0.0; }
};

// Both images need their AOVs (EXR).
Comparison compare(const image::AovImage& golden, const image::AovImage& current,
                   const Thresholds& t);

// A PNG of |current - golden| in colour, scaled so that the threshold is mid grey, with
// pixels whose depth failed shown in red. Written atomically.
void write_difference(const image::AovImage& golden, const image::AovImage& current,
                      const Thresholds& t, const std::string& path);

} // namespace regress
