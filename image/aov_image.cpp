#include "image/aov_image.h"

namespace image {

AovImage::AovImage(int w, int h, bool with_aovs) : width(w), height(h) {
    const size_t n = pixels();
    rgb.assign(3 * n, 0.0f);
    if (!with_aovs) return;
    z.assign(n, 0.0f);
    normal.assign(3 * n, 0.0f);
    mask.assign(n, 0.0f);
    steps.assign(n, 0.0f);
    id.assign(n, -1.0f);
}

View view_of(AovImage& img) {
    View v;
    v.width = img.width, v.height = img.height, v.rgb = img.rgb.data();
    if (img.has_aovs()) {
        v.z = img.z.data(), v.normal = img.normal.data(), v.mask = img.mask.data();
        v.steps = img.steps.data(), v.id = img.id.data();
    }
    return v;
}

} // namespace image
