#include "experiments/regress/golden.h"

#include "image/raster.h"

#include <algorithm>

namespace regress {
namespace {

// A plane of the image (copied: the image layer's operations take rasters).
image::Raster plane_of(const image::AovImage& img, const std::vector<float>& plane, int channels) {
    return image::Raster(img.width, img.height, channels, plane);
}

// |Z - Z_golden| / Z_golden per pixel (0 where Z_golden is 0).
image::Raster relative_depth_error(const image::AovImage& golden, const image::AovImage& current) {
    const image::Raster zg = plane_of(golden, golden.z, 1), zc = plane_of(current, current.z, 1);
    return image::divide(image::absolute_difference(zc, zg), zg);
}

} // namespace

Comparison compare(const image::AovImage& golden, const image::AovImage& current,
                   const Thresholds& t) {
    Comparison c;
    c.pixels = static_cast<long long>(golden.pixels());
    if (golden.width != current.width || golden.height != current.height || !golden.has_aovs() ||
        !current.has_aovs()) {
        c.size_mismatch = c.failed = true;
        return c;
    }
    const image::Difference color = image::compare_images(
        image::colour_of(current), image::colour_of(golden), t.color_threshold, t.color_threshold);
    c.color_failures = color.failures;
    c.color_max = color.max_error;
    c.color_psnr = color.psnr;

    const image::Raster rel = relative_depth_error(golden, current);
    const image::Raster zero(rel.width, rel.height, rel.channels);
    const image::Difference depth = image::compare_images(rel, zero, t.z_relative, t.z_relative);
    c.z_failures = depth.failures;
    c.z_max_relative = depth.max_error;

    c.failed = c.color_fail_percent() > t.fail_percent || c.z_fail_percent() > t.fail_percent;
    return c;
}

void write_difference(const image::AovImage& golden, const image::AovImage& current,
                      const Thresholds& t, const std::string& path) {
    image::AovImage out(golden.width, golden.height, false);
    if (golden.width != current.width || golden.height != current.height) {
        image::write_image(out, path);
        return;
    }
    out.rgb = image::multiply(
                  image::absolute_difference(image::colour_of(current), image::colour_of(golden)),
                  0.5f / t.color_threshold)
                  .values;
    if (golden.has_aovs() && current.has_aovs()) {
        const std::vector<float> r = relative_depth_error(golden, current).values;
        for (size_t i = 0; i < r.size(); ++i)
            if (r[i] > t.z_relative)
                out.rgb[3 * i] = 1.0f, out.rgb[3 * i + 1] = out.rgb[3 * i + 2] = 0.0f;
    }
    image::write_image(out, path);
}

} // namespace regress
