#include "experiments/speedup/measure.h"

#include "cuda/render_cuda.h"
#include "marcher/render_cpu.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace speedup {
namespace {

// A colour plane of the settings' size, and the view the renderers write through.
struct ColourPlane {
    std::vector<float> rgb;
    image::View view;
    explicit ColourPlane(const marcher::RenderSettings& s)
        : rgb(3 * size_t(s.width) * size_t(s.height)) {
        view.width = s.width, view.height = s.height, view.rgb = rgb.data();
    }
};

} // namespace

Timings time_cpu(const marcher::Program& prog, const marcher::MarchParams& mp,
                 const marcher::RenderSettings& settings, int threads, int runs,
                 std::int64_t* steps) {
    ColourPlane plane(settings);
    marcher::CpuOptions opt;
    opt.threads = threads;
    Timings t;
    for (int i = 0; i < runs; ++i) {
        const marcher::RenderStats st = marcher::render_cpu(prog, mp, settings, plane.view, opt);
        t.samples.push_back(st.seconds);
        if (steps) *steps = st.steps;
    }
    return t;
}

Timings time_gpu(const marcher::Program& prog, const marcher::MarchParams& mp,
                 const marcher::RenderSettings& settings, int block_x, int block_y, int runs,
                 cuda_backend::Build build) {
#ifdef MARCHLAB_HAVE_CUDA
    ColourPlane plane(settings);
    const cuda_backend::Block block{block_x, block_y};
    try {
        // Warm-up: module loading, and an idle GPU's clock ramp (an H100 idles at a few hundred
        // MHz), which one small render does not outlast.
        const auto t0 = std::chrono::steady_clock::now();
        do {
            cuda_backend::render_cuda(prog, mp, settings, plane.view, block, build);
        } while (std::chrono::steady_clock::now() - t0 < kGpuWarmup);
        Timings t;
        for (int i = 0; i < runs; ++i)
            t.samples.push_back(
                cuda_backend::render_cuda(prog, mp, settings, plane.view, block, build).kernel_ms);
        return t;
    } catch (const cuda_backend::CudaError& e) {
        throw GpuError(e.what());
    }
#else
    (void)prog, (void)mp, (void)settings, (void)block_x, (void)block_y, (void)runs, (void)build;
    throw GpuError(std::string("CUDA backend: ") + cuda_backend::kNotBuilt);
#endif
}

ColourDifference colour_difference(const std::vector<float>& a, const std::vector<float>& b) {
    ColourDifference d;
    size_t over = 0;
    double sum = 0.0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
        const double e = std::abs(double(a[i]) - double(b[i]));
        d.max_abs = std::max(d.max_abs, e);
        sum += e;
        over += e > 1.0 / 255.0;
    }
    if (!a.empty())
        d.mean_abs = sum / double(a.size()), d.share_over_1_255 = double(over) / double(a.size());
    return d;
}

std::vector<float> cpu_colour(const marcher::Program& prog, const marcher::MarchParams& mp,
                              const marcher::RenderSettings& settings) {
    ColourPlane cpu(settings);
    marcher::render_cpu(prog, mp, settings, cpu.view, {});
    return cpu.rgb;
}

ColourDifference gpu_against_cpu(const marcher::Program& prog, const marcher::MarchParams& mp,
                                 const marcher::RenderSettings& settings, cuda_backend::Build build,
                                 const std::vector<float>& cpu_rgb) {
    ColourPlane gpu(settings);
#ifdef MARCHLAB_HAVE_CUDA
    try {
        cuda_backend::render_cuda(prog, mp, settings, gpu.view, {8, 8}, build);
    } catch (const cuda_backend::CudaError& e) {
        throw GpuError(e.what());
    }
#else
    (void)prog, (void)mp, (void)build;
    throw GpuError(std::string("CUDA backend: ") + cuda_backend::kNotBuilt);
#endif
    return colour_difference(gpu.rgb, cpu_rgb);
}

} // namespace speedup
