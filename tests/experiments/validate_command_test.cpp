// experiments/cli/validate_command.cpp: `marchlab validate` end to end, on 32-pixel renders.
// A threshold no float renderer can meet (p99 |dZ| / extent <= 1e-12: the marcher's depths
// are floats, about 6e-8 relative at best, and it stops up to eps = 1e-5 short of the surface)
// makes the run fail, say so, and name the threshold in the report; the same run with a
// threshold it meets by orders of magnitude passes, so the failure is the threshold's. With
// no threshold nothing is judged; --floors judges by the documented floors. A scene a
// reference refuses, and an empty --references, are refused before anything is rendered or
// written. A thin table top that the paper preset's minimum step skips shows as hits on
// different surfaces, not in the mask.
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;

const std::string kBin = test::kMarchlabBinary;
const std::string kScene = std::string(test::kSourceDir) + "/scenes/spheres.json";
const std::string kSmooth = std::string(test::kSourceDir) + "/scenes/smooth.json";
const std::string kClouds = std::string(test::kSourceDir) + "/scenes/clouds.json";
const std::string kTable = std::string(test::kSourceDir) + "/tests/experiments/table_on_floor.json";

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

test::CommandResult validate(const std::string& out, const std::string& options) {
    return test::run_command(kBin + " validate " + kScene + " --width 32 --height 32 " + options +
                             " --out " + out);
}

} // namespace

TEST_CASE("validate exits nonzero when a threshold fails, and names it", "[cli][validate]") {
    test::TempDir dir;
    const std::string out = dir.file("strict");
    const auto r = validate(out, "--max-dz-p99 1e-12");
    CAPTURE(r.output);
    CHECK(r.status != 0);
    CHECK(r.status != -1); // it exited, and was not killed
    // The error line itself names the pair and the threshold that failed.
    CHECK_THAT(r.output,
               Contains("marchlab: error: validation failed for spheres (marcher / embree: p99 "
                        "|dZ| / extent ") &&
                   Contains(" > 1e-12) (details in " + out + "/summary.md)"));
    CHECK_THAT(r.output, Contains("marcher / embree") && Contains(": FAIL"));

    // The report says which threshold failed and by how much; only that one (no other was set).
    const std::string md = read_file(out + "/summary.md");
    CAPTURE(md);
    CHECK_THAT(md, Contains("marcher / embree: p99 |dZ| / extent ") && Contains(" > 1e-12"));
    CHECK_THAT(md, Contains("**fail**"));
    CHECK_THAT(md, Contains("- thresholds: p99 |dZ| / extent <= 1e-12 (given)\n"));
    const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(j.at("thresholds") == nlohmann::json{{"max_dz_p99_relative", 1e-12}});
    CHECK(j.at("threshold_sources") == nlohmann::json{{"max_dz_p99_relative", "given"}});
    CHECK(j.at("verdict") == "fail");
    const auto& pair = j.at("scenes").at(0).at("pairs").at(0);
    REQUIRE(pair.at("failures").size() == 1);
    const std::string why = pair.at("failures").at(0).get<std::string>();
    CHECK_THAT(why, StartsWith("p99 |dZ| / extent ") && Contains(" > 1e-12"));
    // The measured p99 it quotes exceeds the threshold, as it must to fail.
    CHECK(pair.at("dz_relative").at("p99").get<double>() > 1e-12);

    // The control: a threshold 100 times the marcher's eps over the scene's extent (about 5)
    // passes with exit status 0.
    const auto ok = validate(dir.file("loose"), "--max-dz-p99 2e-4");
    CAPTURE(ok.output);
    CHECK(ok.status == 0);
    CHECK_THAT(ok.output, Contains(": pass"));
    CHECK(ok.output.find("marchlab: error") == std::string::npos);
}

TEST_CASE("validate refuses an empty --references before writing anything", "[cli][validate]") {
    test::TempDir dir;
    const std::string out = dir.file("none");
    const auto r = validate(out, "--references \"\"");
    CAPTURE(r.output);
    CHECK(r.status != 0);
    CHECK(r.status != -1);
    CHECK_THAT(r.output, Contains("--references") && Contains("embree"));
    CHECK(r.status == 2);                               // a command-line error
    CHECK(r.output.find(" pass") == std::string::npos); // nothing was compared
    CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("validate without thresholds judges nothing, says so and exits 0", "[cli][validate]") {
    test::TempDir dir;
    const std::string out = dir.file("plain");
    const auto r = validate(out, "");
    CAPTURE(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains("marcher / embree: mask ") && Contains(": not judged\n"));
    CHECK(r.output.find("pass") == std::string::npos);
    // The last line says where the report is.
    CHECK_THAT(r.output, EndsWith("\nvalidate: report in " + out + "/summary.md\n"));

    const std::string md = read_file(out + "/summary.md");
    CAPTURE(md);
    CHECK_THAT(md, Contains("- thresholds: none\n"));
    CHECK_THAT(md, Contains("- verdict: not judged"));
    CHECK_THAT(md, Contains("| not judged |"));
    CHECK(md.find("| pass |") == std::string::npos);
    const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(j.at("thresholds") == nlohmann::json::object());
    CHECK(j.at("verdict") == "not judged");
    CHECK(j.at("scenes").at(0).at("verdict") == "not judged");
    CHECK(j.at("scenes").at(0).at("pairs").at(0).at("judged") == false);
}

TEST_CASE("validate --floors judges by the floors, and a given threshold replaces its floor",
          "[cli][validate]") {
    test::TempDir dir;
    const auto r = validate(dir.file("floors"), "--floors");
    CAPTURE(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains(": pass\n") && Contains("validate: pass, by mask disagreement "
                                                          "<= 0.1 % (floors)"));
    auto j = nlohmann::json::parse(read_file(dir.file("floors") + "/summary.json"));
    // README's floors for exact references, and the different-surface one beside the mask's.
    CHECK(j.at("thresholds") == nlohmann::json{{"max_mask_percent", 0.1},
                                               {"max_id_percent", 0.1},
                                               {"max_dz_p99_relative", 1e-4},
                                               {"max_normal_p99_deg", 0.5}});
    for (const auto& [name, source] : j.at("threshold_sources").items()) {
        CAPTURE(name);
        CHECK(source == "floors");
    }
    CHECK(j.at("verdict") == "pass");

    const auto strict = validate(dir.file("strict"), "--floors --max-dz-p99 1e-12");
    CAPTURE(strict.output);
    CHECK(strict.status == 1);
    CHECK_THAT(strict.output, Contains("p99 |dZ| / extent ") && Contains(" > 1e-12)"));
    j = nlohmann::json::parse(read_file(dir.file("strict") + "/summary.json"));
    CHECK(j.at("thresholds").at("max_dz_p99_relative") == 1e-12);
    CHECK(j.at("threshold_sources").at("max_dz_p99_relative") == "given");
    CHECK(j.at("threshold_sources").at("max_mask_percent") == "floors");
    CHECK(j.at("scenes").at(0).at("pairs").at(0).at("failures").size() == 1);
    const std::string md = read_file(dir.file("strict") + "/summary.md");
    CHECK_THAT(md, Contains("p99 |dZ| / extent <= 1e-12 (given)") &&
                       Contains("p99 normal error <= 0.5° (floors)"));
}

TEST_CASE("validate names the node a reference refuses and the reference that can judge it",
          "[cli][validate]") {
    test::TempDir dir;
    // A folder that was there stays as it was; one that was not is not made.
    std::filesystem::create_directories(dir.file("kept"));
    std::ofstream(dir.file("kept/notes.txt")) << "mine\n";
    for (const std::string& out : {dir.file("new/deeper"), dir.file("kept")}) {
        CAPTURE(out);
        // spheres.json first: it would render, but nothing is rendered before every scene is
        // known to be taken.
        const auto r = test::run_command(kBin + " validate " + kScene + " " + kSmooth +
                                         " --width 32 --out " + out);
        CAPTURE(r.output);
        CHECK(r.status == 1);
        // smooth.json's surfaces[0] has k = 0 (a hard union); surfaces[1] is the first blend.
        CHECK_THAT(r.output, Contains("marchlab: error: validate: " + kSmooth +
                                      ": embree cannot render surfaces[1]: smooth_union") &&
                                 Contains("; --references povray can judge it (isosurface); "
                                          "--skip-unsupported records such a scene as not judged "
                                          "and goes on\n"));
        CHECK(r.output.find("marcher / embree") == std::string::npos); // nothing compared
    }
    CHECK_FALSE(std::filesystem::exists(dir.file("new")));
    size_t entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.file("kept")))
        ++entries;
    CHECK(entries == 1);
    CHECK(read_file(dir.file("kept/notes.txt")) == "mine\n");
}

TEST_CASE("validate writes to marchlab-out/validate when not given --out", "[cli][validate]") {
    test::TempDir dir;
    const auto r = test::run_command("cd " + dir.path().string() + " && " + kBin + " validate " +
                                     kScene + " --width 16");
    CAPTURE(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, EndsWith("\nvalidate: report in marchlab-out/validate/summary.md\n"));
    CHECK(std::filesystem::exists(dir.file("marchlab-out/validate/summary.md")));
    CHECK(std::filesystem::exists(dir.file("marchlab-out/validate/spheres_sheet.png")));
}

TEST_CASE("validate counts a table top skipped for the floor as hits on different surfaces",
          "[cli][validate]") {
    // Embree's ids are the truth: where it meets the 0.2 mm top, the paper preset's 1e-3
    // minimum step can carry the marcher through to the floor. Every pixel still hits in
    // both, so the mask agrees; --max-id-percent sees it.
    test::TempDir dir;
    const auto paper = test::run_command(kBin + " validate " + kTable +
                                         " --width 64 --preset paper --max-id-percent 0.1 --out " +
                                         dir.file("paper"));
    CAPTURE(paper.output);
    CHECK(paper.status == 1);
    CHECK_THAT(paper.output, Contains("table_on_floor (marcher / embree: different-surface "
                                      "hits "));
    const auto j = nlohmann::json::parse(read_file(dir.file("paper") + "/summary.json"));
    const auto& p = j.at("scenes").at(0).at("pairs").at(0);
    CAPTURE(p.dump());
    CHECK(p.at("only_a") == 0);
    CHECK(p.at("only_b") == 0);
    CHECK(p.at("different_surface").get<long long>() > 30); // 37 of 3072 when written
    CHECK(p.at("different_surface_percent").get<double>() < 5.0);
    CHECK(p.at("failures").size() == 1);

    // The precise preset (no minimum step) meets the top wherever Embree does.
    const auto precise =
        test::run_command(kBin + " validate " + kTable + " --width 64 --max-id-percent 0 --out " +
                          dir.file("precise"));
    CAPTURE(precise.output);
    CHECK(precise.status == 0);
    const auto k = nlohmann::json::parse(read_file(dir.file("precise") + "/summary.json"));
    CHECK(k.at("scenes").at(0).at("pairs").at(0).at("different_surface") == 0);
}

TEST_CASE("validate judges no pair without common hits: n/a, not judged, never pass",
          "[cli][validate]") {
    // spheres.json looking the other way: every sphere is behind the camera, no pixel hits.
    test::TempDir dir;
    std::string text = read_file(kScene);
    const std::string ahead = "\"lookat\": [0, 0, -1]";
    REQUIRE(text.find(ahead) != std::string::npos);
    text.replace(text.find(ahead), ahead.size(), "\"lookat\": [0, 0, 1]");
    std::ofstream(dir.file("behind.json")) << text;
    const std::string out = dir.file("behind");
    const auto r = test::run_command(kBin + " validate " + dir.file("behind.json") +
                                     " --width 16 --height 16 --floors --out " + out);
    CAPTURE(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains("|dZ| p99 n/a, normal p99 n/a") &&
                             Contains(": not judged (no common hits)\n"));
    CHECK(r.output.find("pass") == std::string::npos);
    const std::string md = read_file(out + "/summary.md");
    CAPTURE(md);
    CHECK_THAT(md, Contains("| n/a | n/a | n/a | n/a |"));
    CHECK_THAT(md, Contains("- verdict: not judged (no common hits)\n"));
    CHECK(md.find("| pass |") == std::string::npos);
    const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(j.at("verdict") == "not judged (no common hits)");
    const auto& pair = j.at("scenes").at(0).at("pairs").at(0);
    CHECK(pair.at("common_hits") == 0);
    CHECK(pair.at("dz").is_null());
    CHECK(pair.at("normal_deg").is_null());
    CHECK(pair.at("judged") == false);
    // The threads used, not the request (0: all hardware threads).
    CHECK(j.at("parameters").at("threads").get<int>() >= 1);
}

TEST_CASE("validate refuses an --out it cannot make before rendering, and makes nothing",
          "[cli][validate]") {
    test::TempDir dir;
    std::ofstream(dir.file("a_file")) << "mine\n";
    for (const std::string& out : {std::string("/proc/marchlab-validate-test"), dir.file("a_file"),
                                   dir.file("a_file/below")}) {
        CAPTURE(out);
        const auto r = validate(out, "--floors");
        CAPTURE(r.output);
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Contains("marchlab: error: validate: --out " + out +
                                      ": cannot create the output directory: "));
        CHECK(r.output.find("marcher / embree") == std::string::npos); // nothing rendered
    }
    CHECK_FALSE(std::filesystem::exists("/proc/marchlab-validate-test"));
    CHECK(read_file(dir.file("a_file")) == "mine\n");
    size_t entries = 0; // no probe or half-made folder left beside it
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path()))
        ++entries;
    CHECK(entries == 1);
}

TEST_CASE("validate --skip-unsupported records a refused scene as not judged and goes on",
          "[cli][validate]") {
    test::TempDir dir;
    const std::string out = dir.file("all");
    const auto r = test::run_command(kBin + " validate " + kClouds + " " + kScene +
                                     " --width 16 --floors --skip-unsupported --out " + out);
    CAPTURE(r.output);
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains(kClouds + ": not judged: embree cannot render surfaces[") &&
                             Contains("spheres.json: 16x16, marcher / embree: ") &&
                             Contains("validate: pass (1 of 2 scenes not judged), by "));
    const std::string md = read_file(out + "/summary.md");
    CAPTURE(md);
    CHECK_THAT(md, Contains("| clouds |") && Contains("| not judged: embree cannot render "));
    const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
    const auto& clouds = j.at("scenes").at(0);
    CHECK_THAT(clouds.at("verdict").get<std::string>(), StartsWith("not judged: embree cannot"));
    CHECK(clouds.at("pairs").empty());
    CHECK(j.at("scenes").at(1).at("verdict") == "pass");
    CHECK(std::filesystem::exists(out + "/spheres_sheet.png"));
    CHECK_FALSE(std::filesystem::exists(out + "/clouds_sheet.png"));

    // Without the flag: refused before anything is rendered, and the error names the flag.
    const auto refused = test::run_command(kBin + " validate " + kClouds + " " + kScene +
                                           " --width 16 --out " + dir.file("none"));
    CAPTURE(refused.output);
    CHECK(refused.status == 1);
    CHECK_THAT(refused.output, Contains("--skip-unsupported"));
    CHECK_FALSE(std::filesystem::exists(dir.file("none")));
}

TEST_CASE("validate --max-dz-ulps-p99 judges the marcher's depth error less its ray's rounding",
          "[cli][validate]") {
    // No float depth is closer than about half a spacing to the exact one, so 0 ulps fails and
    // a million passes; the limit is given, not a floor.
    test::TempDir dir;
    const std::string out = dir.file("ulps");
    const auto r = validate(out, "--max-dz-ulps-p99 0");
    CAPTURE(r.output);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Contains("less the ray's rounding p99 ") && Contains(" ulps"));
    CHECK_THAT(r.output,
               Contains("marcher / embree: p99 |dZ - ray shift| ") && Contains(" ulps > 0 ulps)"));
    const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(j.at("thresholds") == nlohmann::json{{"max_dz_ulps_p99", 0.0}});
    const auto& pair = j.at("scenes").at(0).at("pairs").at(0);
    CHECK(pair.at("ray_rounding") == true);
    CHECK(pair.at("ray_shifted_hits") == pair.at("same_surface_hits"));
    CHECK(pair.at("dz_ulps").at("p99").get<double>() > 0.0);

    const auto ok = validate(dir.file("loose"), "--max-dz-ulps-p99 1e6");
    CAPTURE(ok.output);
    CHECK(ok.status == 0);
    CHECK_THAT(ok.output,
               Contains("validate: pass, by p99 |dZ - ray shift| <= 1e+06 ulps (given)"));
    CHECK(validate(dir.file("floors"), "--floors").output.find("ray shift") == std::string::npos);
}
