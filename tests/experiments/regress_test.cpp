// experiments/regress: the golden-image metric on hand-made images, and `marchlab regress`
// catching a one-percent change of one sphere's radius.
#include "experiments/regress/golden.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

image::AovImage flat_image(int w, int h) {
    image::AovImage img(w, h, true);
    for (size_t i = 0; i < img.pixels(); ++i) {
        img.rgb[3 * i] = 0.2f, img.rgb[3 * i + 1] = 0.4f, img.rgb[3 * i + 2] = 0.6f;
        img.z[i] = 2.0f + 0.001f * float(i);
        img.mask[i] = 1.0f;
    }
    return img;
}

} // namespace

TEST_CASE("the golden metric counts pixels over the thresholds, colour and depth apart",
          "[regress]") {
    const image::AovImage golden = flat_image(40, 25); // 1000 pixels
    regress::Thresholds t;                             // 0.02, 1e-4, 0.1 %
    image::AovImage same = golden;
    regress::Comparison c = regress::compare(golden, same, t);
    CHECK(c.color_failures == 0);
    CHECK(c.z_failures == 0);
    CHECK_FALSE(c.failed);

    image::AovImage one = golden; // one pixel off by 0.05 in all three channels: one failure
    for (int k = 0; k < 3; ++k) one.rgb[3 * 17 + k] += 0.05f;
    c = regress::compare(golden, one, t);
    CHECK(c.color_failures == 1);
    CHECK_THAT(c.color_max, Catch::Matchers::WithinAbs(0.05, 1e-6));
    CHECK_FALSE(c.failed); // 0.1 % of 1000 pixels is one pixel: not more than allowed
    for (int k = 0; k < 3; ++k) one.rgb[3 * 18 + k] += 0.01f; // under the threshold
    one.rgb[3 * 19] -= 0.03f;
    c = regress::compare(golden, one, t);
    CHECK(c.color_failures == 2);
    CHECK(c.failed);

    image::AovImage deeper = golden; // depth 2e-4 relative off in two pixels, 5e-5 in one
    deeper.z[3] *= 1.0002f, deeper.z[4] *= 0.9998f, deeper.z[5] *= 1.00005f;
    c = regress::compare(golden, deeper, t);
    CHECK(c.color_failures == 0);
    CHECK(c.z_failures == 2);
    CHECK(c.failed);

    image::AovImage missed = golden; // a hit turned into a miss fails in depth
    missed.z[7] = 1e10f;
    CHECK(regress::compare(golden, missed, t).z_failures == 1);

    CHECK(regress::compare(golden, flat_image(40, 26), t).size_mismatch);
}

TEST_CASE("regress catches a sphere one percent larger and nothing else", "[regress][cli]") {
    namespace fs = std::filesystem;
    test::TempDir tmp;
    const fs::path scenes = tmp.path() / "scenes";
    fs::copy(fs::path(test::kSourceDir) / "scenes", scenes, fs::copy_options::recursive);
    // The Mandelbulb's estimator is chaotic: another compiler (the sanitizer build's) turns
    // rounding into whole pixels there. regress_golden_images covers it in the Release build.
    for (const auto& e : fs::directory_iterator(scenes))
        if (e.path().extension() != ".json" || e.path().stem() == "mandelbulb")
            fs::remove_all(e.path());
    std::ifstream in(scenes / "spheres.json");
    std::stringstream text;
    text << in.rdbuf();
    in.close();
    std::string s = text.str();
    // the first sphere only: radius 0.5 -> 0.505
    const auto at = s.find("\"radius\": 0.5,");
    REQUIRE(at != std::string::npos);
    s.replace(at, 14, "\"radius\": 0.505,");
    std::ofstream(scenes / "spheres.json") << s;

    const std::string out = tmp.file("out");
    const auto r = test::run_command(std::string(test::kMarchlabBinary) + " regress --golden " +
                                     test::kSourceDir + "/results/golden --scenes " +
                                     scenes.string() + " --out " + out);
    CAPTURE(r.output);
    CHECK(r.status != 0);
    CHECK(r.output.find("regression in spheres (") != std::string::npos);
    CHECK(fs::exists(fs::path(out) / "spheres.diff.png"));
    std::ifstream js(fs::path(out) / "summary.json");
    const auto summary = nlohmann::json::parse(js);
    int failed = 0;
    for (const auto& scene : summary["scenes"]) {
        CAPTURE(scene.dump());
        CHECK(scene["failed"].get<bool>() == (scene["name"] == "spheres"));
        failed += scene["failed"].get<bool>();
        if (scene["name"] == "spheres") CHECK(scene["z_fail_percent"].get<double>() > 1.0);
    }
    CHECK(failed == 1);
}

TEST_CASE("regress refuses golden images made with other parameters", "[regress][cli]") {
    test::TempDir tmp;
    const auto r = test::run_command(std::string(test::kMarchlabBinary) + " regress --golden " +
                                     test::kSourceDir + "/results/golden --scenes " +
                                     test::kSourceDir + "/scenes --spp 2 --out " + tmp.file("o"));
    CHECK(r.status != 0);
    CHECK(r.output.find("golden images were made with") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tmp.file("o")));
}
