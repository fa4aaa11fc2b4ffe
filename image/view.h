// Where a renderer writes its output: plain pointers to caller-owned planes, in host or device
// memory, so that the CPU renderer, the CUDA kernel and whoever owns the planes share one
// output contract. Plain data with no code that needs a compiler flag: the marcher stores a
// pixel into it (marcher/store_pixel.h), on the host or on the device.
//
// Planes are row-major from the top row. rgb and normal hold 3 floats a pixel, the rest 1.
// AOV planes may be null (not wanted); then the pixel-centre ray is not traced for them.
#pragma once

namespace image {

struct View {
    int width = 0, height = 0;
    float* rgb = nullptr;    // mean colour over the pixel's samples
    float* z = nullptr;      // pixel-centre hit distance along the unit ray; a miss is 1e10
    float* normal = nullptr; // pixel-centre unit normal; 0 on a miss
    float* mask = nullptr;   // 1 where the pixel-centre ray hit, else 0
    float* steps = nullptr;  // the pixel-centre ray's march steps
    float* id = nullptr;     // index of the top-level surface hit; -1 on a miss

    // constexpr, so device code may call it too (nvcc's --expt-relaxed-constexpr).
    constexpr bool wants_aovs() const { return z || normal || mask || steps || id; }
};

} // namespace image
