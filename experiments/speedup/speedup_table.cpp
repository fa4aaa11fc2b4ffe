#include "experiments/speedup/speedup_table.h"

#include "experiments/common/format.h"

#include <cstdio>
#include <sstream>

namespace speedup {
namespace {

using text_file::fmt;

std::string block_name(const GpuRow& g) {
    return std::to_string(g.block_x) + "x" + std::to_string(g.block_y);
}

std::string csv_quote(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

double gflop(const Report& r, const SizeResult& s) {
    return double(s.work.evaluations()) * double(r.flops_per_evaluation) * 1e-9;
}

// A CPU median, or "" where the CPU was not timed (--cpu-runs 0).
std::string seconds(const Timings& t, const char* format) {
    return t.empty() ? std::string() : fmt(format, t.median());
}

// Every quantity of one table row; GPU fields empty for a CPU-only row.
struct Cells {
    std::string block, build, gpu_med, gpu_min, gpu_max, vs_serial, vs_parallel, branch, achieved,
        theoretical, registers, local_bytes, api_occupancy, gflops, peak_pct;
};

Cells cells(const Report& r, const SizeResult& s, const GpuRow* g) {
    Cells c;
    if (!g) return c;
    c.block = block_name(*g);
    c.build = cuda_backend::build_name(g->build);
    const double ms = g->kernel_ms.median();
    c.gpu_med = fmt("%.4f", ms), c.gpu_min = fmt("%.4f", g->kernel_ms.min());
    c.gpu_max = fmt("%.4f", g->kernel_ms.max());
    if (ms > 0.0) {
        if (!s.serial_s.empty()) c.vs_serial = fmt("%.1f", s.serial_s.median() * 1e3 / ms);
        if (!s.parallel_s.empty()) c.vs_parallel = fmt("%.1f", s.parallel_s.median() * 1e3 / ms);
        const double rate = gflop(r, s) / (ms * 1e-3);
        c.gflops = fmt("%.1f", rate);
        if (r.fp32_peak_gflops > 0.0) c.peak_pct = fmt("%.2f", 100.0 * rate / r.fp32_peak_gflops);
    }
    if (g->ncu && g->ncu->ok) {
        c.branch = fmt("%.2f", g->ncu->branch_efficiency);
        c.achieved = fmt("%.2f", g->ncu->achieved_occupancy);
        c.theoretical = fmt("%.2f", g->ncu->theoretical_occupancy);
    }
    if (g->occupancy) {
        c.registers = std::to_string(g->occupancy->registers);
        c.local_bytes = std::to_string(g->occupancy->local_bytes);
        c.api_occupancy = fmt("%.2f", g->occupancy->theoretical_occupancy_pct);
    }
    return c;
}

nlohmann::json agreement_json(const SizeResult& s) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& a : s.agreement)
        out.push_back(
            a.error.empty()
                ? nlohmann::json{{"build", cuda_backend::build_name(a.build)},
                                 {"max_abs", a.diff.max_abs},
                                 {"mean_abs", a.diff.mean_abs},
                                 {"share_over_1_255", a.diff.share_over_1_255}}
                : nlohmann::json{{"build", cuda_backend::build_name(a.build)}, {"error", a.error}});
    return out;
}

} // namespace

bool Report::has_gpu_rows() const {
    for (const auto& s : sizes)
        if (!s.gpu.empty()) return true;
    return false;
}

std::string to_csv(const Report& r) {
    std::ostringstream o;
    o << "resolution,block,build,spp,gpu_kernel_ms_median,gpu_kernel_ms_min,gpu_kernel_ms_max,"
         "cpu_serial_s,cpu_parallel_s,cpu_threads,speedup_vs_serial,speedup_vs_parallel,"
         "branch_efficiency_pct,achieved_occupancy_pct,theoretical_occupancy_pct,"
         "registers_per_thread,local_bytes_per_thread,api_theoretical_occupancy_pct,"
         "sdf_evaluations,gflop,gpu_gflops,fp32_peak_pct,note\n";
    for (const auto& s : r.sizes) {
        auto row = [&](const GpuRow* g) {
            const Cells c = cells(r, s, g);
            o << s.size << "x" << s.size << "," << c.block << "," << c.build << "," << r.spp << ","
              << c.gpu_med << "," << c.gpu_min << "," << c.gpu_max << ","
              << seconds(s.serial_s, "%.4f") << "," << seconds(s.parallel_s, "%.4f") << ","
              << r.threads << "," << c.vs_serial << "," << c.vs_parallel << "," << c.branch << ","
              << c.achieved << "," << c.theoretical << "," << c.registers << "," << c.local_bytes
              << "," << c.api_occupancy << "," << s.work.evaluations() << ","
              << fmt("%.3f", gflop(r, s)) << "," << c.gflops << "," << c.peak_pct << ","
              << csv_quote(g ? "" : r.gpu_missing) << "\n";
        };
        if (s.gpu.empty()) row(nullptr);
        for (const auto& g : s.gpu) row(&g);
    }
    return o.str();
}

std::string to_markdown(const Report& r) {
    std::ostringstream o;
    o << "# Speedup table (the paper's Table 1)\n\n"
      << "- command: `" << r.command << "`\n"
      << "- commit: " << r.commit << "\n"
      << "- host: " << r.host << "\n"
      << "- CPU threads of the parallel runs: " << r.threads << "\n"
      << "- device: " << r.device << "\n"
      << "- date: " << r.date << "\n"
      << "- parameters: `" << r.parameters.dump() << "`\n\n";
    o << "| Resolution | Block | Build | spp | GPU kernel ms, median [min, max] | CPU serial s | "
         "CPU parallel s | Speedup vs serial | Speedup vs parallel | Branch eff. % | A/T "
         "occupancy % | Regs, theor. occupancy % (API) | GFLOP | GFLOP/s | % FP32 peak |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : r.sizes) {
        auto row = [&](const GpuRow* g) {
            const Cells c = cells(r, s, g);
            const auto dash = [](const std::string& v) { return v.empty() ? "-" : v; };
            o << "| " << s.size << "x" << s.size << " | " << dash(c.block) << " | " << dash(c.build)
              << " | " << r.spp << " | "
              << (g ? c.gpu_med + " [" + c.gpu_min + ", " + c.gpu_max + "]" : std::string("-"))
              << " | " << dash(seconds(s.serial_s, "%.3f")) << " | "
              << dash(seconds(s.parallel_s, "%.3f")) << " | " << dash(c.vs_serial) << " | "
              << dash(c.vs_parallel) << " | " << dash(c.branch) << " | "
              << (c.achieved.empty() ? "-" : c.achieved + "/" + c.theoretical) << " | "
              << (c.registers.empty() ? "-" : c.registers + ", " + c.api_occupancy) << " | "
              << fmt("%.3f", gflop(r, s)) << " | " << dash(c.gflops) << " | " << dash(c.peak_pct)
              << " |\n";
        };
        if (s.gpu.empty()) row(nullptr);
        for (const auto& g : s.gpu) row(&g);
    }
    o << "\n## FP32 work\n\n"
      << "Work = SDF evaluations x " << r.flops_per_evaluation
      << " flops per evaluation (experiments/speedup/work_count.h: a static count per Program "
         "instruction). Evaluations: the march steps of every colour ray, plus each hit's "
         "surface work as the march parameters do it: gradient evaluations (hit refinement and "
         "AD normals), each counted as "
      << speedup::kGradientEvaluationCost
      << " evaluations (the value and three tangent components: an estimate, not a bound; "
         "work_count.h), or 6 evaluations of d a hit for central-difference normals.\n\n"
      << "| Resolution | rays | march evaluations | hits | gradient evaluations | central "
         "probes | evaluations | GFLOP |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : r.sizes)
        o << "| " << s.size << "x" << s.size << " | " << s.work.rays << " | "
          << s.work.march_evaluations << " | " << s.work.hits << " | "
          << s.work.gradient_evaluations << " | " << s.work.probe_evaluations << " | "
          << s.work.evaluations() << " | " << fmt("%.3f", gflop(r, s)) << " |\n";
    bool any_agreement = false;
    for (const auto& s : r.sizes) any_agreement |= !s.agreement.empty();
    if (any_agreement) {
        o << "\n## GPU images against the CPU's\n\n"
          << "Each build's colour image (block 8x8) against render_cpu's, channel by channel: "
             "the exact build should differ only where the math libraries round differently; "
             "the fast one (`--use_fast_math`) as its approximations move it.\n\n"
          << "| Resolution | Build | max abs difference | mean abs difference | channels off by "
             "> 1/255 |\n"
          << "|---|---|---|---|---|\n";
        for (const auto& s : r.sizes)
            for (const auto& a : s.agreement) {
                o << "| " << s.size << "x" << s.size << " | " << cuda_backend::build_name(a.build)
                  << " | ";
                if (!a.error.empty())
                    o << "not measured: " << a.error << " | - | - |\n";
                else
                    o << fmt("%.3g", a.diff.max_abs) << " | " << fmt("%.3g", a.diff.mean_abs)
                      << " | " << fmt("%.4f %%", 100.0 * a.diff.share_over_1_255) << " |\n";
            }
    }
    o << "\nFP32 peak: "
      << (r.fp32_peak_gflops > 0.0 ? fmt("%.0f GFLOP/s", r.fp32_peak_gflops)
                                   : std::string("unknown (no GPU)"))
      << " (SM count x FP32 lanes per SM x 2 x peak clock).\n";
    if (!r.notes.empty() || !r.gpu_missing.empty()) {
        o << "\n## Notes\n\n";
        if (!r.gpu_missing.empty()) o << "- **" << r.gpu_missing << "**\n";
        for (const auto& n : r.notes) o << "- " << n << "\n";
    }
    return o.str();
}

nlohmann::json to_json(const Report& r) {
    nlohmann::json sizes = nlohmann::json::array();
    for (const auto& s : r.sizes) {
        nlohmann::json gpu = nlohmann::json::array();
        for (const auto& g : s.gpu) {
            nlohmann::json j = {{"block", block_name(g)},
                                {"build", cuda_backend::build_name(g.build)},
                                {"kernel_ms", g.kernel_ms.samples},
                                {"kernel_ms_median", g.kernel_ms.median()}};
            if (g.ncu)
                j["ncu"] =
                    g.ncu->ok
                        ? nlohmann::json{{"branch_efficiency_pct", g.ncu->branch_efficiency},
                                         {"achieved_occupancy_pct", g.ncu->achieved_occupancy},
                                         {"theoretical_occupancy_pct",
                                          g.ncu->theoretical_occupancy}}
                        : nlohmann::json{{"error", g.ncu->error}};
            if (g.occupancy)
                j["kernel"] = {
                    {"registers_per_thread", g.occupancy->registers},
                    {"local_bytes_per_thread", g.occupancy->local_bytes},
                    {"max_block_threads", g.occupancy->max_block_threads},
                    {"blocks_per_sm", g.occupancy->blocks_per_sm},
                    {"theoretical_occupancy_pct", g.occupancy->theoretical_occupancy_pct}};
            gpu.push_back(j);
        }
        sizes.push_back({{"size", s.size},
                         {"cpu_serial_s", s.serial_s.samples},
                         {"cpu_parallel_s", s.parallel_s.samples},
                         {"work",
                          {{"rays", s.work.rays},
                           {"march_evaluations", s.work.march_evaluations},
                           {"hits", s.work.hits},
                           {"gradient_evaluations", s.work.gradient_evaluations},
                           {"probe_evaluations", s.work.probe_evaluations},
                           {"gradient_evaluation_cost", speedup::kGradientEvaluationCost},
                           {"evaluations", s.work.evaluations()},
                           {"gflop", gflop(r, s)}}},
                         {"gpu", gpu},
                         {"agreement", agreement_json(s)}});
    }
    return {{"command", r.command},
            {"build", r.build},
            {"host", r.host},
            {"threads", r.threads},
            {"device", r.device},
            {"date", r.date},
            {"parameters", r.parameters},
            {"flops_per_evaluation", r.flops_per_evaluation},
            {"fp32_peak_gflops", r.fp32_peak_gflops},
            {"gpu_rows", r.has_gpu_rows()},
            {"gpu_missing", r.gpu_missing},
            {"notes", r.notes},
            {"sizes", sizes}};
}

} // namespace speedup
