// How the marcher writes one pixel's result into an image::View, the output contract that the
// CPU renderer and the CUDA kernel share (the view's planes are host or device memory).
#pragma once

#include "image/view.h"
#include "marcher/pixel.h"

namespace marcher {

MARCH_HD inline void store_pixel(const image::View& out, int x, int y, const PixelResult& r,
                                 const Program& prog) {
    const size_t i = size_t(y) * size_t(out.width) + size_t(x);
    out.rgb[3 * i + 0] = r.color.x, out.rgb[3 * i + 1] = r.color.y, out.rgb[3 * i + 2] = r.color.z;
    const Trace& c = r.center;
    if (out.z) out.z[i] = c.hit ? c.t : kMissDepth;
    if (out.normal)
        out.normal[3 * i] = c.normal.x, out.normal[3 * i + 1] = c.normal.y,
                       out.normal[3 * i + 2] = c.normal.z;
    if (out.mask) out.mask[i] = c.hit ? 1.0f : 0.0f;
    if (out.steps) out.steps[i] = float(c.steps);
    if (out.id) out.id[i] = c.hit ? float(prog.code[c.leaf].surface) : -1.0f;
}

} // namespace marcher
