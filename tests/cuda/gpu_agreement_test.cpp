// GPU and CPU images agree (the CUDA issue): the same scenes, the same sample positions, the
// same marcher code. Exits 77 (CTest's skip code here) with the reason when no GPU is usable.
//
// Tolerances: both backends run the same float code, but nvcc contracts a*b+c into fused
// multiply-adds (one rounding instead of two) where g++ at -ffp-contract=off does not, so
// distances differ in the last bits; a march that crosses eps one step earlier or later moves a
// hit by up to about eps. Colour is allowed 1e-3 per channel, Z 1e-5 relative where both hit,
// and hit masks may differ only on a few silhouette pixels (0.1 %).
#include "cuda/render_cuda.h"
#include "marcher/compile.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"
#include "tests/support/gpu.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

struct Planes {
    std::vector<float> rgb, z, normal, mask, steps, id;
    explicit Planes(size_t n) : rgb(3 * n), z(n), normal(3 * n), mask(n), steps(n), id(n) {}
    marcher::FrameView view(int w, int h) {
        return {w, h, rgb.data(), z.data(), normal.data(), mask.data(), steps.data(), id.data()};
    }
};

bool agree(const std::string& path) {
    scene::Scene s = scene::load_scene(path);
    s.image.width = 160, s.image.height = 120, s.image.spp = 2;
    const auto prog = marcher::compile(s);
    const size_t n = size_t(s.image.width) * s.image.height;
    Planes cpu(n), gpu(n);
    const marcher::MarchParams mp = marcher::precise_preset();
    marcher::render_cpu(*prog, mp, cpu.view(s.image.width, s.image.height));
    cuda_backend::render_cuda(*prog, mp, gpu.view(s.image.width, s.image.height));
    double max_colour = 0.0, max_z = 0.0;
    size_t mask_diff = 0;
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c)
            max_colour =
                std::max(max_colour, double(std::abs(cpu.rgb[3 * i + c] - gpu.rgb[3 * i + c])));
        if (cpu.mask[i] != gpu.mask[i]) {
            ++mask_diff;
        } else if (cpu.mask[i] > 0.5f) {
            max_z =
                std::max(max_z, std::abs(double(cpu.z[i]) - double(gpu.z[i])) / double(cpu.z[i]));
        }
    }
    const bool ok = max_colour <= 1e-3 && max_z <= 1e-5 && mask_diff <= n / 1000;
    std::printf("%s: max colour difference %.2e, max relative Z difference %.2e, mask differs on "
                "%zu of %zu: %s\n",
                path.c_str(), max_colour, max_z, mask_diff, n, ok ? "agree" : "DISAGREE");
    return ok;
}

} // namespace

int main() {
    test::gpu_or_skip();
    bool ok = true;
    for (const char* name :
         {"spheres", "primitives", "csg", "smooth", "boxes", "teaser", "clouds", "displacement"})
        ok &= agree(std::string(MARCHLAB_SOURCE_DIR) + "/scenes/" + name + ".json");
    return ok ? 0 : 1;
}
