#include "experiments/speedup/measure.h"

#include "experiments/render/backend.h"

#include <cmath>

namespace speedup {

Timings time_cpu(const scene::Scene& s, const marcher::MarchParams& mp, int threads, int runs,
                 std::int64_t* steps) {
    render::Request req;
    req.backend = render::Backend::Cpu;
    req.march = mp;
    req.threads = threads;
    Timings t;
    for (int i = 0; i < runs; ++i) {
        const render::Outcome o = render::render_scene(s, req);
        t.samples.push_back(o.seconds);
        // Outcome keeps the mean; the product is an integer well inside double's exact range.
        if (steps) *steps = std::llround(o.mean_steps * double(o.rays));
    }
    return t;
}

Timings time_gpu(const scene::Scene& s, const marcher::MarchParams& mp, int block_x, int block_y,
                 int runs) {
    render::Request req;
    req.backend = render::Backend::Cuda;
    req.march = mp;
    req.block_x = block_x, req.block_y = block_y;
    render::render_scene(s, req);
    Timings t;
    for (int i = 0; i < runs; ++i) t.samples.push_back(render::render_scene(s, req).kernel_ms);
    return t;
}

} // namespace speedup
