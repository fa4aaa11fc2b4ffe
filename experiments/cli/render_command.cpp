#include "experiments/cli/render_command.h"

#include "experiments/cli/common_options.h"
#include "experiments/cli/march_options.h"
#include "experiments/cli/option_checks.h"
#include "experiments/cli/progress.h"
#include "experiments/common/run_info.h"
#include "image/image_file.h"
#include "render/backend.h"
#include "scenes/loader.h"

#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

namespace {

struct RenderArgs {
    std::string scene;
    std::vector<std::string> outputs;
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

void run_render(const RenderArgs& a, const Invocation& inv) {
    bool want_aovs = false;
    for (const auto& out : a.outputs) {
        try {
            image::check_writable(out);
            want_aovs |= image::file_kind(out) == image::FileKind::Exr;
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
    req.pixels_done = &done;
    req.cancel = &g_cancel;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    render::Outcome result;
    try {
        ProgressBar bar(done, std::int64_t(image.width) * image.height, !a.quiet);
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
            image::write_image(result.image, out, meta);
        } catch (const image::ImageError& e) {
            throw CommandError(e.what());
        }
    }
    if (a.quiet) return;
    const double mrays = result.seconds > 0.0 ? double(result.rays) / result.seconds * 1e-6 : 0.0;
    std::printf("%s: %dx%d, %d spp, %.3f s, %.2f Mrays/s", a.scene.c_str(), image.width,
                image.height, image.spp, result.seconds, mrays);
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
    cmd->add_option("-o,--output", args->outputs,
                    "Output file(s): .png (colour) or .exr (all channels); repeat for several")
        ->required();
    cli::add_image_options(cmd, args->image);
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
