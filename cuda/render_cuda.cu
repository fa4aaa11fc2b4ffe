#include "cuda/render_cuda.h"

#include "marcher/pixel_grid.h"

#include <cuda_runtime.h>

#include <chrono>
#include <cstdio>
#include <vector>

// Each compilation's inline device functions must stay its own: relocatable device code would
// let nvlink merge the exact and fast builds' copies of marcher/'s functions.
#ifdef __CUDACC_RDC__
#error                                                                                             \
    "render_cuda.cu is compiled twice with different floating-point flags; build it without relocatable device code"
#endif

// This file is compiled twice (cuda/CMakeLists.txt): as the exact build, which also holds the
// public entry points and dispatches by Build, and with MARCHLAB_CUDA_FAST as the fast one. Each
// compilation's kernel, constant memory and launch are its own (internal linkage); they meet in
// the functions named by MARCHLAB_CUDA_ENTRY.
#ifdef MARCHLAB_CUDA_FAST
#define MARCHLAB_CUDA_ENTRY(name) name##_fast
#else
#define MARCHLAB_CUDA_ENTRY(name) name##_exact
#endif

namespace cuda_backend {
namespace detail {
KernelResources kernel_resources_exact(Block block);
KernelResources kernel_resources_fast(Block block);
Timing render_cuda_exact(const marcher::Program& prog, const marcher::MarchParams& mp,
                         const marcher::RenderSettings& settings, const image::View& host,
                         Block block);
Timing render_cuda_fast(const marcher::Program& prog, const marcher::MarchParams& mp,
                        const marcher::RenderSettings& settings, const image::View& host,
                        Block block);
} // namespace detail

namespace {

// The Program's header (counts, pointers, camera, background) lives in constant memory, which
// broadcasts what every thread reads at once; its arrays (instructions, materials, lights,
// expression code), as long as the scene needs, in global memory, where a warp's threads
// reading the same instruction take one cached load; and so does a copy of its Perlin table,
// which threads read at addresses of their own (marcher::noise_table). Stored as bytes (Program
// has default member initialisers, which a __constant__ object may not).
__constant__ alignas(16) unsigned char c_program[sizeof(marcher::Program)];
static_assert(sizeof(marcher::Program) <= 64 * 1024, "the Program must fit in constant memory");

void check(cudaError_t e, const char* what) {
    if (e != cudaSuccess)
        throw CudaError(std::string("CUDA: ") + what + ": " + cudaGetErrorString(e));
}

// Device allocations released on every path.
struct DeviceBuffer {
    float* ptr = nullptr;
    size_t count = 0;
    DeviceBuffer() = default;
    DeviceBuffer(size_t n, bool wanted) : count(wanted ? n : 0) {
        if (count) check(cudaMalloc(&ptr, count * sizeof(float)), "cudaMalloc");
    }
    ~DeviceBuffer() {
        if (ptr) cudaFree(ptr);
    }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    void download(float* host) const {
        if (ptr && host)
            check(cudaMemcpy(host, ptr, count * sizeof(float), cudaMemcpyDeviceToHost),
                  "cudaMemcpy");
    }
};

// A copy of a host array on the device, released on every path.
template <class T>
struct DeviceArray {
    T* ptr = nullptr;
    DeviceArray(const T* host, int count) {
        if (count <= 0) return;
        const size_t bytes = size_t(count) * sizeof(T);
        check(cudaMalloc(&ptr, bytes), "cudaMalloc");
        check(cudaMemcpy(ptr, host, bytes, cudaMemcpyHostToDevice), "cudaMemcpy");
    }
    ~DeviceArray() {
        if (ptr) cudaFree(ptr);
    }
    DeviceArray(const DeviceArray&) = delete;
    DeviceArray& operator=(const DeviceArray&) = delete;
};

// The Program's arrays on the device, and its header pointing at them.
struct DeviceProgram {
    DeviceArray<marcher::Instr> code;
    DeviceArray<marcher::Material> materials;
    DeviceArray<marcher::Light> lights;
    DeviceArray<marcher::ExprInstr> expr;
    DeviceArray<marcher::BvhNode> bvh_nodes;
    DeviceArray<marcher::BvhItem> bvh_items;
    DeviceArray<marcher::PerlinTable> noise; // read by threads at scattered addresses (program.h)
    marcher::Program header;
    explicit DeviceProgram(const marcher::Program& p)
        : code(p.code, p.count), materials(p.materials, p.material_count),
          lights(p.lights, p.light_count), expr(p.expr, p.expr_count),
          bvh_nodes(p.bvh_nodes, p.bvh_node_count), bvh_items(p.bvh_items, p.bvh_item_count),
          noise(&p.noise, 1), header(p) {
        header.code = code.ptr, header.materials = materials.ptr, header.lights = lights.ptr;
        header.expr = expr.ptr, header.bvh_nodes = bvh_nodes.ptr, header.bvh_items = bvh_items.ptr;
        header.device_noise = noise.ptr;
    }
};

// The bytes of the Program's arrays, as DeviceProgram will allocate them.
size_t array_bytes(const marcher::Program& p) {
    return size_t(p.count) * sizeof(marcher::Instr) +
           size_t(p.material_count) * sizeof(marcher::Material) +
           size_t(p.light_count) * sizeof(marcher::Light) +
           size_t(p.expr_count) * sizeof(marcher::ExprInstr) +
           size_t(p.bvh_node_count) * sizeof(marcher::BvhNode) +
           size_t(p.bvh_item_count) * sizeof(marcher::BvhItem) + sizeof(marcher::PerlinTable);
}

// One CUDA event, destroyed on every path (also when its partner's creation throws).
struct Event {
    cudaEvent_t e = nullptr;
    Event() { check(cudaEventCreate(&e), "cudaEventCreate"); }
    ~Event() {
        if (e) cudaEventDestroy(e);
    }
    Event(const Event&) = delete;
    Event& operator=(const Event&) = delete;
};

// marcher/pixel_grid.h's thread_body at this thread's indices: the same body the tests run
// on the CPU for every thread of a launch.
__global__ void render_kernel(marcher::Frame frame, marcher::MarchParams mp, image::View out,
                              bool aovs) {
    const auto& prog = *reinterpret_cast<const marcher::Program*>(c_program);
    marcher::thread_body(prog, frame, mp, out, aovs, {int(blockIdx.x), int(blockIdx.y)},
                         {int(threadIdx.x), int(threadIdx.y)}, {int(blockDim.x), int(blockDim.y)});
}

} // namespace

#ifndef MARCHLAB_CUDA_FAST
namespace {
// The fast build has code for compute capability 9.0 and later only (sm_90, and compute_90
// PTX for later GPUs to compile): refused, with one line, anywhere else.
void check_fast_build_runs() {
    const Device d = probe();
    if (d.available && d.cc_major < 9)
        throw CudaError("CUDA backend: the fast build has code for compute capability 9.0 and "
                        "later only; this GPU is " +
                        std::to_string(d.cc_major) + "." + std::to_string(d.cc_minor));
}
} // namespace

KernelResources kernel_resources(Block block, Build build) {
    if (build == Build::Fast) {
        check_fast_build_runs();
        return detail::kernel_resources_fast(block);
    }
    return detail::kernel_resources_exact(block);
}

Timing render_cuda(const marcher::Program& prog, const marcher::MarchParams& mp,
                   const marcher::RenderSettings& settings, const image::View& host, Block block,
                   Build build) {
    if (build == Build::Fast) {
        check_fast_build_runs();
        return detail::render_cuda_fast(prog, mp, settings, host, block);
    }
    return detail::render_cuda_exact(prog, mp, settings, host, block);
}

Device probe() {
    Device d;
    int count = 0;
    const cudaError_t e = cudaGetDeviceCount(&count);
    if (e != cudaSuccess) {
        d.description = std::string("no usable CUDA driver or GPU (") + cudaGetErrorString(e) + ")";
        return d;
    }
    if (count == 0) {
        d.description = "no CUDA GPU present";
        return d;
    }
    // Never throws: a device that cannot even be queried is "not available", with the reason.
    cudaDeviceProp p{};
    int driver = 0;
    cudaError_t q = cudaGetDeviceProperties(&p, 0);
    if (q == cudaSuccess) q = cudaDriverGetVersion(&driver);
    // cudaDeviceProp lost clockRate in CUDA 13; the attribute remains.
    if (q == cudaSuccess) q = cudaDeviceGetAttribute(&d.clock_khz, cudaDevAttrClockRate, 0);
    if (q != cudaSuccess) {
        d.description =
            std::string("CUDA GPU present but not usable (") + cudaGetErrorString(q) + ")";
        return d;
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s, compute %d.%d, %d SMs, driver %d.%d", p.name, p.major,
                  p.minor, p.multiProcessorCount, driver / 1000, (driver % 1000) / 10);
    d.sm_count = p.multiProcessorCount, d.cc_major = p.major, d.cc_minor = p.minor;
    d.available = true;
    d.description = buf;
    return d;
}

#endif // MARCHLAB_CUDA_FAST

KernelResources detail::MARCHLAB_CUDA_ENTRY(kernel_resources)(Block block) {
    cudaFuncAttributes attr{};
    check(cudaFuncGetAttributes(&attr, render_kernel), "cudaFuncGetAttributes");
    KernelResources r;
    r.registers = attr.numRegs;
    r.local_bytes = int(attr.localSizeBytes);
    r.max_block_threads = attr.maxThreadsPerBlock;
    const int threads = block.x * block.y;
    if (threads < 1 || threads > r.max_block_threads) return r;
    check(
        cudaOccupancyMaxActiveBlocksPerMultiprocessor(&r.blocks_per_sm, render_kernel, threads, 0),
        "cudaOccupancyMaxActiveBlocksPerMultiprocessor");
    int sm_threads = 0;
    check(cudaDeviceGetAttribute(&sm_threads, cudaDevAttrMaxThreadsPerMultiProcessor, 0),
          "cudaDeviceGetAttribute");
    // Occupancy counts warps: a block of 48 threads holds two.
    const int warps = (threads + 31) / 32;
    r.theoretical_occupancy_pct = 100.0 * r.blocks_per_sm * warps * 32 / sm_threads;
    return r;
}

Timing detail::MARCHLAB_CUDA_ENTRY(render_cuda)(const marcher::Program& prog,
                                                const marcher::MarchParams& mp,
                                                const marcher::RenderSettings& settings,
                                                const image::View& host, Block block) {
    marcher::Frame frame;
    try {
        frame = marcher::make_frame(prog, settings);
        marcher::check_view(settings, host);
    } catch (const std::invalid_argument& e) {
        throw CudaError(std::string("CUDA backend: ") + e.what());
    }
    const Device dev = probe();
    if (!dev.available) throw CudaError("CUDA backend: " + dev.description);
    const std::string shape = std::to_string(block.x) + "x" + std::to_string(block.y);
    if (block.x < 1 || block.y < 1 || block.x * block.y > 1024)
        throw CudaError("CUDA backend: block " + shape +
                        " is not a valid thread block (1 to 1024 threads)");
    // A block the kernel's registers do not allow fails at launch with "too many resources
    // requested"; say which limit instead.
    const KernelResources res = detail::MARCHLAB_CUDA_ENTRY(kernel_resources)(block);
    if (block.x * block.y > res.max_block_threads)
        throw CudaError("CUDA backend: block " + shape + " has " +
                        std::to_string(block.x * block.y) + " threads; the render kernel uses " +
                        std::to_string(res.registers) + " registers a thread, so at most " +
                        std::to_string(res.max_block_threads) + " fit in a block on this GPU");
    const auto t0 = std::chrono::steady_clock::now();

    const size_t n = size_t(host.width) * size_t(host.height);
    // The planes' and the program's size against the device's free memory first: one clear
    // line, not an out-of-memory error from the third allocation.
    const size_t planes = 3 + (host.z ? 1 : 0) + (host.normal ? 3 : 0) + (host.mask ? 1 : 0) +
                          (host.steps ? 1 : 0) + (host.id ? 1 : 0);
    size_t free_bytes = 0, total_bytes = 0;
    check(cudaMemGetInfo(&free_bytes, &total_bytes), "cudaMemGetInfo");
    const size_t image_bytes = n * planes * sizeof(float), program_bytes = array_bytes(prog);
    if (image_bytes + program_bytes > free_bytes) {
        char msg[300];
        std::snprintf(msg, sizeof msg,
                      "CUDA backend: a %dx%d image and the scene's program (%d instructions) "
                      "need %.2f GiB of GPU memory, %.2f GiB free of %.2f GiB; render it smaller "
                      "or on the CPU",
                      host.width, host.height, prog.count,
                      double(image_bytes + program_bytes) / (1 << 30),
                      double(free_bytes) / (1 << 30), double(total_bytes) / (1 << 30));
        throw CudaError(msg);
    }
    const DeviceProgram device_prog(prog);
    check(cudaMemcpyToSymbol(c_program, &device_prog.header, sizeof(marcher::Program)),
          "cudaMemcpyToSymbol");
    DeviceBuffer rgb(3 * n, true), z(n, host.z), normal(3 * n, host.normal), mask(n, host.mask),
        steps(n, host.steps), id(n, host.id);
    image::View dev_out{host.width, host.height, rgb.ptr,   z.ptr,
                        normal.ptr, mask.ptr,    steps.ptr, id.ptr};

    const marcher::Dim2 blocks = marcher::grid_for(host.width, host.height, {block.x, block.y});
    const dim3 threads(unsigned(block.x), unsigned(block.y));
    const dim3 grid(unsigned(blocks.x), unsigned(blocks.y));
    Event start, stop;
    check(cudaEventRecord(start.e), "cudaEventRecord");
    render_kernel<<<grid, threads>>>(frame, marcher::params_for_frame(mp, frame), dev_out,
                                     host.wants_aovs());
    check(cudaGetLastError(), "render kernel launch");
    check(cudaEventRecord(stop.e), "cudaEventRecord");
    check(cudaEventSynchronize(stop.e), "render kernel");
    float ms = 0.0f;
    check(cudaEventElapsedTime(&ms, start.e, stop.e), "cudaEventElapsedTime");

    rgb.download(host.rgb), z.download(host.z), normal.download(host.normal);
    mask.download(host.mask), steps.download(host.steps), id.download(host.id);
    Timing t;
    t.kernel_ms = ms;
    t.total_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return t;
}

} // namespace cuda_backend
