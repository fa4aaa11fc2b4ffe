#include "experiments/cli/validate_command.h"

#include "experiments/cli/march_options.h"
#include "experiments/common/run_info.h"
#include "experiments/render/backend.h"
#include "experiments/validate/figures.h"
#include "experiments/validate/report.h"
#include "scenes/loader.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace {

struct ValidateArgs {
    std::vector<std::string> scenes;
    std::string out = "results/validation";
    std::optional<int> width, height;
    int threads = 0;
    std::string reference = "embree"; // which exact renderer judges the marcher
    MarchOptions march;
    validate::Thresholds limits;
    bool quiet = false;
};

validate::SceneResult validate_scene(const std::string& path, const ValidateArgs& a,
                                     const std::string& dir) {
    scene::Scene s;
    try {
        s = scene::load_scene(path);
    } catch (const scene::SceneError& e) {
        throw CommandError(e.what());
    }
    if (a.width) s.image.width = *a.width;
    if (a.height) s.image.height = *a.height;
    s.image.spp = 1; // pixel centres: the same rays in both renderers

    render::Request req;
    req.march = a.march.params();
    req.threads = a.threads;
    req.aovs = true;
    req.max_distance = req.march.t_max; // the marcher gives up there; so does the reference
    render::Outcome marcher, exact;
    try {
        req.backend = render::Backend::Cpu;
        marcher = render::render_scene(s, req);
        req.backend = render::parse_backend(a.reference);
        exact = render::render_scene(s, req);
    } catch (const render::Unsupported& e) {
        throw CommandError(e.what());
    }

    validate::SceneResult r;
    r.scene = path;
    r.name = std::filesystem::path(path).stem().string();
    r.width = s.image.width, r.height = s.image.height;
    r.seconds_a = marcher.seconds, r.seconds_b = exact.seconds;
    r.mean_steps_a = marcher.mean_steps;
    r.cmp = validate::compare(marcher.image, exact.image, validate::scene_extent(s));
    r.failures = a.limits.failures(r.cmp);

    const OIIO::ImageBuf heat = validate::dz_heatmap(marcher.image, exact.image);
    validate::write_png(heat, dir + "/" + r.name + "_dz.png");
    validate::write_png(validate::mask_map(marcher.image, exact.image),
                        dir + "/" + r.name + "_mask.png");
    validate::write_png(
        validate::contact_sheet(
            {validate::colour(marcher.image), validate::colour(exact.image), heat},
            {"marcher (" + a.march.preset + ")",
             a.reference == "povray" ? "POV-Ray (exact)" : "Embree (exact)", "|dZ|"}),
        dir + "/" + r.name + "_sheet.png");
    return r;
}

void run_validate(const ValidateArgs& a, const Invocation& inv) {
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (!std::filesystem::is_directory(a.out))
        throw CommandError(a.out + ": cannot create the output directory");

    validate::Run run;
    run.command = run_info::command_line(inv.argc, inv.argv);
    run.build = run_info::build_json().dump();
    run.host = run_info::host_description();
    run.thresholds = a.limits;
    run.b = a.reference;
    run.parameters = {{"preset", a.march.preset},
                      {"march", run_info::to_json(a.march.params())},
                      {"spp", 1},
                      {"threads", a.threads},
                      {"reference", a.reference},
                      {"reference_max_distance", "t_max"}};
    std::vector<std::string> failed;
    for (const auto& path : a.scenes) {
        validate::SceneResult r = validate_scene(path, a, a.out);
        if (!a.quiet)
            std::printf("%s: %dx%d, mask %.4f%%, |dZ| p99 %.2e (%.2e of extent), normal p99 %.3f "
                        "deg, PSNR %.1f dB: %s\n",
                        path.c_str(), r.width, r.height, r.cmp.mask_disagreement_percent(),
                        r.cmp.dz.p99, r.cmp.dz_relative.p99, r.cmp.normal_deg.p99, r.cmp.psnr,
                        r.failures.empty() ? "pass" : "FAIL");
        if (!r.failures.empty()) failed.push_back(r.name);
        run.scenes.push_back(std::move(r));
    }
    validate::write_report(run, a.out);
    if (!failed.empty()) {
        std::string list;
        for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
        throw CommandError("validation failed for " + list + " (details in " + a.out +
                           "/summary.md)");
    }
}

} // namespace

void add_validate_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<ValidateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Render scenes with the marcher and with an exact reference (Embree or POV-Ray) at pixel "
        "centres, and report per-pixel differences (mask, depth, normal, colour) with images and "
        "summary.md");
    cmd->add_option("scenes", args->scenes, "Scene files (analytic scenes: no smooth blends)")
        ->required();
    cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
    cmd->add_option("--width", args->width, "Image width (overrides the scene)")
        ->check(CLI::Range(1, 32768));
    cmd->add_option("--height", args->height, "Image height (overrides the scene)")
        ->check(CLI::Range(1, 32768));
    cmd->add_option("--threads", args->threads, "CPU threads; 0 = all")->check(CLI::Range(0, 4096));
    cmd->add_option("--reference", args->reference,
                    "The exact renderer the marcher is compared with: embree, or povray (POV-Ray "
                    "3.7, the povray program)")
        ->check(CLI::IsMember({"embree", "povray"}))
        ->capture_default_str();
    add_march_options(cmd, args->march);
    cmd->add_option("--max-mask-percent", args->limits.max_mask_percent,
                    "Fail when more than this % of pixels are hit by one renderer only")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-dz-p99", args->limits.max_dz_p99_relative,
                    "Fail when the 99th percentile of |dZ| / scene extent exceeds this")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option(
           "--max-normal-p99", args->limits.max_normal_p99_deg,
           "Fail when the 99th percentile of the normal angle error exceeds this (degrees)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--min-psnr", args->limits.min_psnr_db,
                    "Fail when colour PSNR is below this (dB)");
    cmd->add_flag("-q,--quiet", args->quiet, "No per-scene lines");
    cmd->callback([args, inv] { run_validate(*args, inv); });
}
