#include "experiments/cli/sdfcheck_command.h"

#include "experiments/cli/common_options.h"
#include "experiments/cli/option_checks.h"
#include "experiments/common/format.h"
#include "experiments/common/locations.h"
#include "experiments/common/run_info.h"
#include "experiments/common/text_file.h"
#include "experiments/sdfcheck/catalogue.h"
#include "experiments/sdfcheck/function_check.h"
#include "experiments/sdfcheck/report.h"
#include "experiments/sdfcheck/sdfcheck.h"
#include "marcher/compile.h"
#include "scenes/loader.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <tbb/global_control.h>

namespace {

struct SdfcheckArgs {
    sdfcheck::Options options;
    std::string out;                 // marchlab-out/sdfcheck.md when empty
    std::vector<std::string> scenes; // --scene: their function surfaces instead of the catalogue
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
    // The function surfaces, loaded and compiled (so "auto" certified) before any sampling:
    // the scenes' with --scene, else the README's examples beside the catalogue.
    std::vector<sdfcheck::FunctionCase> cases;
    for (const auto& path : a.scenes) {
        try {
            const std::vector<sdfcheck::FunctionCase> found =
                sdfcheck::function_cases(scene::load_scene(path));
            if (found.empty())
                throw CommandError("sdfcheck: --scene " + path +
                                   ": no function surface in it (--scene checks the function "
                                   "surfaces of scene files)");
            cases.insert(cases.end(), found.begin(), found.end());
        } catch (const scene::SceneError& e) {
            throw CommandError(e.what());
        } catch (const marcher::CompileError& e) {
            throw CommandError(e.what());
        }
    }
    if (a.scenes.empty()) cases = sdfcheck::readme_function_cases();
    const std::vector<sdfcheck::Result> results =
        a.scenes.empty() ? sdfcheck::run_all(a.options) : std::vector<sdfcheck::Result>{};
    std::vector<sdfcheck::FunctionResult> functions;
    for (const auto& c : cases) functions.push_back(sdfcheck::check_function(c, a.options));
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
    std::vector<std::string> failed_functions;
    for (const auto& f : functions) {
        if (f.failed)
            failed_functions.push_back(f.name + " (" + text_file::join(f.reasons, "; ") + ")");
        if (a.quiet) continue;
        std::printf("function %s: sampled max |grad f| %.6g, L %.6g (%s, slack %.4f); least f "
                    "on |p| = R %.4g; value/true: %s, max over-estimate %.2e rel, mean %.6f "
                    "outside, %.6f inside%s\n",
                    f.name.c_str(), f.gradient_max, f.lipschitz,
                    f.certified ? "certified" : "declared", f.slack, f.sphere_min,
                    f.distance.samples ? sdfcheck::to_string(f.distance.verdict) : "-",
                    f.distance.max_over_rel, f.distance.mean_ratio, f.distance.mean_ratio_inside,
                    f.failed ? ": FAIL" : "");
        for (const auto& why : f.reasons) std::printf("  %s\n", why.c_str());
    }
    std::error_code ec;
    if (default_out) std::filesystem::create_directories(parent, ec);
    try {
        text_file::write_atomically(a.out, sdfcheck::to_markdown(results, functions, prov));
    } catch (const std::runtime_error& e) {
        throw CommandError(e.what());
    }
    std::vector<std::string> messages;
    if (!failed.empty())
        messages.push_back("over-estimating distance function(s) documented exact or bound: " +
                           text_file::join(failed));
    if (!failed_functions.empty())
        messages.push_back("function surface(s) failing: " + text_file::join(failed_functions));
    if (!messages.empty())
        throw CommandError(text_file::join(messages, "; ") + " (details in " + a.out + ")");
    if (!a.quiet) std::printf("sdfcheck: report in %s\n", a.out.c_str());
}

} // namespace

void add_sdfcheck_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<SdfcheckArgs>();
    CLI::App* cmd = app.add_subcommand(
        "sdfcheck",
        "Check every analytic SDF primitive, the displaced spheres and every CSG operator of "
        "the marcher against the true Euclidean distance on points around its surface (exact "
        "/ bound / violation), and the expression language's examples as function surfaces, "
        "and write a markdown report; fails if a function documented exact or bound "
        "over-estimates (the Mandelbulb is an estimate: reported, never failing). A function "
        "surface fails when its Lipschitz bound (declared, or certified for \"auto\") is below "
        "its sampled gradient, when its ball cuts it, or when its value over-estimates the "
        "distance to its zero set. With --scene, only the function surfaces of those scene "
        "files are checked");
    cmd->add_option("--samples", args->options.samples,
                    "Points per function (a function surface gets as many in its ball, on its "
                    "zero set and on its sphere, and a fifth of them for its value row)")
        ->transform(cli::int_range(1, 10000000))
        ->capture_default_str();
    cmd->add_option("--seed", args->options.seed, "Seed of the sample points")
        ->transform(cli::int_range(0, 9223372036854775807LL))
        ->capture_default_str();
    cmd->add_option("--shell", args->options.shell,
                    "Half thickness of the shell of points about each surface")
        ->transform(cli::positive_number())
        ->capture_default_str();
    cmd->add_option("--scene", args->scenes,
                    "Check the function surfaces of this scene file (repeatable) instead of the "
                    "built-in catalogue; a file without one is an error");
    cmd->add_option("--function-grid", args->options.function_grid,
                    "Zero-set seed grid of function surfaces: spacing R / N for a ball of "
                    "radius R")
        ->transform(cli::int_range(4, 1000))
        ->capture_default_str();
    cmd->add_option("--out", args->out,
                    "Markdown report, written atomically (default: marchlab-out/sdfcheck.md)");
    cli::add_threads_option(cmd, args->threads);
    cli::add_quiet_flag(cmd, args->quiet, "No per-function lines");
    cmd->callback([args, inv] { run_sdfcheck(*args, inv); });
}
