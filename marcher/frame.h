// What a render is asked for, given at render time rather than compiled into the Program: the
// image size, the samples per pixel and the seed of their jitter (the scene file's own, or a
// command line's). A Frame is those settings resolved against the Program's camera: the plain
// data every pixel of one render shares, on the host and on the device.
#pragma once

#include "image/view.h"
#include "marcher/camera.h"
#include "marcher/program.h"
#include "scenes/scene_desc.h"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace marcher {

// The same four numbers as a scene file's "image" object.
using RenderSettings = scene::ImageSettings;

struct Frame {
    Camera camera; // rays for this image size
    int spp = 1;
    std::uint32_t seed = 0;
};

// Throws std::invalid_argument for a size or spp below 1.
inline Frame make_frame(const Program& prog, const RenderSettings& s) {
    if (s.width < 1 || s.height < 1 || s.spp < 1)
        throw std::invalid_argument("render settings: " + std::to_string(s.width) + "x" +
                                    std::to_string(s.height) + ", " + std::to_string(s.spp) +
                                    " spp: expected a size and spp of at least 1");
    return {make_camera(prog.camera, s.width, s.height), s.spp, s.seed};
}

// Throws std::invalid_argument unless `out` has the settings' size.
inline void check_view(const RenderSettings& s, const image::View& out) {
    if (out.width != s.width || out.height != s.height)
        throw std::invalid_argument("render: the output is " + std::to_string(out.width) + "x" +
                                    std::to_string(out.height) + ", the settings ask for " +
                                    std::to_string(s.width) + "x" + std::to_string(s.height));
}

// Throws std::invalid_argument unless `out` is a region of the settings' image with its
// top-left pixel at (x0, y0): a crop.
inline void check_region(const RenderSettings& s, const image::View& out, int x0, int y0) {
    if (x0 < 0 || y0 < 0 || out.width < 1 || out.height < 1 || x0 + out.width > s.width ||
        y0 + out.height > s.height)
        throw std::invalid_argument("render: a " + std::to_string(out.width) + "x" +
                                    std::to_string(out.height) + " region at (" +
                                    std::to_string(x0) + ", " + std::to_string(y0) +
                                    ") does not fit in the " + std::to_string(s.width) + "x" +
                                    std::to_string(s.height) + " image");
}

} // namespace marcher
