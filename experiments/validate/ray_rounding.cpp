#include "experiments/validate/ray_rounding.h"

#include "marcher/compile.h"
#include "marcher/frame.h"
#include "marcher/pixel.h"
#include "reference/common/view.h"

#include <cmath>

namespace validate {

std::vector<RayRounding> ray_rounding(const scene::Scene& described, int width, int height) {
    scene::Scene s = described; // View reads the image size from the scene
    s.image.width = width, s.image.height = height, s.image.spp = 1;
    const auto prog = marcher::compile(s, {.bounds = false, .clip = false});
    const marcher::Frame f = marcher::make_frame(*prog, s.image);
    const reference::View view(s);
    std::vector<RayRounding> out(size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const marcher::Ray m = marcher::pixel_ray(f, x, y, marcher::center_ray_index(f));
            const reference::RayD d = view.ray(x + 0.5, y + 0.5);
            out[size_t(y) * size_t(width) + size_t(x)] = {glm::dvec3(m.origin) - d.origin,
                                                          glm::dvec3(m.dir) - d.dir, d.dir};
        }
    return out;
}

std::optional<double> depth_shift(const RayRounding& r, glm::dvec3 n, double t) {
    const double facing = glm::dot(n, r.dir);
    if (facing == 0.0 || !std::isfinite(facing)) return std::nullopt;
    return -(glm::dot(n, r.delta_origin) + t * glm::dot(n, r.delta_dir)) / facing;
}

double float_spacing(double z) {
    const double a = std::abs(z);
    if (a < 0x1p-126) return 0x1p-149;
    return std::ldexp(1.0, std::ilogb(a) - 23);
}

} // namespace validate
