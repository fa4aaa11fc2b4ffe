#include "experiments/cli/regress_command.h"

#include "experiments/cli/common_options.h"
#include "experiments/cli/option_checks.h"
#include "experiments/cli/usage_error.h"
#include "experiments/common/format.h"
#include "experiments/common/locations.h"
#include "experiments/common/run_info.h"
#include "experiments/common/text_file.h"
#include "experiments/regress/golden.h"
#include "image/image_file.h"
#include "marcher/preset.h"
#include "render/backend.h"
#include "scenes/loader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct RegressArgs {
    std::string golden; // the shipped golden images when empty
    std::string scenes; // the shipped scene files when empty
    std::string out;    // locations::default_out("regress") when empty
    bool update = false;
    int width = 160;
    int spp = 4;
    int threads = 0; // the images are bit-identical for any count
    bool quiet = false;
    regress::Thresholds thresholds;
};

// Every scene file, by name; the golden set is exactly these.
std::vector<fs::path> scene_files(const std::string& dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".json") files.push_back(e.path());
    if (ec)
        throw CommandError(dir + ": cannot list the scene directory: " + ec.message() +
                           " (--scenes names it)");
    if (files.empty()) throw CommandError(dir + ": no scene files (*.json)");
    std::sort(files.begin(), files.end());
    return files;
}

// One scene file, loaded.
struct SceneFile {
    fs::path file;
    scene::Scene scene;
};

// Every file loaded before anything is rendered or written: a bad one leaves no output.
std::vector<SceneFile> load_all(const std::vector<fs::path>& files) {
    std::vector<SceneFile> scenes;
    for (const auto& file : files) {
        try {
            scenes.push_back({file, scene::load_scene(file.string())});
        } catch (const scene::SceneError& e) {
            throw CommandError(e.what());
        }
    }
    return scenes;
}

// The render at the regression size: `width` wide, the height from the scene's aspect, on the
// CPU with all threads (bit-identical for any count) and the precise preset.
render::Outcome render_small(const scene::Scene& s, const RegressArgs& a) {
    const marcher::Preset precise = marcher::precise_preset();
    render::Request req;
    req.compile = precise.compile;
    req.march = precise.march;
    req.aovs = true;
    req.threads = a.threads;
    const double aspect = double(s.image.height) / double(s.image.width);
    req.image = {a.width, std::max(1, int(a.width * aspect + 0.5)), a.spp, s.image.seed};
    return render::render_scene(s, req);
}

nlohmann::json parameters(const RegressArgs& a) {
    return {{"width", a.width},
            {"spp", a.spp},
            {"backend", "cpu"},
            {"preset", "precise"},
            {"march", run_info::to_json(marcher::precise_preset().march)},
            {"compile", run_info::to_json(marcher::precise_preset().compile)}};
}

void update(const RegressArgs& a, const Invocation& inv, const std::vector<SceneFile>& files) {
    fs::create_directories(a.golden);
    nlohmann::json manifest = {{"command", run_info::command_line(inv.argc, inv.argv)},
                               {"build", run_info::build_json()},
                               {"host", run_info::host_description()},
                               {"date", run_info::utc_now()},
                               {"parameters", parameters(a)},
                               {"scenes", nlohmann::json::array()}};
    for (const auto& [file, scene] : files) {
        const render::Outcome r = render_small(scene, a);
        const std::string name = file.stem().string();
        image::write_image(r.image, (fs::path(a.golden) / (name + ".exr")).string(),
                           {{"marchlab:command", run_info::command_line(inv.argc, inv.argv)},
                            {"marchlab:build", run_info::build_json().dump()},
                            {"marchlab:parameters", parameters(a).dump()}});
        manifest["scenes"].push_back({{"name", name},
                                      {"file", file.filename().string()},
                                      {"width", r.image.width},
                                      {"height", r.image.height}});
        if (!a.quiet)
            std::printf("regress: %s: golden image written (%dx%d, %d spp, %.2f s)\n", name.c_str(),
                        r.image.width, r.image.height, a.spp, r.seconds);
    }
    text_file::write_atomically((fs::path(a.golden) / "manifest.json").string(),
                                manifest.dump(2) + "\n");
}

struct Row {
    std::string name;
    regress::Comparison c;
};

std::string summary_markdown(const RegressArgs& a, const Invocation& inv,
                             const std::vector<Row>& rows, const nlohmann::json& manifest) {
    const auto& t = a.thresholds;
    std::ostringstream md;
    md << "# Golden-image regression\n\n"
       << "- command: `" << run_info::command_line(inv.argc, inv.argv) << "`\n"
       << "- build: `" << run_info::build_json().dump() << "`\n"
       << "- host: " << run_info::host_description() << "\n"
       << "- golden images: " << a.golden << " (made by `" << manifest.value("command", "?")
       << "` at commit " << manifest["build"].value("commit", "?") << ")\n"
       << "- golden images' compiler: " << manifest["build"].value("compiler", "?")
       << "; this build's: " << run_info::build_json().value("compiler", "?") << "\n"
       << "- parameters: `" << parameters(a).dump() << "`\n"
       << "- a pixel fails when a colour channel differs by more than " << t.color_threshold
       << ", or |Z - Z_golden| / Z_golden > " << t.z_relative << "; an image fails when more than "
       << t.fail_percent << " % of its pixels fail in colour or in depth\n\n"
       << "| scene | colour fail % | max colour diff | PSNR dB | depth fail % | max rel. dZ | "
          "verdict |\n|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
        char line[256];
        std::snprintf(line, sizeof line, "| %s | %.3f | %.4f | %.1f | %.3f | %.2e | %s |\n",
                      r.name.c_str(), r.c.color_fail_percent(), r.c.color_max, r.c.color_psnr,
                      r.c.z_fail_percent(), r.c.z_max_relative,
                      r.c.size_mismatch ? "FAIL (size)"
                      : r.c.failed      ? "FAIL"
                                        : "pass");
        md << line;
    }
    return md.str();
}

void check(const RegressArgs& a, const Invocation& inv, const std::vector<SceneFile>& files) {
    const fs::path manifest_path = fs::path(a.golden) / "manifest.json";
    nlohmann::json manifest;
    try {
        std::ifstream in(manifest_path);
        if (!in) throw CommandError("cannot read it");
        manifest = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
        throw CommandError(
            manifest_path.string() + ": no golden manifest (" + e.what() +
            "); --golden names the folder, `marchlab regress --update --golden DIR` fills it");
    }
    const nlohmann::json made = manifest.value("parameters", nlohmann::json()),
                         asked = parameters(a);
    if (made != asked) {
        std::string diff;
        for (const auto& [key, value] : asked.items())
            if (!made.contains(key) || made[key] != value)
                diff += (diff.empty() ? "" : ", ") + key + " " +
                        (made.contains(key) ? made[key].dump() : "(none)") + " there, " +
                        value.dump() + " here";
        throw CommandError(manifest_path.string() + ": golden images were made with other " +
                           "parameters (" + diff + "); give the same, or remake them with " +
                           "--update");
    }
    const std::string made_by = manifest["build"].value("compiler", "?"),
                      this_build = run_info::build_json().value("compiler", "?");
    if (made_by != this_build)
        std::printf("regress: note: the golden images were made by %s, this build is %s; "
                    "rounding differs, chaotic scenes (the Mandelbulb) may fail\n",
                    made_by.c_str(), this_build.c_str());
    fs::create_directories(a.out);
    std::vector<Row> rows;
    std::vector<std::string> failed;
    for (const auto& [file, scene] : files) {
        const std::string name = file.stem().string();
        const fs::path golden_path = fs::path(a.golden) / (name + ".exr");
        if (!fs::exists(golden_path))
            throw CommandError(
                golden_path.string() + ": no golden image for " + file.string() +
                "; run `marchlab regress --update --golden DIR` after adding a scene");
        const image::AovImage golden = image::read_image(golden_path.string());
        const render::Outcome r = render_small(scene, a);
        Row row{name, regress::compare(golden, r.image, a.thresholds)};
        if (row.c.failed) {
            failed.push_back(name);
            regress::write_difference(golden, r.image, a.thresholds,
                                      (fs::path(a.out) / (name + ".diff.png")).string());
            image::write_image(r.image, (fs::path(a.out) / (name + ".exr")).string());
        }
        if (!a.quiet || row.c.failed)
            std::printf("regress: %s: colour %.3f %% of pixels fail (max %.4f), depth %.3f %% "
                        "(max rel %.2e): %s\n",
                        name.c_str(), row.c.color_fail_percent(), row.c.color_max,
                        row.c.z_fail_percent(), row.c.z_max_relative,
                        row.c.failed ? "FAIL" : "pass");
        rows.push_back(row);
    }
    nlohmann::json js = {{"command", run_info::command_line(inv.argc, inv.argv)},
                         {"build", run_info::build_json()},
                         {"parameters", parameters(a)},
                         {"scenes", nlohmann::json::array()}};
    for (const auto& r : rows)
        js["scenes"].push_back({{"name", r.name},
                                {"color_fail_percent", r.c.color_fail_percent()},
                                {"color_max", r.c.color_max},
                                {"z_fail_percent", r.c.z_fail_percent()},
                                {"z_max_relative", r.c.z_max_relative},
                                {"failed", r.c.failed}});
    text_file::write_atomically((fs::path(a.out) / "summary.md").string(),
                                summary_markdown(a, inv, rows, manifest));
    text_file::write_atomically((fs::path(a.out) / "summary.json").string(), js.dump(2) + "\n");
    if (!failed.empty()) {
        const std::string list = text_file::join(failed);
        throw CommandError("regression in " + list + " (difference images and summary in " + a.out +
                           ")");
    }
    if (!a.quiet)
        std::printf("regress: all %zu scenes pass; summary in %s/summary.md\n", rows.size(),
                    a.out.c_str());
}

} // namespace

void add_regress_command(CLI::App& app, const Invocation& inv) {
    auto args = std::make_shared<RegressArgs>();
    CLI::App* cmd = app.add_subcommand(
        "regress", "Compare renders of every scene with the golden images (or --update them)");
    cmd->add_option("--golden", args->golden,
                    "Golden images and manifest (default: the shipped ones, results/golden/ in a "
                    "checkout)");
    cmd->add_option("--scenes", args->scenes,
                    "Directory of scene files, *.json (default: the shipped scenes/)");
    cmd->add_option("--out", args->out,
                    "Where the summary and difference images go (default: marchlab-out/regress)");
    cmd->add_flag("--update", args->update, "Rewrite the golden images instead of comparing");
    cmd->add_option("--width", args->width,
                    "Width of the renders (the height follows each scene's aspect ratio)")
        ->transform(cli::int_range(8, 4096))
        ->capture_default_str();
    cmd->add_option("--spp", args->spp, "Samples per pixel")
        ->transform(cli::int_range(1, 1024))
        ->capture_default_str();
    cmd->add_option("--color-threshold", args->thresholds.color_threshold,
                    "A pixel fails when a colour channel differs by more than this")
        ->transform(cli::positive_number())
        ->capture_default_str();
    cmd->add_option("--z-relative", args->thresholds.z_relative,
                    "A pixel fails when its depth differs by more than this, relatively")
        ->transform(cli::positive_number())
        ->capture_default_str();
    cmd->add_option("--fail-percent", args->thresholds.fail_percent,
                    "An image fails when more than this % of its pixels fail")
        ->transform(cli::number_range(0, 100))
        ->capture_default_str();
    cli::add_threads_option(cmd, args->threads);
    cli::add_quiet_flag(cmd, args->quiet, "Print failing scenes only");
    const CLI::Option* golden_option = cmd->get_option("--golden");
    cmd->callback([args, inv, golden_option] {
        const size_t golden_given = golden_option->count();
        try {
            if (args->scenes.empty()) args->scenes = locations::shipped_scenes().string();
            if (args->golden.empty()) args->golden = locations::shipped_golden().string();
        } catch (const locations::NotFound& e) {
            throw CommandError(std::string("regress: ") + e.what());
        }
        if (args->out.empty()) args->out = locations::default_out("regress").string();
        if (args->update && golden_given == 0)
            throw CommandError("regress: --update rewrites golden images: name the folder "
                               "with --golden (the shipped ones are results/golden in a "
                               "checkout)",
                               cli::kUsageExit);
        const auto files = load_all(scene_files(args->scenes));
        try {
            if (args->update)
                update(*args, inv, files);
            else
                check(*args, inv, files);
        } catch (const image::ImageError& e) {
            throw CommandError(e.what());
        } catch (const render::Unsupported& e) {
            throw CommandError(e.what());
        } catch (const fs::filesystem_error& e) {
            throw CommandError(e.what());
        }
    });
}
