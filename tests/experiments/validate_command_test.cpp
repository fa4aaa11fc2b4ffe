// experiments/cli/validate_command.cpp: `marchlab validate` end to end, where it must fail.
// A threshold no float renderer can meet (p99 |dZ| / extent <= 1e-12: the marcher's depths
// are floats, about 6e-8 relative at best, and it stops up to eps = 1e-5 short of the surface)
// makes the run fail, say so, and name the threshold in the report; the same run with a
// threshold it meets by orders of magnitude passes, so the failure is the threshold's. An
// empty --references is refused before anything is rendered or written.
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
using Catch::Matchers::StartsWith;

const std::string kBin = test::kMarchlabBinary;
const std::string kScene = std::string(test::kSourceDir) + "/scenes/spheres.json";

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
                        "|dZ|/extent ") &&
                   Contains(" > 1e-12) (details in " + out + "/summary.md)"));
    CHECK_THAT(r.output, Contains("marcher / embree") && Contains(": FAIL"));

    // The report says which threshold failed and by how much; only that one (no other was set).
    const std::string md = read_file(out + "/summary.md");
    CAPTURE(md);
    CHECK_THAT(md, Contains("marcher / embree: p99 |dZ|/extent ") && Contains(" > 1e-12"));
    CHECK_THAT(md, Contains("**fail**"));
    const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
    CHECK(j.at("thresholds") == nlohmann::json{{"max_dz_p99_relative", 1e-12}});
    const auto& pair = j.at("scenes").at(0).at("pairs").at(0);
    REQUIRE(pair.at("failures").size() == 1);
    const std::string why = pair.at("failures").at(0).get<std::string>();
    CHECK_THAT(why, StartsWith("p99 |dZ|/extent ") && Contains(" > 1e-12"));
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
    CHECK(r.output.find(" pass") == std::string::npos); // nothing was compared
    CHECK_FALSE(std::filesystem::exists(out));
}
