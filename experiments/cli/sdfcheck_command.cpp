#include "experiments/cli/sdfcheck_command.h"

#include "experiments/cli/common_options.h"
#include "experiments/cli/option_checks.h"
#include "experiments/common/format.h"
#include "experiments/common/locations.h"
#include "experiments/common/run_info.h"
#include "experiments/common/text_file.h"
#include "experiments/sdfcheck/report.h"
#include "experiments/sdfcheck/sdfcheck.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <tbb/global_control.h>

namespace {

struct SdfcheckArgs {
    sdfcheck::Options options;
    std::string out; // marchlab-out/sdfcheck.md when empty
    int threads = 0;
    bool quiet = false;
};

void run_sdfcheck(SdfcheckArgs a, const Invocation& inv) {
    namespace fs = std::filesystem;
    // Where the report goes is checked before the minutes of sampling: only the default
    // folder is made; a folder given with --out must exist.
    const bool default_out = a.out.empty();
    if (default_out)
        a.out = (locations::default_out("sdfcheck").parent_path() / "sdfcheck.md").string();
    const fs::path parent = fs::path(a.out).parent_path();
    if (fs::is_directory(a.out))
        throw CommandError("sdfcheck: --out " + a.out + ": is a folder; expected a file name");
    if (!default_out && !parent.empty() && !fs::is_directory(parent))
        throw CommandError("sdfcheck: --out " + a.out + ": the folder " + parent.string() +
                           " does not exist");
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                size_t(cli::threads_used(a.threads)));
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<sdfcheck::Result> results = sdfcheck::run_all(a.options);
    sdfcheck::Provenance prov;
    prov.command = run_info::command_line(inv.argc, inv.argv);
    prov.build = run_info::build_json().dump();
    prov.host = run_info::host_description();
    prov.options = a.options;
    prov.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::vector<std::string> failed;
    for (const auto& r : results) {
        if (r.failed) failed.push_back(r.name);
        if (a.quiet) continue;
        std::printf("%s: %s (documented %s)%s, max over-estimate %.2e (%.2e rel), mean SDF/true "
                    "outside %.6f, %d samples%s\n",
                    r.name.c_str(), sdfcheck::to_string(r.verdict),
                    sdfcheck::to_string(r.documented), r.documented_ok ? "" : " MISMATCH",
                    r.max_over_abs, r.max_over_rel, r.mean_ratio, r.samples,
                    r.failed ? ": FAIL" : "");
    }
    std::error_code ec;
    if (default_out) std::filesystem::create_directories(parent, ec);
    try {
        text_file::write_atomically(a.out, sdfcheck::to_markdown(results, prov));
    } catch (const std::runtime_error& e) {
        throw CommandError(e.what());
    }
    if (!failed.empty()) {
        const std::string list = text_file::join(failed);
        throw CommandError("over-estimating distance function(s) documented exact or bound: " +
                           list + " (details in " + a.out + ")");
    }
    if (!a.quiet) std::printf("sdfcheck: report in %s\n", a.out.c_str());
}

} // namespace

void add_sdfcheck_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<SdfcheckArgs>();
    CLI::App* cmd = app.add_subcommand(
        "sdfcheck",
        "Check every analytic SDF primitive, the perturbed sphere and every CSG operator of the "
        "marcher against the true Euclidean distance on points around its surface (exact / "
        "bound / violation) and write a markdown report; fails if a function documented exact "
        "or bound over-estimates (the Perlin sphere and the Mandelbulb have no true distance "
        "to compare with)");
    cmd->add_option("--samples", args->options.samples, "Points per function")
        ->transform(cli::int_range(1, 10000000))
        ->capture_default_str();
    cmd->add_option("--seed", args->options.seed, "Seed of the sample points")
        ->transform(cli::int_range(0, 9223372036854775807LL))
        ->capture_default_str();
    cmd->add_option("--shell", args->options.shell,
                    "Half thickness of the shell of points about each surface")
        ->transform(cli::positive_number())
        ->capture_default_str();
    cmd->add_option("--out", args->out,
                    "Markdown report, written atomically (default: marchlab-out/sdfcheck.md)");
    cli::add_threads_option(cmd, args->threads);
    cli::add_quiet_flag(cmd, args->quiet, "No per-function lines");
    cmd->callback([args, inv] { run_sdfcheck(*args, inv); });
}
