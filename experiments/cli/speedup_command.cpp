#include "experiments/cli/speedup_command.h"

#include "experiments/cli/common_options.h"
#include "experiments/cli/march_options.h"
#include "experiments/cli/option_checks.h"
#include "experiments/common/locations.h"
#include "experiments/common/run_info.h"
#include "experiments/common/text_file.h"
#include "experiments/speedup/gpu_device.h"
#include "experiments/speedup/measure.h"
#include "experiments/speedup/ncu_profile.h"
#include "experiments/speedup/speedup_table.h"
#include "experiments/speedup/work_count.h"
#include "marcher/compile.h"
#include "reference/common/run_program.h"
#include "scenes/loader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct SpeedupArgs {
    std::string scene; // the shipped spheres.json when empty
    std::string out;   // locations::default_out("speedup") when empty
    std::vector<int> sizes = {256, 512, 1024};
    std::vector<std::string> blocks = {"8x8", "16x16", "32x8", "128x1", "256x1"};
    std::vector<std::string> builds = {"exact", "fast"}; // cuda_backend::Build by name
    int spp = 8;
    int runs = 10;
    int cpu_runs = 3;
    int ncu_timeout = 120;
    int ncu_budget = 0; // seconds for all ncu runs together; 0: no limit
    bool no_ncu = false;
    bool no_plot = false;
    MarchOptions march;
    bool quiet = false;
};

struct Block {
    int x = 0, y = 0;
};

Block parse_block(const std::string& s) {
    Block b;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%dx%d%c", &b.x, &b.y, &tail) != 2 || b.x < 1 || b.y < 1 ||
        b.x > 1024 || b.y > 1024 || b.x * b.y > 1024)
        throw CommandError("--blocks " + s + ": expected WxH with 1 to 1024 threads, e.g. 8x8");
    return b;
}

// The march options as typed on this command line, whatever add_march_options defines (found
// by adding them to a scratch App), to hand on to the profiled run so that it marches exactly
// as the timed one.
std::vector<std::string> typed_march_options(const CLI::App& cmd) {
    CLI::App scratch;
    MarchOptions unused;
    add_march_options(&scratch, unused);
    std::vector<std::string> out;
    for (const CLI::Option* o : scratch.get_options()) {
        const CLI::Option* typed = cmd.get_option_no_throw(o->get_name());
        if (!typed || typed->count() == 0) continue;
        if (typed->get_expected_max() == 0) { // a flag: no value follows it
            out.push_back(typed->get_name());
            continue;
        }
        for (const auto& v : typed->results()) out.insert(out.end(), {typed->get_name(), v});
    }
    return out;
}

// The arguments of the run ncu profiles for one GPU configuration: this command itself on that
// one configuration, GPU only (no CPU rows, ncu or plot), into a scratch directory. Its first
// render_kernel launch is the one profiled.
std::vector<std::string> profile_args(const SpeedupArgs& a, const std::vector<std::string>& march,
                                      int size, const std::string& block,
                                      const std::string& scratch) {
    std::vector<std::string> args = {
        "speedup",    a.scene, "--sizes",  std::to_string(size),  "--blocks", block,
        "--builds",   "exact", "--spp",    std::to_string(a.spp), "--runs",   "1",
        "--cpu-runs", "0",     "--no-ncu", "--no-plot",           "-q",       "--out",
        scratch};
    args.insert(args.end(), march.begin(), march.end());
    return args;
}

// speedup.png from table.csv, drawn by the shipped speedup_plot.py (found as
// experiments/common/locations.h says) under a temporary name and renamed into place; a
// failure, or no script, is a note (and a warning), not an error.
void draw_plot(const std::string& csv, const std::string& out, std::vector<std::string>& notes) {
    std::error_code ec;
    std::string script;
    try {
        script = locations::speedup_plot().string();
    } catch (const locations::NotFound& e) {
        notes.push_back(std::string("speedup.png not drawn: ") + e.what());
        std::fprintf(stderr, "marchlab: warning: %s\n", notes.back().c_str());
        return;
    }
    const std::string png = (fs::path(out) / "speedup.png").string();
    const std::string tmp_png =
        (fs::path(out) / ("speedup.tmp-" + std::to_string(::getpid()) + ".png")).string();
    // The python3 on PATH first (a GPU machine's may be the only one with matplotlib), then
    // Debian's (a venv on PATH may lack it).
    std::string failures;
    bool drawn = false;
    for (const std::string python : {"python3", "/usr/bin/python3"}) {
        const auto r = reference::run_program({python, script, csv, tmp_png}, 120);
        if (r.status == 0 && fs::exists(tmp_png)) {
            drawn = true;
            break;
        }
        failures += (failures.empty() ? "" : "; ") + python + ": " + r.output.substr(0, 200);
    }
    if (drawn) {
        fs::rename(tmp_png, png, ec);
        if (ec) notes.push_back("speedup.png: cannot rename into place (" + ec.message() + ")");
    } else {
        fs::remove(tmp_png, ec);
        notes.push_back("speedup.png not drawn: " + script + " failed (" + failures + ")");
        std::fprintf(stderr, "marchlab: warning: %s\n", notes.back().c_str());
    }
}

void write_outputs(const speedup::Report& rep, const std::string& out, bool quiet, bool no_plot,
                   std::vector<std::string>& notes) {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw CommandError(out + ": cannot create the output directory (" + ec.message() + ")");
    const std::string csv = (fs::path(out) / "table.csv").string();
    text_file::write_atomically(csv, to_csv(rep));
    if (no_plot) {
        notes.push_back("speedup.png not drawn (--no-plot)");
        fs::remove(fs::path(out) / "speedup.png", ec); // a stale plot would not match the table
    } else {
        draw_plot(csv, out, notes);
    }
    speedup::Report final_rep = rep;
    final_rep.notes = notes;
    text_file::write_atomically((fs::path(out) / "table.md").string(), to_markdown(final_rep));
    text_file::write_atomically((fs::path(out) / "meta.json").string(),
                                to_json(final_rep).dump(2) + "\n");
    if (!quiet)
        std::printf("wrote %s/{table.md,table.csv,%smeta.json}\n", out.c_str(),
                    no_plot ? "" : "speedup.png,");
}

void run_speedup(SpeedupArgs a, const std::vector<std::string>& march_args, const Invocation& inv) {
    // Progress reaches a log line by line, so a run stopped by a time limit still shows how far
    // it got.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    // Every argument is checked before any work, so a bad one writes nothing.
    try {
        if (a.scene.empty()) a.scene = locations::shipped_scene("spheres.json", "SCENE").string();
    } catch (const locations::NotFound& e) {
        throw CommandError(std::string("speedup: ") + e.what());
    }
    if (a.out.empty()) a.out = locations::default_out("speedup").string();
    std::vector<Block> blocks;
    for (const auto& b : a.blocks) blocks.push_back(parse_block(b));
    if (blocks.empty()) throw CommandError("--blocks: at least one block is needed");
    std::vector<cuda_backend::Build> builds; // in the order given, each once
    for (const auto& b : a.builds) {
        const auto build = b == "fast" ? cuda_backend::Build::Fast : cuda_backend::Build::Exact;
        if (std::find(builds.begin(), builds.end(), build) == builds.end()) builds.push_back(build);
    }
    if (builds.empty()) throw CommandError("--builds: at least one build is needed");
    if (a.sizes.empty()) throw CommandError("--sizes: at least one size is needed");
    if (fs::exists(a.out) && !fs::is_directory(a.out))
        throw CommandError("--out " + a.out + ": exists and is not a directory");
    scene::Scene base;
    try {
        base = scene::load_scene(a.scene);
    } catch (const scene::SceneError& e) {
        throw CommandError(e.what());
    }
    const marcher::Preset preset = a.march.preset_with_overrides();
    const marcher::MarchParams& mp = preset.march;

    const speedup::GpuDevice gpu = speedup::probe_gpu();
    const std::string ncu = a.no_ncu ? "" : reference::find_program("ncu");
    const int threads = int(std::thread::hardware_concurrency());

    speedup::Report rep;
    rep.command = run_info::command_line(inv.argc, inv.argv);
    rep.build = run_info::build_json();
    rep.commit = rep.build["commit"].get<std::string>();
    rep.host = run_info::host_description();
    rep.threads = threads;
    rep.device = gpu.available ? gpu.description : "none (" + gpu.description + ")";
    rep.date = run_info::utc_now();
    rep.spp = a.spp;
    rep.fp32_peak_gflops = gpu.available ? speedup::fp32_peak_gflops(gpu) : 0.0;
    rep.parameters = {{"scene", a.scene},
                      {"sizes", a.sizes},
                      {"blocks", a.blocks},
                      {"builds", a.builds},
                      {"spp", a.spp},
                      {"gpu_runs", a.runs},
                      {"cpu_runs", a.cpu_runs},
                      {"preset", a.march.preset},
                      {"march", run_info::to_json(mp)},
                      {"compile", run_info::to_json(preset.compile)},
                      {"ncu", ncu.empty() ? nlohmann::json() : nlohmann::json(ncu)},
                      {"ncu_timeout_s", a.ncu_timeout},
                      {"ncu_budget_s", a.ncu_budget},
                      {"march_options", march_args}};
    if (!gpu.available)
        rep.gpu_missing = "GPU rows missing: " + gpu.description +
                          " (CPU rows only; run experiments/gpu/run.sh on a GPU machine)";
    std::vector<std::string> notes;
    // The fast build has code for compute capability 9.0 and later only (cuda/render_cuda.h).
    if (gpu.available && gpu.cc_major < 9 &&
        std::find(builds.begin(), builds.end(), cuda_backend::Build::Fast) != builds.end()) {
        builds.erase(std::find(builds.begin(), builds.end(), cuda_backend::Build::Fast));
        notes.push_back("fast build not timed: it has code for compute capability 9.0 and later "
                        "only, and this GPU is " +
                        std::to_string(gpu.cc_major) + "." + std::to_string(gpu.cc_minor));
    }
    if (gpu.available && ncu.empty())
        notes.push_back(a.no_ncu ? "branch efficiency and occupancy not measured (--no-ncu)"
                                 : "branch efficiency and occupancy not measured: ncu (Nsight "
                                   "Compute) is not on PATH");
    if (!gpu.available && !a.quiet) std::fprintf(stderr, "marchlab: %s\n", rep.gpu_missing.c_str());

    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const std::string profile_dir =
        (fs::temp_directory_path() / ("marchlab-ncu-" + std::to_string(::getpid()))).string();
    double ncu_seconds = 0.0; // spent so far, against --ncu-budget
    std::vector<std::string> gpu_failures;
    bool budget_spent = false;
    std::unique_ptr<marcher::CompiledProgram> prog; // one compile; each size is a render setting
    try {
        prog = marcher::compile(base, preset.compile);
    } catch (const marcher::CompileError& e) {
        throw CommandError(e.what());
    }
    rep.parameters["compile"] = run_info::to_json(prog->options); // what it applied
    rep.flops_per_evaluation = speedup::flops_per_evaluation(*prog);
    for (const int size : a.sizes) {
        const marcher::RenderSettings settings{size, size, a.spp, base.image.seed};
        speedup::SizeResult res;
        res.size = size;
        res.work = speedup::count_work(*prog, mp, settings);
        if (a.cpu_runs > 0) {
            std::int64_t steps = 0;
            res.serial_s = speedup::time_cpu(*prog, mp, settings, 1, a.cpu_runs, &steps);
            res.parallel_s = speedup::time_cpu(*prog, mp, settings, 0, a.cpu_runs);
            if (res.work.march_evaluations != steps)
                notes.push_back(std::to_string(size) + "^2: the work count's " +
                                std::to_string(res.work.march_evaluations) +
                                " march evaluations differ from the renderer's " +
                                std::to_string(steps) + " steps");
        }
        if (!a.quiet)
            std::printf("%dx%d, %d spp: cpu serial %.3f s, parallel %.3f s (%d threads), %.3f "
                        "GFLOP\n",
                        size, size, a.spp, res.serial_s.median(), res.parallel_s.median(), threads,
                        double(res.work.evaluations()) * double(rep.flops_per_evaluation) * 1e-9);
        for (size_t i = 0; gpu.available && i < blocks.size(); ++i)
            for (const cuda_backend::Build build : builds) {
                const std::string config = std::to_string(size) + "^2 " + a.blocks[i] + " " +
                                           cuda_backend::build_name(build);
                speedup::GpuRow row;
                row.block_x = blocks[i].x, row.block_y = blocks[i].y, row.build = build;
                // A CUDA error in one configuration costs that row, not the other measurements.
                try {
                    row.kernel_ms = speedup::time_gpu(*prog, mp, settings, row.block_x, row.block_y,
                                                      a.runs, build);
                } catch (const speedup::GpuError& e) {
                    gpu_failures.push_back(config + ": " + e.what());
                    notes.push_back("GPU row missing, " + gpu_failures.back());
                    std::fprintf(stderr, "marchlab: %s\n", notes.back().c_str());
                    continue;
                }
                row.occupancy = speedup::kernel_occupancy(row.block_x, row.block_y, build);
                // ncu profiles the exact build: the profiled run is this command on one
                // configuration, and its launches are the exact kernel's.
                const int left = a.ncu_budget > 0 ? a.ncu_budget - int(ncu_seconds) : a.ncu_timeout;
                if (build == cuda_backend::Build::Exact && !ncu.empty()) {
                    if (left < 5) {
                        if (!budget_spent)
                            notes.push_back("ncu skipped from " + config +
                                            " on: the --ncu-budget of " +
                                            std::to_string(a.ncu_budget) + " s was spent");
                        budget_spent = true;
                    } else {
                        const auto t0 = std::chrono::steady_clock::now();
                        row.ncu = speedup::profile_render(
                            ncu, self, profile_args(a, march_args, size, a.blocks[i], profile_dir),
                            std::min(a.ncu_timeout, left));
                        ncu_seconds +=
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                                .count();
                        if (!row.ncu->ok)
                            notes.push_back(config + ": ncu gave no metrics: " + row.ncu->error);
                    }
                }
                if (!a.quiet)
                    std::printf("%dx%d, block %s, %s build: kernel %.4f ms median [%.4f, %.4f], "
                                "%d registers, theoretical occupancy %.1f %%%s\n",
                                size, size, a.blocks[i].c_str(), cuda_backend::build_name(build),
                                row.kernel_ms.median(), row.kernel_ms.min(), row.kernel_ms.max(),
                                row.occupancy ? row.occupancy->registers : 0,
                                row.occupancy ? row.occupancy->theoretical_occupancy_pct : 0.0,
                                row.ncu && row.ncu->ok ? ", ncu ok" : "");
                res.gpu.push_back(row);
            }
        // each build's image against the CPU's, once per size (not where the CPU is not run,
        // as in the GPU-only run ncu profiles)
        const std::vector<float> cpu_rgb = gpu.available && a.cpu_runs > 0
                                               ? speedup::cpu_colour(*prog, mp, settings)
                                               : std::vector<float>();
        for (const cuda_backend::Build build : builds) {
            if (cpu_rgb.empty()) break;
            speedup::SizeResult::Agreement ag;
            ag.build = build;
            try {
                ag.diff = speedup::gpu_against_cpu(*prog, mp, settings, build, cpu_rgb);
            } catch (const speedup::GpuError& e) {
                ag.error = e.what();
            }
            if (!a.quiet && ag.error.empty())
                std::printf("%dx%d, %s build against the CPU: max |d rgb| %.3g, mean %.3g, "
                            "%.4f %% of channels over 1/255\n",
                            size, size, cuda_backend::build_name(build), ag.diff.max_abs,
                            ag.diff.mean_abs, 100.0 * ag.diff.share_over_1_255);
            res.agreement.push_back(ag);
        }
        rep.sizes.push_back(res);
    }
    std::error_code ec;
    fs::remove_all(profile_dir, ec);
    try {
        write_outputs(rep, a.out, a.quiet, a.no_plot, notes);
    } catch (const std::runtime_error& e) {
        throw CommandError(e.what());
    }
    if (!gpu_failures.empty())
        throw CommandError(std::to_string(gpu_failures.size()) +
                           " GPU configuration(s) failed (the table's notes say which and why), "
                           "the first: " +
                           gpu_failures.front());
}

} // namespace

void add_speedup_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<SpeedupArgs>();
    CLI::App* cmd = app.add_subcommand(
        "speedup", "Reproduce the paper's Table 1: GPU render-kernel time per resolution and "
                   "thread block against the serial and parallel CPU marcher, branch efficiency "
                   "and occupancy (with ncu), and the FP32 work; writes table.md, table.csv, "
                   "speedup.png and meta.json");
    cmd->add_option("scene", args->scene,
                    "Scene file (default: the shipped spheres.json, the paper's timing scene)");
    cmd->add_option("--out", args->out,
                    "Output directory (default: " + locations::default_out("speedup").string() +
                        " in the current folder)");
    cmd->add_option("--sizes", args->sizes, "Square image sides in pixels")
        ->delimiter(',')
        ->transform(cli::int_range(1, 16384))
        ->capture_default_str();
    cmd->add_option("--blocks", args->blocks, "CUDA thread blocks, WxH (1 to 1024 threads)")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--builds", args->builds,
                    "Compilations of the CUDA kernel to time: exact (no FMA, IEEE division and "
                    "sqrt; marchlab's images) and fast (--use_fast_math)")
        ->delimiter(',')
        ->check(CLI::IsMember({"exact", "fast"}))
        ->capture_default_str();
    cmd->add_option("--spp", args->spp, "Samples per pixel")
        ->transform(cli::int_range(1, 65536))
        ->capture_default_str();
    cmd->add_option("--runs", args->runs,
                    "Timed GPU renders per configuration, after 250 ms of warm-up renders (median "
                    "reported)")
        ->transform(cli::int_range(1, 10000))
        ->capture_default_str();
    cmd->add_option("--cpu-runs", args->cpu_runs,
                    "Timed CPU renders per resolution and thread count (median reported; 0: no "
                    "CPU timings, GPU rows only)")
        ->transform(cli::int_range(0, 1000))
        ->capture_default_str();
    cmd->add_option("--ncu-timeout", args->ncu_timeout, "Seconds allowed for each ncu run")
        ->transform(cli::int_range(1, 3600))
        ->capture_default_str();
    cmd->add_option("--ncu-budget", args->ncu_budget,
                    "Seconds for all ncu runs together (0: no limit); configurations after it is "
                    "spent get no ncu metrics, and the table says so")
        ->transform(cli::int_range(0, 86400))
        ->capture_default_str();
    cmd->add_flag("--no-ncu", args->no_ncu, "Skip branch efficiency and occupancy (ncu)");
    cmd->add_flag("--no-plot", args->no_plot, "Write no speedup.png (no Python needed)");
    add_march_options(cmd, args->march);
    cli::add_quiet_flag(cmd, args->quiet, "No progress lines");
    cmd->callback([args, cmd, inv] { run_speedup(*args, typed_march_options(*cmd), inv); });
}
