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
    c.tessellated = true;
    c.within_bound_percent = 100.0;
    return c;
}
// Everything behind the camera: no renderer hits anything.
validate::Comparison no_hits() {
    validate::Comparison c;
    c.pixels = 100;
    return c;
}

validate::PairResult judged(const validate::Thresholds& t, const validate::Comparison& c) {
    return validate::judge_pair("marcher", c.tessellated ? "blender" : "embree", c, t);
}

// A run of one scene with these pairs, judged by `given` (and the floors with `floors`).
validate::Run run_of(const validate::Thresholds& given, bool floors,
                     const std::vector<validate::Comparison>& pairs) {
    validate::Run run;
    run.given = given, run.floors = floors;
    run.renderers = {"marcher", "embree"};
    validate::SceneResult s;
    s.scene = "scenes/spheres.json", s.name = "spheres", s.width = 10, s.height = 10;
    s.methods = {"precise preset", "exact"};
    s.seconds = {0.1, 0.2};
    for (const auto& c : pairs) s.pairs.push_back(judged(run.applied(), c));
    run.scenes = {s};
    return run;
}

} // namespace

TEST_CASE("validate judges a pair only by the thresholds that apply to it", "[validate]") {
    validate::Thresholds none;
    CHECK_FALSE(none.any());
    CHECK(none.judging(exact_pair(0.5)).empty());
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
    CHECK(f.text() == "mask disagreement <= 0.1 %, different-surface hits <= 0.1 %, p99 |dZ| / "
                      "extent <= 1e-4, p99 normal error <= 0.5°");
    // Limits at the end of their range read as words, not "<= 0 %".
    validate::Thresholds ends;
    ends.max_id_percent = 0.0, ends.min_within_bound_percent = 100.0, ends.max_dz_p99_relative = 0;
    CHECK(ends.text() == "no different-surface hits, p99 |dZ| / extent <= 0, all same-surface "
                         "hits within the tessellation bound");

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
    // The thresholds line lists the limits that judged a pair: here every one (an exact pair).
    run.renderers = {"marcher", "embree"};
    run.scenes = run_of(run.given, true, {exact_pair(1e-13)}).scenes;
    CHECK(run.thresholds_text() ==
          "mask disagreement <= 0.1 % (floors), different-surface hits <= 0.1 % (floors), p99 "
          "|dZ| / extent <= 1e-12 (given), p99 normal error <= 0.5° (floors), PSNR >= 40 dB "
          "(given)");
    CHECK(run.unapplied_text().empty());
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

TEST_CASE("validate lists only the limits that judged a pair, and says why a given one did not",
          "[validate]") {
    // --references blender --floors: the depth and normal floors judge no Blender pair, so the
    // verdict is not "by" them; nothing was given, so there is nothing to explain.
    const validate::Thresholds none;
    auto run = run_of(none, true, {meshes_pair()});
    CHECK(run.verdict() == "pass");
    CHECK(run.thresholds_text() ==
          "mask disagreement <= 0.1 % (floors), different-surface hits <= 0.1 % (floors)");
    CHECK(run.unapplied_text().empty());

    // --references blender --max-dz-p99 1e-4: judges nothing, and says which option does.
    validate::Thresholds dz;
    dz.max_dz_p99_relative = 1e-4;
    run = run_of(dz, false, {meshes_pair()});
    CHECK(run.verdict() == "not judged");
    CHECK(run.thresholds_text() == "none");
    CHECK(run.unapplied_text() ==
          "--max-dz-p99 does not apply to pairs with Blender (meshes); --min-within-bound does");
    validate::Thresholds two = dz;
    two.max_normal_p99_deg = 1.0;
    CHECK(run_of(two, false, {meshes_pair()}).unapplied_text() ==
          "--max-dz-p99 and --max-normal-p99 do not apply to pairs with Blender (meshes); "
          "--min-within-bound does");

    // --min-within-bound with Embree alone, and a depth limit over no common hits.
    validate::Thresholds bound;
    bound.min_within_bound_percent = 90.0;
    CHECK(run_of(bound, false, {exact_pair(0)}).unapplied_text() ==
          "--min-within-bound applies only to pairs with Blender (meshes), and none was rendered");
    CHECK(run_of(dz, false, {no_hits()}).unapplied_text() ==
          "--max-dz-p99 judged no pair: no pair it applies to has common hits on the same "
          "surface");

    // Mixed: the depth limit judged the exact pair, so it is listed and not explained.
    run = run_of(dz, false, {exact_pair(1e-5), meshes_pair()});
    CHECK(run.thresholds_text() == "p99 |dZ| / extent <= 1e-4 (given)");
    CHECK(run.unapplied_text().empty());
    CHECK(run.verdict() == "pass (1 of 2 pairs judged)");
}

TEST_CASE("validate judges no pair without common hits, and its summary says n/a", "[validate]") {
    test::TempDir dir;
    validate::Run run = run_of({}, true, {no_hits()});
    const auto& p = run.scenes[0].pairs[0];
    CHECK_FALSE(p.judged);
    CHECK(p.verdict() == "not judged (no common hits)");
    CHECK(run.verdict() == "not judged (no common hits)"); // never "pass" with nothing judged
    CHECK(run.thresholds_text() == "none");

    validate::write_report(run, dir.path().string());
    const std::string md = read_file(dir.file("summary.md"));
    CAPTURE(md);
    CHECK_THAT(md, Contains("| n/a | n/a | n/a | n/a |  |  |  | n/a | n/a | n/a |"));
    CHECK_THAT(md, Contains("| not judged (no common hits) |"));
    CHECK_THAT(md, Contains("- verdict: not judged (no common hits)\n"));
    CHECK(md.find("| pass |") == std::string::npos);
    const auto j = nlohmann::json::parse(read_file(dir.file("summary.json")));
    const auto& pair = j.at("scenes").at(0).at("pairs").at(0);
    CHECK(pair.at("dz").is_null());
    CHECK(pair.at("normal_deg").is_null());
    CHECK(pair.at("judged") == false);
    CHECK(pair.at("verdict") == "not judged (no common hits)");
    CHECK(j.at("verdict") == "not judged (no common hits)");
}

TEST_CASE("validate's summary records a skipped scene as not judged, with the reason",
          "[validate]") {
    test::TempDir dir;
    validate::Run run = run_of({}, true, {exact_pair(1e-5)});
    validate::SceneResult clouds;
    clouds.scene = "scenes/clouds.json", clouds.name = "clouds";
    clouds.skipped = "embree cannot render surfaces[0]: cloud material";
    run.scenes.push_back(clouds);
    CHECK(run.scenes[1].verdict() ==
          "not judged: embree cannot render surfaces[0]: cloud material");
    CHECK(run.verdict() == "pass (1 of 2 scenes not judged)");

    validate::write_report(run, dir.path().string());
    const std::string md = read_file(dir.file("summary.md"));
    CAPTURE(md);
    CHECK_THAT(md, Contains("| clouds | | | | | | | | | | | | | | | | | | | | | not judged: embree "
                            "cannot render surfaces[0]: cloud material |\n"));
    CHECK_THAT(md, Contains("### clouds\n\nVerdict: not judged: embree cannot render"));
    CHECK(md.find("clouds_sheet.png") == std::string::npos); // nothing rendered, no images
    const auto j = nlohmann::json::parse(read_file(dir.file("summary.json")));
    const auto& s = j.at("scenes").at(1);
    CHECK(s.at("verdict") == "not judged: embree cannot render surfaces[0]: cloud material");
    CHECK(s.at("skipped") == "embree cannot render surfaces[0]: cloud material");
    CHECK(s.at("pairs").empty());
    CHECK(j.at("scenes").at(0).at("skipped").is_null());
}

TEST_CASE("validate reports the depth error less the ray's rounding for the marcher's pairs, and "
          "judges it by --max-dz-ulps-p99 alone",
          "[validate]") {
    // The marcher against Embree with the rounding; Embree against POV-Ray without it.
    validate::Comparison marcher = exact_pair(2e-4);
    marcher.ray_rounding = true, marcher.ray_shifted = 100;
    marcher.dz_ulps.p99 = 1.25, marcher.dz_ray_relative.p99 = 3.5e-6;
    const validate::Comparison references = exact_pair(0.0);

    validate::Thresholds ulps;
    ulps.max_dz_ulps_p99 = 2.0;
    CHECK(ulps.text() == "p99 |dZ - ray shift| <= 2 ulps");
    CHECK(ulps.to_json() == nlohmann::json{{"max_dz_ulps_p99", 2.0}});
    CHECK(validate::Thresholds::floors().to_json().count("max_dz_ulps_p99") == 0); // not a floor
    auto run = run_of(ulps, false, {marcher, references});
    run.renderers = {"marcher", "embree", "povray"};
    run.scenes[0].pairs[1].a = "embree", run.scenes[0].pairs[1].b = "povray";
    CHECK(run.scenes[0].pairs[0].verdict() == "pass");
    CHECK(run.scenes[0].pairs[1].verdict() == "not judged"); // the references' pair: no rounding
    CHECK(run.thresholds_text() == "p99 |dZ - ray shift| <= 2 ulps (given)");
    CHECK(run.verdict() == "pass (1 of 2 pairs judged)");

    test::TempDir dir;
    validate::write_report(run, dir.path().string());
    const std::string md = read_file(dir.file("summary.md"));
    CAPTURE(md);
    CHECK_THAT(md, Contains("| p99 / extent | p99 − ray / extent | p99 − ray, ulps | tess. p99 |"));
    CHECK_THAT(md, Contains("| 2.00e-04 | 3.50e-06 | 1.25 |  |"));    // the marcher's pair
    CHECK_THAT(md, Contains("| 0.00e+00 |  |  |  |"));                // the references'
    CHECK_THAT(md, Contains("shift = −(n·δo + t n·δdir) / (n·dir)")); // and what it means
    const auto j = nlohmann::json::parse(read_file(dir.file("summary.json")));
    const auto& pairs = j.at("scenes").at(0).at("pairs");
    CHECK(pairs.at(0).at("dz_ulps").at("p99") == 1.25);
    CHECK(pairs.at(0).at("dz_ray_relative").at("p99") == 3.5e-6);
    CHECK(pairs.at(0).at("ray_shifted_hits") == 100);
    CHECK(pairs.at(1).at("dz_ulps").is_null());
    CHECK(pairs.at(1).at("ray_shifted_hits").is_null());

    // Over the limit it fails, saying by how much.
    ulps.max_dz_ulps_p99 = 1.0;
    const auto failed = judged(ulps, marcher);
    CHECK(failed.verdict() == "fail");
    CHECK(failed.failures == std::vector<std::string>{"p99 |dZ - ray shift| 1.25 ulps > 1 ulps"});

    // Given with no pair that has the rounding, it says why it judged nothing; with Blender
    // alone, as the other depth limits do.
    CHECK(run_of(ulps, false, {references}).unapplied_text() ==
          "--max-dz-ulps-p99 applies only to pairs of the marcher and an exact reference, and "
          "none was rendered");
    validate::Comparison meshes = meshes_pair();
    meshes.ray_rounding = true, meshes.ray_shifted = 100, meshes.dz_ulps.p99 = 1e6;
    CHECK(judged(ulps, meshes).verdict() == "not judged");
    CHECK(run_of(ulps, false, {meshes}).unapplied_text() ==
          "--max-dz-ulps-p99 does not apply to pairs with Blender (meshes); --min-within-bound "
          "does");
}
