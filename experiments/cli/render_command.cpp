#include "experiments/cli/render_command.h"

#include "experiments/cli/check_command.h"
#include "experiments/cli/common_options.h"
#include "experiments/cli/march_options.h"
#include "experiments/cli/option_checks.h"
#include "experiments/cli/progress.h"
#include "experiments/cli/usage_error.h"
#include "experiments/common/run_info.h"
#include "experiments/common/text_file.h"
#include "image/image_file.h"
#include "render/backend.h"
#include "render/scene_check.h"
#include "scenes/loader.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <unistd.h>

namespace {

struct RenderArgs {
    std::string scene;
    std::vector<std::string> outputs;
    std::string stats_json; // the summary as JSON, if wanted
    std::string exr_channels = "all";
    bool exr_half = false;
    std::vector<int> crop; // X, Y, W, H, if given
    cli::ImageOptions image;
    int threads = 0;
    int tool_timeout_s = 600; // POV-Ray and Blender
    int tile = 16;
    std::string backend = "cpu";
    std::string block = "8x8";
    MarchOptions march;
    bool quiet = false;
};

std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int) {
    g_cancel.store(true);
}

// " (crop 64x32 at 10,20)" for the summary line.
std::string crop_note(const std::optional<render::Crop>& c) {
    if (!c) return "";
    return " (crop " + std::to_string(c->width) + "x" + std::to_string(c->height) + " at " +
           std::to_string(c->x) + "," + std::to_string(c->y) + ")";
}

// Throws CommandError unless a file can be created at `path` (its folder exists, writable).
void check_text_writable(const std::string& path, const char* option) {
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    const std::string folder = dir.empty() ? "." : dir.string();
    if (!std::filesystem::is_directory(folder) || ::access(folder.c_str(), W_OK) != 0)
        throw CommandError(std::string(option) + " " + path + ": cannot write into " + folder);
}

void run_render(const RenderArgs& a, const Invocation& inv) {
    if (!a.stats_json.empty()) check_text_writable(a.stats_json, "--stats-json");
    image::WriteOptions write;
    try {
        write.exr_channels = image::parse_exr_channels(a.exr_channels);
    } catch (const image::ImageError& e) {
        throw CommandError(std::string("--exr-channels: ") + e.what(), cli::kUsageExit);
    }
    write.exr_half = a.exr_half;
    bool want_aovs = false;
    for (const auto& out : a.outputs) {
        try {
            image::check_writable(out);
            want_aovs |=
                image::file_kind(out) == image::FileKind::Exr && write.exr_channels.any_aov();
        } catch (const image::ImageError& e) {
            throw CommandError(e.what());
        }
    }

    scene::Scene desc;
    try {
        desc = scene::load_scene(a.scene);
    } catch (const scene::SceneError& e) {
        throw CommandError(e.what());
    }
    // The render settings: the scene file's, with the command line's overrides.
    const scene::ImageSettings image = a.image.apply(desc.image);
    std::optional<render::Crop> crop;
    if (!a.crop.empty()) {
        crop = render::Crop{a.crop[0], a.crop[1], a.crop[2], a.crop[3]};
        if (crop->width < 1 || crop->height < 1 || crop->x + crop->width > image.width ||
            crop->y + crop->height > image.height)
            throw CommandError(
                "--crop " + std::to_string(crop->x) + "," + std::to_string(crop->y) + "," +
                    std::to_string(crop->width) + "," + std::to_string(crop->height) +
                    ": expected a region of at least 1x1 inside the " +
                    std::to_string(image.width) + "x" + std::to_string(image.height) + " image",
                cli::kUsageExit);
    }

    std::atomic<std::int64_t> done{0};
    render::Request req;
    req.image = image;
    req.backend = render::parse_backend(a.backend);
    const marcher::Preset preset = a.march.preset_with_overrides();
    req.compile = preset.compile;
    req.march = preset.march;
    req.threads = a.threads;
    req.tool_timeout_s = a.tool_timeout_s;
    req.tile = a.tile;
    if (std::sscanf(a.block.c_str(), "%dx%d", &req.block_x, &req.block_y) != 2 || req.block_x < 1 ||
        req.block_y < 1 || req.block_x * req.block_y > 1024)
        throw CommandError("--block " + a.block +
                           ": expected WxH with 1 to 1024 threads, e.g. 8x8");
    req.aovs = want_aovs;
    req.crop = crop;
    // The warnings `marchlab check` gives (a camera inside a solid, a vfov in radians...),
    // before the time is spent; printed under -q too.
    print_scene_warnings(render::scene_warnings(desc, image, render::check_options(req)));
    req.pixels_done = &done;
    req.cancel = &g_cancel;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    render::Outcome result;
    try {
        ProgressBar bar(done,
                        crop ? std::int64_t(crop->width) * crop->height
                             : std::int64_t(image.width) * image.height,
                        !a.quiet);
        result = render::render_scene(desc, req);
    } catch (const render::Unsupported& e) {
        throw CommandError(e.what());
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (result.cancelled || g_cancel.load())
        throw CommandError("interrupted: no output written", 130);

    const int threads = cli::threads_used(a.threads);
    nlohmann::json params = {{"scene", a.scene},  {"width", image.width}, {"height", image.height},
                             {"spp", image.spp},  {"seed", image.seed},   {"backend", a.backend},
                             {"threads", threads}};
    params["backend_used"] = render::backend_name(result.used);
    if (want_aovs || write.exr_half || !(write.exr_channels == image::ExrChannels{}))
        params["exr"] = {{"channels", image::to_string(write.exr_channels)},
                         {"half", write.exr_half}};
    if (crop)
        params["crop"] = {
            {"x", crop->x}, {"y", crop->y}, {"width", crop->width}, {"height", crop->height}};
    if (result.used == render::Backend::Cpu || result.used == render::Backend::Cuda) {
        params["preset"] = a.march.preset;
        params["march"] = run_info::to_json(req.march);
        params["compile"] = run_info::to_json(result.compiled.value_or(req.compile));
    }
    const image::Metadata meta = {{"Software", "marchlab " MARCHLAB_VERSION},
                                  {"marchlab:command", run_info::command_line(inv.argc, inv.argv)},
                                  {"marchlab:build", run_info::build_json().dump()},
                                  {"marchlab:host", run_info::host_description()},
                                  {"marchlab:parameters", params.dump()},
                                  {"marchlab:seconds", std::to_string(result.seconds)}};
    for (const auto& out : a.outputs) {
        try {
            image::write_image(result.image, out, meta, write);
        } catch (const image::ImageError& e) {
            throw CommandError(e.what());
        }
    }
    const double mrays = result.seconds > 0.0 ? double(result.rays) / result.seconds * 1e-6 : 0.0;
    if (!a.stats_json.empty()) {
        nlohmann::json stats = {{"command", run_info::command_line(inv.argc, inv.argv)},
                                {"build", run_info::build_json()},
                                {"host", run_info::host_description()},
                                {"date", run_info::utc_now()},
                                {"parameters", params},
                                {"outputs", a.outputs},
                                {"seconds", result.seconds},
                                {"rays", result.rays},
                                {"mrays_per_second", mrays}};
        if (result.used == render::Backend::Cpu || result.used == render::Backend::Cuda)
            stats["steps_per_ray"] = {{"mean", result.mean_steps}, {"max", result.max_steps}};
        if (result.used == render::Backend::Cuda) stats["kernel_ms"] = result.kernel_ms;
        if (!result.note.empty()) stats["note"] = result.note;
        try {
            text_file::write_atomically(a.stats_json, stats.dump(2) + "\n");
        } catch (const std::runtime_error& e) {
            throw CommandError(e.what());
        }
    }
    if (a.quiet) return;
    std::printf("%s: %dx%d%s, %d spp, %.3f s, %.2f Mrays/s", a.scene.c_str(), image.width,
                image.height, crop_note(crop).c_str(), image.spp, result.seconds, mrays);
    if (!result.note.empty()) std::fprintf(stderr, "marchlab: %s\n", result.note.c_str());
    if (result.used == render::Backend::Cpu)
        std::printf(", steps/ray mean %.1f max %d (cpu, %d threads, %s preset)\n",
                    result.mean_steps, result.max_steps, threads, a.march.preset.c_str());
    else if (result.used == render::Backend::Cuda)
        std::printf(", kernel %.3f ms (cuda, block %dx%d, %s preset)\n", result.kernel_ms,
                    req.block_x, req.block_y, a.march.preset.c_str());
    else
        std::printf(" (%s, %d threads)\n", a.backend.c_str(), threads);
}

} // namespace

void add_render_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand("render", "Render a scene file to PNG (colour) and/or EXR "
                                                 "(colour and AOVs: Z, normal, mask, steps, id)");
    cmd->add_option("scene", args->scene, "Scene file (JSON; format in scenes/README.md)")
        ->required();
    cmd->add_option(
           "-o,--output", args->outputs,
           "Output file(s): .png (colour) or .exr (colour and AOVs, --exr-channels); repeat "
           "for several")
        ->required();
    cli::add_image_options(cmd, args->image);
    cmd->add_option("--crop", args->crop,
                    "Render only the region X,Y,W,H (pixels of the whole image, top-left corner "
                    "and size; each pixel as in the whole image; cpu backend)")
        ->delimiter(',')
        ->expected(4)
        ->type_name("X,Y,W,H")
        ->check(cli::int_range(0, 32768));
    cmd->add_option("--exr-channels", args->exr_channels,
                    "Channel groups an EXR holds, comma-separated: RGB, Z, N, mask, steps, id, "
                    "or all")
        ->capture_default_str();
    cmd->add_flag("--exr-half", args->exr_half,
                  "Write an EXR's colour and normals as 16-bit half floats (Z, mask, steps "
                  "and id stay 32-bit: they need every bit)");
    cmd->add_option("--stats-json", args->stats_json,
                    "Also write the summary (timings, rays, steps, parameters, provenance) as "
                    "JSON to this file");
    cmd->add_option("--tool-timeout", args->tool_timeout_s,
                    "Seconds POV-Ray or Blender may run before it is stopped with an error")
        ->check(cli::int_range(1, 86400))
        ->capture_default_str();
    cli::add_threads_option(cmd, args->threads);
    cmd->add_option("--tile", args->tile, "Tile side in pixels for parallel rendering")
        ->check(cli::int_range(1, 4096))
        ->capture_default_str();
    cmd->add_option("--backend", args->backend,
                    "Renderer: cpu (the marcher on the CPU), cuda (the marcher on the GPU), auto "
                    "(cuda when a GPU is usable, else cpu, saying so), embree (the exact "
                    "analytic reference), povray (POV-Ray 3.7, run as the povray program) or "
                    "blender (Blender 3.4's Cycles on tessellated meshes, run as the blender "
                    "program); the references render analytic scenes only, march options do not "
                    "apply")
        ->check(cli::one_of({"cpu", "cuda", "auto", "embree", "povray", "blender"}))
        ->capture_default_str();
    cmd->add_option("--block", args->block, "CUDA thread block, WxH (the paper's best: 8x8)")
        ->capture_default_str();
    add_march_options(cmd, args->march);
    cli::add_quiet_flag(cmd, args->quiet, "No progress bar and no summary line");
    cmd->callback([args, inv] { run_render(*args, inv); });
}
