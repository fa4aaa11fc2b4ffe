// experiments/cli/render_command.cpp: the `marchlab render` command end to end.
#include "image/image_file.h"
#include "render/backend.h"
#include "tests/support/external_program.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {
const std::string kBin = test::kMarchlabBinary;
const std::string kScene = std::string(test::kSourceDir) + "/scenes/spheres.json";
} // namespace

TEST_CASE("render writes PNG and EXR with provenance and prints one summary line", "[cli]") {
    test::TempDir dir;
    const auto r =
        test::run_command(kBin + " render " + kScene + " --width 40 --height 30 --spp 2 -o " +
                          dir.file("a.png") + " -o " + dir.file("a.exr"));
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("40x30, 2 spp") != std::string::npos);
    CHECK(r.output.find("Mrays/s") != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);

    const image::AovImage exr = image::read_image(dir.file("a.exr"));
    CHECK(exr.width == 40);
    CHECK(exr.height == 30);
    const image::AovImage png = image::read_image(dir.file("a.png"));
    for (size_t i = 0; i < png.rgb.size(); ++i)
        REQUIRE(std::abs(png.rgb[i] - std::clamp(exr.rgb[i], 0.0f, 1.0f)) <= 0.5f / 255 + 1e-6f);

    auto in = OIIO::ImageInput::open(dir.file("a.exr"));
    REQUIRE(in);
    const std::string params = in->spec().get_string_attribute("marchlab:parameters");
    CHECK(params.find("\"eps\"") != std::string::npos);
    CHECK(params.find("\"spp\":2") != std::string::npos);
    CHECK(in->spec().get_string_attribute("marchlab:command").find("render") != std::string::npos);
    CHECK_FALSE(in->spec().get_string_attribute("marchlab:build").empty());
}

TEST_CASE("march options override the preset and reach the output", "[cli]") {
    test::TempDir dir;
    const auto r = test::run_command(
        kBin + " render " + kScene +
        " --width 8 --height 8 --spp 1 --preset paper --t-max 50 -q -o " + dir.file("p.exr"));
    REQUIRE(r.status == 0);
    CHECK(r.output.empty()); // --quiet
    auto in = OIIO::ImageInput::open(dir.file("p.exr"));
    REQUIRE(in);
    const std::string params = in->spec().get_string_attribute("marchlab:parameters");
    CAPTURE(params);
    CHECK(params.find("\"t_max\":50.0") != std::string::npos);
    CHECK(params.find("\"min_step\":0.0010000000474974513") != std::string::npos);
    CHECK(params.find("\"preset\":\"paper\"") != std::string::npos);
}

TEST_CASE("bad command lines fail with one message and write nothing", "[cli]") {
    test::TempDir dir;
    const std::string out = dir.file("x.png");
    const char* cases[] = {
        " render SCENE --spp 0 -o OUT",
        " render SCENE --preset fast -o OUT",
        " render SCENE --threads -1 -o OUT",
        " render SCENE --eps -1 -o OUT",
        " render SCENE -o OUT.jpg",
        " render /nonexistent.json -o OUT",
        " render SCENE -o /nonexistent/dir/x.png",
        " frobnicate",
    };
    for (const char* c : cases) {
        std::string cmd = c;
        for (auto pos = cmd.find("SCENE"); pos != std::string::npos; pos = cmd.find("SCENE"))
            cmd.replace(pos, 5, kScene);
        for (auto pos = cmd.find("OUT"); pos != std::string::npos; pos = cmd.find("OUT"))
            cmd.replace(pos, 3, out);
        const auto r = test::run_command(kBin + cmd);
        CAPTURE(cmd, r.output);
        CHECK(r.status != 0);
        CHECK_FALSE(r.output.empty());
        CHECK_FALSE(std::filesystem::exists(out));
    }
}

TEST_CASE("help describes every render option", "[cli]") {
    const auto top = test::run_command(kBin + " --help");
    CHECK(top.status == 0);
    CHECK(top.output.find("render") != std::string::npos);
    const auto r = test::run_command(kBin + " render --help");
    CHECK(r.status == 0);
    for (const char* opt : {"--output", "--width", "--height", "--spp", "--threads", "--seed",
                            "--preset", "--eps", "--min-step", "--t-max", "--max-steps",
                            "--normal-h", "--backend", "--tool-timeout", "--quiet"}) {
        CAPTURE(opt);
        CHECK(r.output.find(opt) != std::string::npos);
    }
}

TEST_CASE("the CUDA backend says clearly when it cannot run, and auto falls back", "[cli][cuda]") {
    test::TempDir dir;
    std::string why;
    const bool gpu = render::cuda_available(&why);
    CAPTURE(why);
    const auto cuda =
        test::run_command(kBin + " render " + kScene +
                          " --width 16 --height 16 --backend cuda -o " + dir.file("c.png"));
    const auto fallback =
        test::run_command(kBin + " render " + kScene +
                          " --width 16 --height 16 --backend auto -o " + dir.file("a.png"));
    CAPTURE(cuda.output, fallback.output);
    CHECK(fallback.status == 0);
    CHECK(std::filesystem::exists(dir.file("a.png")));
    if (gpu) {
        CHECK(cuda.status == 0);
        CHECK(fallback.output.find("(cuda,") != std::string::npos);
    } else {
        CHECK(cuda.status == 1);
        CHECK(cuda.output == "marchlab: error: CUDA backend: " + why + "\n");
        CHECK_FALSE(std::filesystem::exists(dir.file("c.png")));
        CHECK(fallback.output.find("rendered on the CPU") != std::string::npos);
        CHECK(fallback.output.find("(cpu,") != std::string::npos);
    }
}

TEST_CASE("a hung POV-Ray or Blender is stopped at --tool-timeout, naming the program", "[cli]") {
    test::TempDir dir;
    for (const char* program : {"povray", "blender"}) {
        test::fake_program(dir.path(), program, "exec sleep 60");
        const std::string out = dir.file(std::string(program) + ".png");
        const auto r = test::run_command(
            "PATH=" + dir.path().string() + ":$PATH " + kBin + " render " + kScene +
            " --width 16 --height 16 --backend " + program + " --tool-timeout 1 -o " + out);
        CAPTURE(program, r.output);
        CHECK(r.status == 1);
        CHECK(r.output.find(std::string(program) + ": timed out after 1 s") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}

TEST_CASE("a crop writes the region alone, and stats-json the summary", "[cli]") {
    test::TempDir dir;
    const std::string base = kBin + " render " + kScene + " --width 40 --height 30 --spp 1 -q";
    REQUIRE(test::run_command(base + " -o " + dir.file("whole.exr")).status == 0);
    const auto r = test::run_command(base + " --crop 8,4,16,10 -o " + dir.file("crop.exr") +
                                     " --stats-json " + dir.file("stats.json"));
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    const image::AovImage whole = image::read_image(dir.file("whole.exr"));
    const image::AovImage crop = image::read_image(dir.file("crop.exr"));
    REQUIRE(crop.width == 16);
    REQUIRE(crop.height == 10);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 16; ++x) {
            const size_t c = size_t(y) * 16 + x, w = size_t(y + 4) * 40 + (x + 8);
            REQUIRE(crop.z[c] == whole.z[w]);
            REQUIRE(crop.rgb[3 * c] == whole.rgb[3 * w]);
        }
    // The EXR places the crop where it was rendered: data window in the display window.
    auto in = OIIO::ImageInput::open(dir.file("crop.exr"));
    REQUIRE(in);
    CHECK(in->spec().x == 8);
    CHECK(in->spec().y == 4);
    CHECK(in->spec().full_width == 40);
    CHECK(in->spec().full_height == 30);
    std::ifstream js(dir.file("stats.json"));
    const auto stats = nlohmann::json::parse(js);
    CHECK(stats["rays"] == 16 * 10);
    CHECK(stats["parameters"]["crop"]["width"] == 16);
    CHECK(stats["parameters"]["width"] == 40);
    CHECK(stats["steps_per_ray"]["mean"].get<double>() > 0.0);
    CHECK(stats["command"].get<std::string>().find("--crop 8,4,16,10") != std::string::npos);

    // A region outside the image, or a crop on a backend that renders whole images, is refused
    // and writes nothing.
    for (const char* bad : {" --crop 30,0,16,10", " --crop 0,0,16,10 --backend embree"}) {
        const auto b = test::run_command(base + bad + " -o " + dir.file("bad.png") +
                                         " --stats-json " + dir.file("bad.json"));
        CAPTURE(bad, b.output);
        CHECK(b.status != 0);
        CHECK(std::count(b.output.begin(), b.output.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(dir.file("bad.png")));
        CHECK_FALSE(std::filesystem::exists(dir.file("bad.json")));
    }
}

TEST_CASE("an output named as another's staging file is refused, and nothing is written", "[cli]") {
    test::TempDir dir;
    // exec: $$ is then marchlab's own process id, which the staging names carry.
    const std::string a = dir.file("a.png"), staged = dir.file(".a.marchlab-$$-0.png");
    const auto r = test::run_command("sh -c 'exec " + kBin + " render " + kScene +
                                     " --width 8 --height 8 -q -o " + a + " -o " + staged + "'");
    CAPTURE(r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find("its staging name") != std::string::npos);
    CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("render says what \"auto\" certified, and records every function surface's bound",
          "[cli]") {
    test::TempDir dir;
    const auto r = test::run_command(kBin + " render " + std::string(test::kSourceDir) +
                                     "/tests/data/function_scene.json --width 16 --height 12 -o " +
                                     dir.file("f.png") + " --stats-json " + dir.file("f.json"));
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    // surfaces[1] is a torus, an exact SDF: |grad f| = 1, which the certificate must not undercut.
    CHECK(r.output.find("surfaces[1]: \"lipschitz\": \"auto\" certified L = 1.0000001") !=
          std::string::npos);
    std::ifstream js(dir.file("f.json"));
    const auto f = nlohmann::json::parse(js)["parameters"]["functions"];
    REQUIRE(f.size() == 2);
    CHECK(f[0]["path"] == "surfaces[0]");
    CHECK(f[0]["lipschitz"].get<double>() == double(1.6f)); // as declared
    CHECK(f[0]["certified"] == false);
    CHECK(f[1]["path"] == "surfaces[1]");
    CHECK(f[1]["certified"] == true);
    CHECK(f[1]["lipschitz"].get<double>() >= 1.0);
    CHECK(f[1]["certificate"].get<std::string>().find("certified") == 0);
}
