#include "experiments/regress/golden.h"

#include "image/image_file.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>

namespace regress {
namespace {

// A view of a plane of the image as an OIIO image (no copy).
OIIO::ImageBuf wrap(const image::AovImage& img, const std::vector<float>& plane, int channels) {
    return OIIO::ImageBuf(OIIO::ImageSpec(img.width, img.height, channels, OIIO::TypeDesc::FLOAT),
                          const_cast<float*>(plane.data()));
}

// |Z - Z_golden| / Z_golden per pixel.
OIIO::ImageBuf relative_depth_error(const image::AovImage& golden, const image::AovImage& current) {
    const OIIO::ImageBuf zg = wrap(golden, golden.z, 1), zc = wrap(current, current.z, 1);
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(zc, zg);
    return OIIO::ImageBufAlgo::div(diff, zg);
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
    const auto color =
        OIIO::ImageBufAlgo::compare(wrap(current, current.rgb, 3), wrap(golden, golden.rgb, 3),
                                    t.color_threshold, t.color_threshold);
    c.color_failures = static_cast<long long>(color.nfail);
    c.color_max = color.maxerror;
    c.color_psnr = color.PSNR;

    const OIIO::ImageBuf rel = relative_depth_error(golden, current);
    OIIO::ImageBuf zero(rel.spec());
    OIIO::ImageBufAlgo::zero(zero);
    const auto depth = OIIO::ImageBufAlgo::compare(rel, zero, t.z_relative, t.z_relative);
    c.z_failures = static_cast<long long>(depth.nfail);
    c.z_max_relative = depth.maxerror;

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
    const OIIO::ImageBuf diff =
        OIIO::ImageBufAlgo::absdiff(wrap(current, current.rgb, 3), wrap(golden, golden.rgb, 3));
    OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::mul(diff, 0.5f / t.color_threshold);
    scaled.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.rgb.data());
    if (golden.has_aovs() && current.has_aovs()) {
        const OIIO::ImageBuf rel = relative_depth_error(golden, current);
        std::vector<float> r(golden.pixels());
        rel.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, r.data());
        for (size_t i = 0; i < r.size(); ++i)
            if (r[i] > t.z_relative)
                out.rgb[3 * i] = 1.0f, out.rgb[3 * i + 1] = out.rgb[3 * i + 2] = 0.0f;
    }
    image::write_image(out, path);
}

} // namespace regress
