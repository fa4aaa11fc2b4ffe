// The reproduction of the paper's Table 1 as data, and its three renderings: table.md (for
// people: a header saying how it was made, the table, notes), table.csv (for the plot and for
// comparisons: one row per resolution and block, or one per resolution without a GPU) and
// meta.json (everything, every individual timing included).
#pragma once

#include "experiments/speedup/gpu_device.h"
#include "experiments/speedup/measure.h"
#include "experiments/speedup/ncu_profile.h"
#include "experiments/speedup/timings.h"
#include "experiments/speedup/work_count.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace speedup {

struct GpuRow {
    int block_x = 8, block_y = 8;
    cuda_backend::Build build = cuda_backend::Build::Exact; // which compilation of the kernel
    Timings kernel_ms;
    std::optional<NcuMetrics> ncu;            // absent when ncu was not run
    std::optional<KernelOccupancy> occupancy; // registers, occupancy API; absent without a GPU
};

struct SizeResult {
    int size = 0; // square image side
    Timings serial_s, parallel_s;
    Work work;
    std::vector<GpuRow> gpu; // empty without a usable GPU
    // Each GPU build's colour image against the CPU's at this size (measure.h), or why not.
    struct Agreement {
        cuda_backend::Build build = cuda_backend::Build::Exact;
        ColourDifference diff;
        std::string error; // non-empty: not measured, and why
    };
    std::vector<Agreement> agreement;
};

struct Report {
    // Provenance
    std::string command, commit, host, device, date;
    int threads = 0;           // of the parallel CPU runs
    nlohmann::json parameters; // scene, sizes, blocks, spp, runs, march, ...
    nlohmann::json build;      // run_info::build_json()
    // Results
    int spp = 0;
    std::int64_t flops_per_evaluation = 0;
    double fp32_peak_gflops = 0.0; // 0: no GPU, or an unknown architecture
    std::vector<SizeResult> sizes;
    std::string gpu_missing;        // "GPU rows missing: <why>", or empty
    std::vector<std::string> notes; // everything else worth saying (ncu, checks, the plot)

    bool has_gpu_rows() const;
};

std::string to_csv(const Report& r);
std::string to_markdown(const Report& r);
nlohmann::json to_json(const Report& r);

} // namespace speedup
