// The images of a validation: a |dZ| heatmap with a colour bar, a mask-disagreement map, and
// a contact sheet (every renderer's colour in a row, the errors in the row below). Drawn with
// OpenImageIO (its colour maps and text rendering; labels use Debian's DejaVu Sans).
#pragma once

#include "image/image_file.h"

#include <OpenImageIO/imagebuf.h>

#include <string>
#include <vector>

namespace validate {

// log10 |Z_a - Z_b| over common hits, mapped through "inferno" from 10^lo_exp (black) to
// 10^hi_exp (yellow); pixels where only one renderer hits are cyan, where both hit different
// surfaces magenta, common misses grey. A colour bar with labelled decades sits below the map.
OIIO::ImageBuf dz_heatmap(const image::AovImage& a, const image::AovImage& b, int lo_exp = -8,
                          int hi_exp = -2);

// Grey where both hit the same surface, yellow where both hit different surfaces (ids), red
// where only a hits, blue where only b hits, black where neither.
OIIO::ImageBuf mask_map(const image::AovImage& a, const image::AovImage& b);

// The colour of `img` as an image.
OIIO::ImageBuf colour(const image::AovImage& img);

// Panels side by side, each with its caption above it, on a dark background.
OIIO::ImageBuf contact_sheet(const std::vector<OIIO::ImageBuf>& panels,
                             const std::vector<std::string>& captions);

// Images one above the other, left-aligned, on the same background.
OIIO::ImageBuf stack(const std::vector<OIIO::ImageBuf>& rows);

// Writes an 8-bit PNG atomically. Throws image::ImageError.
void write_png(const OIIO::ImageBuf& img, const std::string& path);

} // namespace validate
