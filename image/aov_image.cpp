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
    const auto data = [](std::vector<float>& plane) {
        return plane.empty() ? nullptr : plane.data();
    };
    v.width = img.width, v.height = img.height, v.rgb = data(img.rgb);
    v.z = data(img.z), v.normal = data(img.normal), v.mask = data(img.mask);
    v.steps = data(img.steps), v.id = data(img.id);
    return v;
}

} // namespace image
