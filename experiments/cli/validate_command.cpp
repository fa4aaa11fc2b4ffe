#include "experiments/cli/validate_command.h"

#include "experiments/cli/march_options.h"
#include "experiments/common/format.h"
#include "experiments/common/run_info.h"
#include "experiments/validate/figures.h"
#include "experiments/validate/report.h"
#include "render/backend.h"
#include "scenes/loader.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace {

// The references in a fixed order (exact ones first, tessellated Blender last), with the
// captions of the contact sheet.
const std::vector<std::pair<std::string, std::string>> kReferences = {
    {"embree", "Embree (exact)"}, {"povray", "POV-Ray (exact)"}, {"blender", "Blender (meshes)"}};

struct ValidateArgs {
    std::vector<std::string> scenes;
    std::string out = "results/validation";
    std::optional<int> width, height;
    int threads = 0;
    int tool_timeout_s = 600;                         // POV-Ray and Blender
    std::vector<std::string> references = {"embree"}; // the renderers that judge the marcher
    MarchOptions march;
    validate::Thresholds limits;
    bool quiet = false;

    std::vector<std::string> ordered_references() const {
        std::vector<std::string> r;
        for (const auto& [name, caption] : kReferences)
            if (std::find(references.begin(), references.end(), name) != references.end())
                r.push_back(name);
        return r;
    }
};

validate::SceneResult validate_scene(const std::string& path, const ValidateArgs& a,
                                     const std::string& dir) {
    scene::Scene s;
    try {
        s = scene::load_scene(path);
    } catch (const scene::SceneError& e) {
        throw CommandError(e.what());
    }
    scene::ImageSettings image = s.image;
    if (a.width) image.width = *a.width;
    if (a.height) image.height = *a.height;
    image.spp = 1; // pixel centres: the same rays in every renderer

    render::Request req;
    req.image = image;
    const marcher::Preset preset = a.march.preset_with_overrides();
    req.compile = preset.compile;
    req.march = preset.march;
    req.threads = a.threads;
    req.tool_timeout_s = a.tool_timeout_s;
    req.aovs = true;
    req.max_distance = req.march.t_max; // the marcher gives up there; so do the references
    const std::vector<std::string> refs = a.ordered_references();
    std::vector<std::string> names = {"marcher"};
    names.insert(names.end(), refs.begin(), refs.end());
    std::vector<render::Outcome> out;
    try {
        for (const auto& name : names) {
            req.backend = name == "marcher" ? render::Backend::Cpu : render::parse_backend(name);
            out.push_back(render::render_scene(s, req));
        }
    } catch (const render::Unsupported& e) {
        throw CommandError(e.what());
    }

    validate::SceneResult r;
    r.scene = path;
    r.name = std::filesystem::path(path).stem().string();
    r.width = image.width, r.height = image.height;
    r.mean_steps = out[0].mean_steps;
    const double extent = validate::scene_extent(s);
    for (size_t i = 0; i < out.size(); ++i) {
        r.seconds.push_back(out[i].seconds);
        for (size_t j = i + 1; j < out.size(); ++j) {
            validate::PairResult p{names[i],
                                   names[j],
                                   validate::compare(out[i].image, out[j].image, extent,
                                                     out[j].depth_bound, out[j].tessellation_bound),
                                   {}};
            p.failures = a.limits.failures(p.cmp);
            r.pairs.push_back(std::move(p));
        }
    }

    // Row 1: every renderer's colour; row 2: where the marcher and the first reference hit,
    // then the marcher's |dZ| against each reference.
    std::vector<OIIO::ImageBuf> colours, errors = {validate::mask_map(out[0].image, out[1].image)};
    std::vector<std::string> captions = {"marcher (" + a.march.preset + ")"},
                             error_captions = {"mask: marcher / " + names[1]};
    for (size_t i = 0; i < out.size(); ++i) colours.push_back(validate::colour(out[i].image));
    for (size_t i = 1; i < out.size(); ++i) {
        for (const auto& [name, caption] : kReferences)
            if (name == names[i]) captions.push_back(caption);
        errors.push_back(validate::dz_heatmap(out[0].image, out[i].image));
        error_captions.push_back("|dZ| marcher / " + names[i]);
        validate::write_png(validate::mask_map(out[0].image, out[i].image),
                            dir + "/" + r.name + "_mask_" + names[i] + ".png");
    }
    validate::write_png(validate::stack({validate::contact_sheet(colours, captions),
                                         validate::contact_sheet(errors, error_captions)}),
                        dir + "/" + r.name + "_sheet.png");
    return r;
}

void run_validate(const ValidateArgs& a, const Invocation& inv) {
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (!std::filesystem::is_directory(a.out))
        throw CommandError(a.out + ": cannot create the output directory");

    if (a.ordered_references().empty()) throw CommandError("validate: --references names none");
    validate::Run run;
    run.command = run_info::command_line(inv.argc, inv.argv);
    run.build = run_info::build_json().dump();
    run.host = run_info::host_description();
    run.thresholds = a.limits;
    run.renderers = {"marcher"};
    for (const auto& r : a.ordered_references()) run.renderers.push_back(r);
    const marcher::Preset preset = a.march.preset_with_overrides();
    run.parameters = {{"preset", a.march.preset},
                      {"march", run_info::to_json(preset.march)},
                      {"compile", run_info::to_json(preset.compile)},
                      {"spp", 1},
                      {"threads", a.threads},
                      {"references", a.ordered_references()},
                      {"reference_max_distance", "t_max"}};
    std::vector<std::string> failed;
    for (const auto& path : a.scenes) {
        validate::SceneResult r = validate_scene(path, a, a.out);
        if (!a.quiet)
            for (const auto& p : r.pairs) {
                const validate::Comparison& c = p.cmp;
                std::printf("%s: %dx%d, %s / %s: mask %.4f%%, |dZ| p99 %.2e (%.2e of extent), "
                            "normal p99 %.3f deg, PSNR %.1f dB",
                            path.c_str(), r.width, r.height, p.a.c_str(), p.b.c_str(),
                            c.mask_disagreement_percent(), c.dz.p99, c.dz_relative.p99,
                            c.normal_deg.p99, c.psnr);
                if (c.within_bound_percent)
                    std::printf(", %.2f%% within the tessellation bound", *c.within_bound_percent);
                std::printf(": %s\n", p.failures.empty() ? "pass" : "FAIL");
            }
        // "spheres (marcher / embree: p99 |dZ| ... > ...)": the error line names what failed.
        for (const auto& p : r.pairs)
            if (!p.failures.empty())
                failed.push_back(r.name + " (" + p.a + " / " + p.b + ": " +
                                 text_file::join(p.failures, "; ") + ")");
        run.scenes.push_back(std::move(r));
    }
    validate::write_report(run, a.out);
    if (!failed.empty()) {
        const std::string list = text_file::join(failed);
        throw CommandError("validation failed for " + list + " (details in " + a.out +
                           "/summary.md)");
    }
}

} // namespace

void add_validate_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<ValidateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Render scenes with the marcher and with references (Embree, POV-Ray, Blender) at pixel "
        "centres, and report per-pixel differences (mask, depth, normal, colour) of every pair "
        "with images and summary.md");
    cmd->add_option("scenes", args->scenes,
                    "Scene files (analytic ones for Embree and Blender; POV-Ray also takes smooth "
                    "blends and perturbed spheres)")
        ->required();
    cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
    cmd->add_option("--width", args->width, "Image width (overrides the scene)")
        ->check(CLI::Range(1, 32768));
    cmd->add_option("--height", args->height, "Image height (overrides the scene)")
        ->check(CLI::Range(1, 32768));
    cmd->add_option("--tool-timeout", args->tool_timeout_s,
                    "Seconds POV-Ray or Blender may run before it is stopped with an error")
        ->check(CLI::Range(1, 86400))
        ->capture_default_str();
    cmd->add_option("--threads", args->threads, "CPU threads; 0 = all")->check(CLI::Range(0, 4096));
    cmd->add_option("--references,--reference", args->references,
                    "The renderers the marcher is compared with, comma-separated: embree, povray "
                    "(POV-Ray 3.7, the povray program), blender (Blender 3.4, the blender "
                    "program); every pair of renderers is reported")
        ->delimiter(',')
        ->check(CLI::IsMember({"embree", "povray", "blender"}))
        ->capture_default_str();
    add_march_options(cmd, args->march);
    cmd->add_option("--max-mask-percent", args->limits.max_mask_percent,
                    "Fail when more than this % of pixels are hit by one renderer only")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--max-dz-p99", args->limits.max_dz_p99_relative,
                    "Fail when the 99th percentile of |dZ| / scene extent exceeds this (pairs "
                    "without Blender)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option(
           "--max-normal-p99", args->limits.max_normal_p99_deg,
           "Fail when the 99th percentile of the normal angle error exceeds this (degrees; "
           "pairs without Blender)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--min-psnr", args->limits.min_psnr_db,
                    "Fail when colour PSNR is below this (dB; pairs without Blender)");
    cmd->add_option("--min-within-bound", args->limits.min_within_bound_percent,
                    "Pairs with Blender: fail when fewer than this % of common hits lie within "
                    "the depth error its tessellation explains")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_flag("-q,--quiet", args->quiet, "No per-scene lines");
    cmd->callback([args, inv] { run_validate(*args, inv); });
}
