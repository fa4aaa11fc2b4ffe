// experiments/cli/usage_error.cpp through the program: every command-line error is one line
// `marchlab: error: ...` naming the option, the value and what is allowed, with exit status
// 2; errors in files keep status 1; stdout and stderr keep their order in one pipe.
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {
const std::string kBin = test::kMarchlabBinary;
const std::string kScene = std::string(test::kSourceDir) + "/scenes/spheres.json";

test::CommandResult marchlab(const std::string& args) {
    return test::run_command(kBin + " " + args);
}
} // namespace

TEST_CASE("command-line errors are one line naming the option, the value and the rule", "[cli]") {
    test::TempDir dir;
    const std::string out = " -o " + dir.file("x.png");
    const std::pair<std::string, std::string> cases[] = {
        {"render " + kScene + out + " --sp 4",
         "marchlab: error: render: unknown option '--sp' (did you mean --spp?); marchlab render "
         "--help lists the options\n"},
        {"render " + kScene + out + " --spp 100000",
         "marchlab: error: render: --spp: expected an integer from 1 to 65536, got '100000'\n"},
        {"render " + kScene + out + " --eps -1",
         "marchlab: error: render: --eps: expected a number > 0 (from 1.2e-38 to 3.4e+38), got "
         "'-1'\n"},
        {"render " + kScene + out + " --backend cdua",
         "marchlab: error: render: --backend: expected one of cpu, cuda, auto, embree, povray, "
         "blender, got 'cdua' (did you mean cuda?)\n"},
        {"render " + kScene + out + " --width",
         "marchlab: error: render: --width: expected a value after it\n"},
        {"rendr " + kScene,
         "marchlab: error: unknown command 'rendr' (did you mean render?); the commands are "},
        {"render " + kScene, "marchlab: error: render: missing --output ("},
        {"render" + out, "marchlab: error: render: missing argument SCENE ("},
        {"", "marchlab: error: no command given; the commands are "},
        {"render " + kScene + out + " --spp 4 --spp 8",
         "marchlab: error: render: --spp: given more than once; give it once\n"},
        {"render " + kScene + out + " --block 8x8junk",
         "marchlab: error: render: --block: expected WxH with 1 to 1024 threads in all, e.g. "
         "8x8, got '8x8junk'\n"},
        {"render " + kScene + out + out, "marchlab: error: render: "},
        {"regress --widht 20",
         "marchlab: error: regress: unknown option '--widht' (did you mean --width?)"},
    };
    for (const auto& [args, expected] : cases) {
        const auto r = marchlab(args);
        CAPTURE(args, r.output);
        CHECK(r.status == 2);
        CHECK(r.output.rfind(expected, 0) == 0); // starts with it
        CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
        CHECK_FALSE(std::filesystem::exists(dir.file("x.png")));
    }
}

TEST_CASE("integers read as typed: a leading zero is not octal", "[cli]") {
    test::TempDir dir;
    const auto r = marchlab("render " + kScene + " --width 010 --height 08 --spp 1 -q -o " +
                            dir.file("x.png") + " --stats-json " + dir.file("s.json"));
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    std::ifstream in(dir.file("s.json"));
    const auto js = nlohmann::json::parse(in);
    CHECK(js["parameters"]["width"] == 10);
    CHECK(js["parameters"]["height"] == 8);
}

TEST_CASE("errors in files exit 1, help and version 0", "[cli]") {
    test::TempDir dir;
    const auto missing = marchlab("render /nonexistent.json -o " + dir.file("x.png"));
    CHECK(missing.status == 1);
    CHECK(missing.output.rfind("marchlab: error: /nonexistent.json", 0) == 0);
    const auto help = marchlab("--help");
    CHECK(help.status == 0);
    CHECK(help.output.find("status 2") != std::string::npos); // the convention is documented
    const auto version = marchlab("--version");
    CHECK(version.status == 0);
    CHECK(version.output.find("commit: ") != std::string::npos);
    CHECK(version.output.find("flags: ") != std::string::npos);
    CHECK(version.output.find("-ffp-contract=off") != std::string::npos);
}

TEST_CASE("per-scene lines come before the final error in one pipe", "[cli][regress]") {
    // A golden set of one scene, then the scene changed: regress prints the scene's FAIL line
    // on stdout and the verdict on stderr, and a pipe must see them in that order.
    test::TempDir dir;
    const std::filesystem::path scenes = dir.file("scenes"), golden = dir.file("golden");
    std::filesystem::create_directories(scenes);
    std::filesystem::copy_file(kScene, scenes / "spheres.json");
    const std::string common = "regress --width 16 --spp 1 --scenes " + scenes.string() +
                               " --golden " + golden.string() + " --out " + dir.file("out");
    REQUIRE(marchlab(common + " --update").status == 0);
    std::ifstream in(kScene);
    std::string s((std::istreambuf_iterator<char>(in)), {});
    s.replace(s.find("\"radius\": 0.5,"), 14, "\"radius\": 0.6,");
    std::ofstream(scenes / "spheres.json") << s;
    const auto r = marchlab(common);
    CAPTURE(r.output);
    const auto fail_line = r.output.find("regress: spheres: ");
    const auto verdict = r.output.find("marchlab: error: regression in spheres");
    REQUIRE(fail_line != std::string::npos);
    REQUIRE(verdict != std::string::npos);
    CHECK(fail_line < verdict);
}
