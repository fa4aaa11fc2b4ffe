// An image with its AOVs, owned on the host: the planes every renderer fills (the marcher's
// backends through image::View, the reference renderers directly), so the experiments compare
// like with like. Plain planes, no file format: files are image_file.h's (OpenImageIO).
#pragma once

#include "image/view.h"

#include <cstddef>
#include <vector>

namespace image {

struct AovImage {
    int width = 0, height = 0;
    std::vector<float> rgb;    // 3 per pixel
    std::vector<float> z;      // the AOVs: empty when not rendered
    std::vector<float> normal; // 3 per pixel
    std::vector<float> mask, steps, id;

    AovImage() = default;
    AovImage(int w, int h, bool with_aovs);
    bool has_aovs() const { return !z.empty(); }
    size_t pixels() const { return size_t(width) * size_t(height); }
};

// The view a renderer writes `img` through; AOV pointers are null when it has none.
View view_of(AovImage& img);

} // namespace image
