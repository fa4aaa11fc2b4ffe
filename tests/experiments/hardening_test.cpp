// Limits and faults (issue: nothing a user feeds marchlab may crash it, hang it, or cost them
// a file): memory estimates before a render, extreme but valid scenes give finite images,
// signals and unwritable paths leave every file as it was.
#include "image/image_file.h"
#include "marcher/preset.h"
#include "render/backend.h"
#include "render/resources.h"
#include "scenes/loader.h"
#include "tests/support/external_program.h"
#include "tests/support/run_command.h"
#include "tests/support/scene_text.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

std::string marchlab() {
    return test::kMarchlabBinary;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool all_finite(const std::vector<float>& v) {
    for (float x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

} // namespace

TEST_CASE("the memory estimate refuses images that cannot fit, before rendering", "[limits]") {
    // 32768^2 with AOVs: 2^30 pixels x (10 planes + 10 for the EXR writer) x 4 bytes = 80 GiB
    CHECK(render::estimated_bytes(32768, 32768, true) == (std::uint64_t(1) << 30) * 20 * 4);
    const std::uint64_t gib = std::uint64_t(1) << 30;
    CHECK_THROWS_WITH(render::check_memory(32768, 32768, true, 24 * gib),
                      Catch::Contains("32768x32768 image with AOVs needs about 80.0 GiB"));
    CHECK_NOTHROW(render::check_memory(1024, 1024, true, 24 * gib));
    CHECK_NOTHROW(render::check_memory(32768, 32768, true, 0)); // unknown: not refused
}

TEST_CASE("oversized images are refused with one line and nothing written", "[limits][cli]") {
    test::TempDir tmp;
    const std::string out = tmp.file("big.exr");
    // 100000 pixels wide: beyond the format's 32768
    auto r = test::run_command(marchlab() + " render scenes/spheres.json --width 100000 -o " + out);
    CHECK(r.status != 0);
    CHECK(r.output.find("--width") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
    // The largest size the format allows, with AOVs: refused by the memory estimate at once
    // (this machine class has 24 GiB), not killed for memory.
    r = test::run_command(marchlab() +
                          " render scenes/spheres.json --width 32768 --height 32768 -o " + out);
    CAPTURE(r.output);
    CHECK(r.status != 0);
    CHECK(r.output.find("needs about") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("extreme but valid scenes render finite images", "[limits]") {
    const char* cases[] = {
        // tiny and huge radii
        R"([{"type": "sphere", "radius": 1e-6, "transform": {"translate": [0, 0, -1]}, "material": "phong"}])",
        R"([{"type": "sphere", "radius": 1e6, "transform": {"translate": [0, 0, -2000000]}, "material": "phong"}])",
        // a tiny blend radius
        R"([{"type": "smooth_union", "k": 1e-7, "material": "n", "children": [
             {"type": "sphere", "radius": 0.5, "transform": {"translate": [-0.25, 0, -2]}},
             {"type": "sphere", "radius": 0.5, "transform": {"translate": [0.25, 0, -2]}}]}])",
        // the camera inside a solid
        R"([{"type": "box", "half_extents": [1, 1, 1], "material": "phong"}])",
        R"([{"type": "difference", "material": "n", "children": [
             {"type": "sphere", "radius": 3}, {"type": "sphere", "radius": 0.1, "transform": {"translate": [0, 0, -1]}}]}])",
        // no surfaces at all
        "[]",
        // a huge scale and a tiny one
        R"([{"type": "pyramid", "base": 1, "height": 1, "transform": {"scale": 1e-5, "translate": [0, 0, -1e-4]}, "material": "n"}])",
        R"([{"type": "perturbed_sphere", "radius": 1, "amplitude": 0.5, "frequency": 1000, "phase": 0,
             "transform": {"translate": [0, 0, -3]}, "material": "phong"}])",
        R"([{"type": "mandelbulb", "power": 2, "iterations": 50, "transform": {"translate": [0, 0, -3]}, "material": "n"}])",
    };
    for (const char* surfaces : cases) {
        CAPTURE(surfaces);
        const scene::Scene s = scene::parse_scene(test::scene_json(surfaces, 24, 16, 2), "t.json");
        for (const char* preset : {"precise", "paper"}) {
            render::Request req;
            const marcher::Preset p = std::string(preset) == "paper" ? marcher::paper_preset()
                                                                     : marcher::precise_preset();
            req.compile = p.compile, req.march = p.march;
            req.march.max_steps = std::min(req.march.max_steps, 20000);
            req.aovs = true;
            const render::Outcome o = render::render_scene(s, req);
            CAPTURE(preset);
            CHECK(all_finite(o.image.rgb));
            CHECK(all_finite(o.image.z));
            CHECK(all_finite(o.image.normal));
        }
    }
}

TEST_CASE("a NaN never reaches an output file", "[limits]") {
    test::TempDir tmp;
    image::AovImage img(4, 3, true);
    img.rgb[3 * 5 + 1] = std::nanf("");
    CHECK_THROWS_WITH(image::write_image(img, tmp.file("x.exr")),
                      Catch::Contains("channel G of pixel (1, 1) is NaN"));
    img.rgb[3 * 5 + 1] = 0.0f;
    img.z[2] = INFINITY;
    CHECK_THROWS_WITH(image::write_image(img, tmp.file("x.exr")),
                      Catch::Contains("channel Z of pixel (2, 0) is infinite"));
    CHECK(std::filesystem::is_empty(tmp.path())); // nor a temporary file
}

TEST_CASE("an unwritable output path fails before rendering", "[faults][cli]") {
    // The render is made observable: the POV-Ray backend runs `povray` from PATH, and the one
    // found first is a stand-in that leaves a marker file. A command refused for its output
    // path must exit with one error and leave no marker: the renderer was never started.
    test::TempDir tmp;
    const std::string marker = tmp.file("povray-ran");
    const std::filesystem::path bin = tmp.path() / "bin";
    std::filesystem::create_directory(bin);
    test::fake_program(bin, "povray", "touch '" + marker + "'\nexit 1");
    const auto render_to = [&](const std::string& out) {
        return test::run_command("PATH=" + bin.string() + ":$PATH " + marchlab() +
                                 " render scenes/spheres.json --width 16 --height 16 --backend "
                                 "povray --tool-timeout 10 -o " +
                                 out);
    };
    std::ofstream(tmp.file("plain-file")) << "x";
    for (const std::string& out : {tmp.file("no/such/dir/x.png"), tmp.file("plain-file/x.png"),
                                   tmp.path().string() + "/", tmp.file("x.tiff")}) {
        const auto r = render_to(out);
        CAPTURE(out, r.output);
        CHECK(r.status == 1);
        CHECK(r.output.find("marchlab: error: ") == 0);
        CHECK_FALSE(std::filesystem::exists(marker));
    }
    // The control: with a writable path the same command does start the stand-in (which then
    // fails, so nothing is written).
    const auto r = render_to(tmp.file("ok.png"));
    CAPTURE(r.output);
    CHECK(std::filesystem::exists(marker));
    CHECK(r.status == 1);
    CHECK_FALSE(std::filesystem::exists(tmp.file("ok.png")));
}

TEST_CASE("SIGINT or SIGTERM mid-render leaves the previous file untouched", "[faults][cli]") {
    test::TempDir tmp;
    for (const char* sig : {"INT", "TERM"}) {
        const std::string out = tmp.file(std::string("previous-") + sig + ".png");
        std::ofstream(out) << "the previous result";
        // A render of minutes, signalled once marchlab has its handlers (SigCgt shows SIGINT,
        // bit 1), plus half a second: a background job of a non-interactive shell ignores
        // SIGINT until then, and a loaded machine may take seconds to get there.
        const auto r = test::run_command(
            "( " + marchlab() +
            " render scenes/mandelbulb.json --width 1440 --height 720 --spp 16 --threads 1 -o " +
            out +
            " & pid=$!; for i in $(seq 600); do m=$(awk '/^SigCgt/ {print $2}' /proc/$pid/status "
            "2>/dev/null); [ -n \"$m\" ] && [ $((0x$m & 2)) -ne 0 ] && break; sleep 0.1; done; "
            "sleep 0.5; kill -" +
            sig + " $pid; wait $pid; echo \"rc=$?\" )");
        CAPTURE(sig, r.output);
        CHECK(r.output.find("rc=130") != std::string::npos);
        CHECK(r.output.find("interrupted: no output written") != std::string::npos);
        CHECK(read_file(out) == "the previous result");
    }
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(tmp.path())) (void)e, ++files;
    CHECK(files == 2); // no temporary file left behind
}
