// experiments/cli/figures_command.cpp: which figures get pixel-footprint detail by default
// (the figure table's own lambdas), and that --footprint overrides them for every figure.
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_paths.h"

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace {

const std::string kBin = test::kMarchlabBinary;
const char* const kIds[] = {"fig1", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "functions"};
// The figures with a footprint by default: those where results/figures/footprint.md measured
// one closer to the 256-spp reference than the fixed threshold. None was, for Figures 8 and 9
// (the only ones measured), at any lambda from 0.03 to 4.
const std::set<std::string> kWithFootprint = {};

// Runs `marchlab figures` at a tiny size into `out` and returns each figure's footprint
// lambda, as its PNG's metadata records the march parameters it was rendered with.
std::map<std::string, double> footprints(const std::string& out, const std::string& extra) {
    const auto r =
        test::run_command(kBin + " figures --scenes " + std::string(test::kSourceDir) +
                          "/scenes --width 24 --height 12 --spp 1 -q --out " + out + extra);
    CAPTURE(extra, r.output);
    REQUIRE(r.status == 0);
    std::map<std::string, double> lambda;
    for (const char* id : kIds) {
        auto in = OIIO::ImageInput::open(out + "/" + id + ".png");
        REQUIRE(in);
        const auto params =
            nlohmann::json::parse(in->spec().get_string_attribute("marchlab:parameters"));
        CAPTURE(id, params.dump());
        REQUIRE(params.at("spp") == 1);
        lambda[id] = params.at("march").at("footprint").get<double>();
    }
    return lambda;
}

std::string read_text(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The README's section of one figure: from its image to the next heading.
std::string section(const std::string& md, const std::string& id) {
    const auto at = md.find("![" + id + "]");
    REQUIRE(at != std::string::npos);
    return md.substr(at, md.find("\n## ", at) - at);
}

} // namespace

TEST_CASE("each figure takes its own footprint default, which only --footprint overrides",
          "[cli]") {
    test::TempDir dir;
    const auto own = footprints(dir.file("own"), "");
    const std::string md = read_text(dir.file("own") + "/README.md");
    CHECK(md.find("Pixel-footprint detail (`--footprint`) by default: " +
                  std::string(kWithFootprint.empty() ? "none" : "fig")) != std::string::npos);
    for (const char* id : kIds) {
        CAPTURE(id, own.at(id));
        const std::string text = section(md, id);
        CAPTURE(text);
        if (kWithFootprint.count(id)) {
            CHECK(own.at(id) > 0.0);
            // The caption names the lambda the image was rendered with.
            std::ostringstream note;
            note << "footprint lambda " << own.at(id) << " (this figure's default)";
            CHECK(text.find(note.str()) != std::string::npos);
        } else {
            CHECK(own.at(id) == 0.0);
            CHECK(text.find("fixed eps") != std::string::npos);
            CHECK(text.find("footprint lambda") == std::string::npos);
        }
    }

    const auto off = footprints(dir.file("off"), " --footprint 0");
    for (const char* id : kIds) {
        CAPTURE(id);
        CHECK(off.at(id) == 0.0);
    }
    const auto three = footprints(dir.file("three"), " --footprint 3");
    const std::string md3 = read_text(dir.file("three") + "/README.md");
    for (const char* id : kIds) {
        CAPTURE(id);
        CHECK(three.at(id) == 3.0);
        CHECK(section(md3, id).find("footprint lambda 3 (--footprint)") != std::string::npos);
    }
}
