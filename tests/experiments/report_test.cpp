// experiments/validate/report.h: which pairs a run judges, by which thresholds and from where,
// and what summary.md and summary.json say about it, on comparisons built by hand.
#include "experiments/validate/report.h"

#include "tests/support/temp_dir.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

using Catch::Matchers::Contains;

namespace {

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// An exact pair with the given p99 |dZ| / extent, and a tessellated one (Blender's).
validate::Comparison exact_pair(double dz_p99_relative) {
    validate::Comparison c;
    c.pixels = 100, c.both = 100;
    c.dz_relative.p99 = dz_p99_relative;
    return c;
}
validate::Comparison meshes_pair() {
    validate::Comparison c = exact_pair(1.0); // its dZ is its meshes': never judged
    c.within_bound_percent = 100.0;
    return c;
}

validate::PairResult judged(const validate::Thresholds& t, const validate::Comparison& c) {
    validate::PairResult p;
    p.a = "marcher", p.b = "embree", p.cmp = c;
    p.judged = t.judges(c);
    p.failures = t.failures(c);
    return p;
}

} // namespace

TEST_CASE("validate judges a pair only by the thresholds that apply to it", "[validate]") {
    validate::Thresholds none;
    CHECK_FALSE(none.any());
    CHECK_FALSE(none.judges(exact_pair(0.5)));
    CHECK(none.failures(exact_pair(0.5)).empty());
    CHECK(judged(none, exact_pair(0.5)).verdict() == "not judged");

    // A depth limit judges an exact pair, not Blender's (its depths are its meshes').
    validate::Thresholds dz;
    dz.max_dz_p99_relative = 1e-4;
    CHECK(judged(dz, exact_pair(1e-5)).verdict() == "pass");
    CHECK(judged(dz, exact_pair(1e-3)).verdict() == "fail");
    CHECK(judged(dz, meshes_pair()).verdict() == "not judged");

    // Over several pairs: one failure fails them all; unjudged ones are counted.
    CHECK(validate::verdict_of({}) == "not judged");
    CHECK(validate::verdict_of({judged(none, exact_pair(0))}) == "not judged");
    CHECK(validate::verdict_of({judged(dz, exact_pair(0))}) == "pass");
    CHECK(validate::verdict_of({judged(dz, exact_pair(0)), judged(dz, meshes_pair())}) ==
          "pass (1 of 2 pairs judged)");
    CHECK(validate::verdict_of({judged(dz, exact_pair(1)), judged(dz, meshes_pair())}) == "fail");
}

TEST_CASE("validate's floors are the documented ones, and a given threshold replaces its floor",
          "[validate]") {
    // README, "Validation against exact ray tracing": mask disagreement <= 0.1 %, p99 |dZ| <=
    // 1e-4 of the extent, p99 normal error <= 0.5 degrees; and both hit on different surfaces
    // <= 0.1 %, as the mask.
    const auto f = validate::Thresholds::floors();
    CHECK(f.to_json() == nlohmann::json{{"max_mask_percent", 0.1},
                                        {"max_id_percent", 0.1},
                                        {"max_dz_p99_relative", 1e-4},
                                        {"max_normal_p99_deg", 0.5}});
    CHECK(f.text() == "mask disagreement <= 0.1 %, both hit, different surface <= 0.1 %, p99 "
                      "|dZ| / extent <= 1e-4, p99 normal error <= 0.5°");

    validate::Run run;
    run.given.max_dz_p99_relative = 1e-12;
    run.given.min_psnr_db = 40.0;
    CHECK(run.applied().to_json() ==
          nlohmann::json{{"max_dz_p99_relative", 1e-12}, {"min_psnr_db", 40.0}});
    CHECK(run.sources() ==
          nlohmann::json{{"max_dz_p99_relative", "given"}, {"min_psnr_db", "given"}});
    run.floors = true;
    CHECK(run.applied().to_json() == nlohmann::json{{"max_mask_percent", 0.1},
                                                    {"max_id_percent", 0.1},
                                                    {"max_dz_p99_relative", 1e-12},
                                                    {"max_normal_p99_deg", 0.5},
                                                    {"min_psnr_db", 40.0}});
    CHECK(run.sources() == nlohmann::json{{"max_mask_percent", "floors"},
                                          {"max_id_percent", "floors"},
                                          {"max_dz_p99_relative", "given"},
                                          {"max_normal_p99_deg", "floors"},
                                          {"min_psnr_db", "given"}});
    CHECK(run.thresholds_text() ==
          "mask disagreement <= 0.1 % (floors), both hit, different surface <= 0.1 % (floors), "
          "p99 |dZ| / extent <= 1e-12 (given), p99 normal error <= 0.5° (floors), PSNR >= 40 dB "
          "(given)");
    CHECK(validate::Run{}.thresholds_text() == "none");
}

TEST_CASE("validate's summary says what was judged, by what, and how each reference rendered",
          "[validate]") {
    test::TempDir dir;
    validate::Run run;
    run.command = "marchlab validate smooth.json --references povray";
    run.renderers = {"marcher", "povray"};
    validate::SceneResult s;
    s.scene = "scenes/smooth.json", s.name = "smooth", s.width = 8, s.height = 8;
    s.extent = 2.5;
    s.methods = {"precise preset", "isosurface"};
    s.isosurfaces = "surfaces[1]";
    s.seconds = {0.1, 0.2};
    s.pairs = {judged(run.applied(), exact_pair(1e-5))};
    s.pairs[0].b = "povray";
    run.scenes = {s};

    validate::write_report(run, dir.path().string());
    std::string md = read_file(dir.file("summary.md"));
    CAPTURE(md);
    CHECK_THAT(md, Contains("- thresholds: none\n"));
    CHECK_THAT(md, Contains("- verdict: not judged (no thresholds given: `--floors`"));
    CHECK_THAT(md, Contains("| marcher / povray (isosurface) |"));
    CHECK_THAT(md, Contains("| not judged |"));
    CHECK(md.find("| pass |") == std::string::npos);
    CHECK_THAT(md, Contains("POV-Ray renders surfaces[1] as isosurfaces"));
    CHECK_THAT(md, Contains("Extent 2.5 (scene units)"));
    CHECK_THAT(md, Contains("unbounded surfaces (planes, infinite cylinders) are left out"));
    auto j = nlohmann::json::parse(read_file(dir.file("summary.json")));
    CHECK(j.at("verdict") == "not judged");
    CHECK(j.at("thresholds") == nlohmann::json::object());
    CHECK(j.at("scenes").at(0).at("methods").at("povray") == "isosurface");
    CHECK(j.at("scenes").at(0).at("pairs").at(0).at("b_method") == "isosurface");
    CHECK(j.at("scenes").at(0).at("pairs").at(0).at("judged") == false);

    // The same run judged by the floors.
    run.floors = true;
    run.scenes[0].pairs = {judged(run.applied(), exact_pair(1e-5))};
    run.scenes[0].pairs[0].b = "povray";
    validate::write_report(run, dir.path().string());
    md = read_file(dir.file("summary.md"));
    CHECK_THAT(md, Contains("- thresholds: mask disagreement <= 0.1 % (floors), "));
    CHECK_THAT(md, Contains("- verdict: pass\n"));
    CHECK_THAT(md, Contains("| pass |"));
    j = nlohmann::json::parse(read_file(dir.file("summary.json")));
    CHECK(j.at("verdict") == "pass");
    CHECK(j.at("threshold_sources").at("max_normal_p99_deg") == "floors");
}
