// The render kernel's resources as the CUDA runtime reports them, and the launches they rule
// out: a block beyond the kernel's register budget is refused with a line naming the limit,
// not a "too many resources requested" launch failure. Exits 77 (CTest's skip code here) with
// the reason when no GPU is usable.
#include "cuda/render_cuda.h"
#include "marcher/compile.h"
#include "marcher/preset.h"
#include "scenes/loader.h"
#include "tests/support/gpu.h"
#include "tests/support/test_paths.h"

#include <cstdio>
#include <string>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const std::string& what) {
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    failures += ok ? 0 : 1;
}

// The message of the CudaError a render with this block throws, or "" if it renders.
std::string render_error(cuda_backend::Block block) {
    scene::Scene s = scene::load_scene(std::string(test::kSourceDir) + "/scenes/spheres.json");
    s.image.width = 64, s.image.height = 48, s.image.spp = 1;
    const auto prog = marcher::compile(s);
    std::vector<float> rgb(3 * 64 * 48);
    image::View v;
    v.width = 64, v.height = 48, v.rgb = rgb.data();
    try {
        cuda_backend::render_cuda(*prog, marcher::precise_preset().march, s.image, v, block);
    } catch (const cuda_backend::CudaError& e) {
        return e.what();
    }
    return "";
}

} // namespace

int main() {
    test::gpu_or_skip();
    const cuda_backend::KernelResources r = cuda_backend::kernel_resources({8, 8});
    std::printf("render kernel: %d registers, %d bytes local memory a thread, at most %d threads "
                "a block; 8x8: %d blocks an SM, theoretical occupancy %.2f %%\n",
                r.registers, r.local_bytes, r.max_block_threads, r.blocks_per_sm,
                r.theoretical_occupancy_pct);

    // Every GPU since sm_50 has 64K 32-bit registers an SM and 255 at most a thread; the
    // resident blocks cannot hold more registers than that.
    expect(r.registers > 0 && r.registers <= 255, "registers a thread within (0, 255]");
    expect(long(r.blocks_per_sm) * 64 * r.registers <= 65536,
           "resident 8x8 blocks fit the 64K-register file");
    expect(r.blocks_per_sm >= 1, "an 8x8 block is resident");
    expect(r.theoretical_occupancy_pct > 0.0 && r.theoretical_occupancy_pct <= 100.0,
           "theoretical occupancy within (0, 100] %");
    expect(r.max_block_threads >= 256 && r.max_block_threads <= 1024,
           "the paper's blocks (up to 256 threads) launch");

    // The launches the limits rule out, each refused with the limit named.
    expect(render_error({8, 8}).empty(), "an 8x8 render runs");
    expect(render_error({0, 8}).find("not a valid thread block") != std::string::npos,
           "a 0x8 block is refused");
    if (r.max_block_threads < 1024) {
        const std::string e = render_error({32, 32});
        expect(e.find("registers") != std::string::npos &&
                   e.find(std::to_string(r.max_block_threads)) != std::string::npos,
               "a 32x32 block beyond the register budget is refused naming it: " + e);
    } else {
        std::printf("(32x32 fits this kernel: the register-limit refusal is not exercised)\n");
    }
    // The fast build (--use_fast_math): its own kernel, with code for compute 9.0 on, refused
    // with one line below it.
    const cuda_backend::Device d = cuda_backend::probe();
    if (d.cc_major >= 9) {
        const cuda_backend::KernelResources f =
            cuda_backend::kernel_resources({8, 8}, cuda_backend::Build::Fast);
        std::printf("fast build: %d registers, %d bytes local memory a thread\n", f.registers,
                    f.local_bytes);
        expect(f.registers > 0 && f.registers <= 255 && f.blocks_per_sm >= 1,
               "the fast build's kernel is resident in 8x8 blocks");
    } else {
        bool refused = false;
        try {
            cuda_backend::kernel_resources({8, 8}, cuda_backend::Build::Fast);
        } catch (const cuda_backend::CudaError& e) {
            refused = std::string(e.what()).find("compute capability 9.0") != std::string::npos;
        }
        expect(refused, "the fast build is refused below compute 9.0, naming why");
    }
    return failures == 0 ? 0 : 1;
}
