// Branch efficiency and occupancy of the render kernel from Nsight Compute (the paper's last two
// columns), measured by running `ncu` on a GPU-only `marchlab speedup` of one configuration. The
// nvprof metrics the paper used map to:
//   branch efficiency      smsp__sass_average_branch_targets_threads_uniform.pct
//   achieved occupancy     sm__warps_active.avg.pct_of_peak_sustained_active
//   theoretical occupancy  sm__maximum_warps_per_active_cycle_pct
#pragma once

#include <string>
#include <vector>

namespace speedup {

struct NcuMetrics {
    bool ok = false;
    double branch_efficiency = 0.0;     // percent
    double achieved_occupancy = 0.0;    // percent of the SM's warp slots
    double theoretical_occupancy = 0.0; // percent
    std::string error;                  // why not, when !ok: one line
};

// The metric list passed to `ncu --metrics`.
std::string ncu_metric_list();

// Reads the three metrics from `ncu --csv` output (its details page: one row per metric, with
// "Metric Name" and "Metric Value" columns). Missing metrics leave ok false, naming them.
NcuMetrics parse_ncu_csv(const std::string& text);

// Profiles the first render_kernel launch of `marchlab_binary args...` (a one-configuration
// `marchlab speedup`, see speedup_command.cpp) with `ncu`, the whole run limited to timeout_s.
NcuMetrics profile_render(const std::string& ncu, const std::string& marchlab_binary,
                          const std::vector<std::string>& args, int timeout_s);

} // namespace speedup
