// The images of a validation: a |dZ| heatmap with a colour bar, a mask-disagreement map, and
// a contact sheet (every renderer's colour in a row, the errors in the row below). Drawn with
// OpenImageIO's colour maps and text rendering, through the image layer (image/raster.h);
// labels use Debian's DejaVu Sans, and are left out where that font is missing.
#pragma once

#include "image/raster.h"

#include <string>
#include <vector>

namespace validate {

// log10 |Z_a - Z_b| over common hits, mapped through "inferno" from 10^lo_exp (black) to
// 10^hi_exp (yellow); pixels where only one renderer hits are cyan, where both hit different
// surfaces magenta, common misses grey. A colour bar with labelled decades sits below the map.
image::Raster dz_heatmap(const image::AovImage& a, const image::AovImage& b, int lo_exp = -8,
                         int hi_exp = -2);

// Grey where both hit the same surface, yellow where both hit different surfaces (ids), red
// where only a hits, blue where only b hits, black where neither.
image::Raster mask_map(const image::AovImage& a, const image::AovImage& b);

// The colour of `img` as an image.
image::Raster colour(const image::AovImage& img);

// Panels side by side, each with its caption above it, on a dark background.
image::Raster contact_sheet(const std::vector<image::Raster>& panels,
                            const std::vector<std::string>& captions);

// Images one above the other, left-aligned, on the same background.
image::Raster stack(const std::vector<image::Raster>& rows);

} // namespace validate
