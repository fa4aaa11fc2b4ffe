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
    std::vector<float> z;      // the AOVs: empty when not rendered (or, read from a file
    std::vector<float> normal; // that lacks some, each one that it lacks); normal 3 per pixel
    std::vector<float> mask, steps, id;

    AovImage() = default;
    AovImage(int w, int h, bool with_aovs);
    // Every AOV is there (a renderer makes all or none; a file may hold some: image_file.h).
    bool has_aovs() const {
        return !z.empty() && !normal.empty() && !mask.empty() && !steps.empty() && !id.empty();
    }
    size_t pixels() const { return size_t(width) * size_t(height); }
};

// The view a renderer writes `img` through; an AOV's pointer is null when its plane is empty.
View view_of(AovImage& img);

} // namespace image
