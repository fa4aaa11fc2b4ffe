// Float images of any channel count, and the whole-image operations that the experiments draw
// and measure with (difference statistics and PSNR, per-pixel arithmetic, colour maps, text,
// pasting, PNG files). Every operation is OpenImageIO's (ImageBufAlgo), run inside the image
// module (image_file.h says why and where it is found), which the first call here loads:
// nothing in this header needs OpenImageIO, so the programs that include it link none of it.
// Each function throws ImageError when the module cannot be loaded or the operation fails.
#pragma once

#include "image/image_file.h"

#include <cstddef>
#include <string>
#include <vector>

namespace image {

// Interleaved (pixel-major) float values, rows from the top: values[(y * width + x) * channels
// + c].
struct Raster {
    int width = 0, height = 0, channels = 0;
    std::vector<float> values;

    Raster() = default;
    // Every pixel `fill` (channels values) or, without it, zero.
    Raster(int w, int h, int c, const float* fill = nullptr);
    // Adopts `v`, which must hold w * h * c values (throws ImageError otherwise).
    Raster(int w, int h, int c, std::vector<float> v);

    size_t pixels() const { return size_t(width) * size_t(height); }
    float* at(int x, int y) {
        return values.data() + (size_t(y) * size_t(width) + size_t(x)) * size_t(channels);
    }
    const float* at(int x, int y) const {
        return values.data() + (size_t(y) * size_t(width) + size_t(x)) * size_t(channels);
    }
    // Sets pixel (x, y) to `v` (channels values).
    void set(int x, int y, const float* v);
};

// The colour plane of an AovImage (3 channels).
Raster colour_of(const AovImage& img);

// OpenImageIO's comparison of two images of one size and channel count (ImageBufAlgo::compare):
// per-value errors |a - b| over every channel of every pixel.
struct Difference {
    double mean_error = 0.0, rms_error = 0.0, max_error = 0.0;
    double psnr = 0.0; // dB, for values in [0, 1]; infinite for identical images
    int max_x = 0, max_y = 0, max_channel = 0; // where max_error is
    long long warnings = 0, failures = 0;      // pixels with a channel beyond warn/fail threshold
};
Difference compare_images(const Raster& a, const Raster& b, float fail_threshold,
                          float warn_threshold);

// Per value, as ImageBufAlgo computes them in float: |a - b|, a / b (0 where b is 0), a * k.
Raster absolute_difference(const Raster& a, const Raster& b);
Raster divide(const Raster& a, const Raster& b);
Raster multiply(const Raster& a, float k);

// Channel 0 of `values` (in [0, 1]) through one of OpenImageIO's colour maps ("inferno",
// "viridis", "magma", "plasma", "turbo", ...): a 3-channel image.
Raster colour_map(const Raster& values, const std::string& map);

// Copies `src` into `dst` with its top-left corner at (x, y), as ImageBufAlgo::paste does
// (what falls outside `dst` is left out). Same channel count.
void paste(Raster& dst, int x, int y, const Raster& src);

// Draws `text` into `dst` with its baseline's left end at (x, y), in the TrueType font file
// `font`, `size` pixels high, in `colour` (dst.channels values), as ImageBufAlgo::render_text.
void render_text(Raster& dst, int x, int y, const std::string& text, int size,
                 const std::string& font, const std::vector<float>& colour);

// Writes a 3-channel raster as an 8-bit PNG, atomically, clamped to [0, 1] and rounded as
// write_image writes a colour (same rules: no NaN or infinity).
void write_png(const Raster& rgb, const std::string& path, const Metadata& meta = {});

} // namespace image
