// experiments/cli/: the pieces every command line shares (did_you_mean, option_checks,
// common_options, eta), checked in-process; cli_usage_test.cpp checks the printed lines.
#include "experiments/cli/common_options.h"
#include "experiments/cli/did_you_mean.h"
#include "experiments/cli/eta.h"
#include "experiments/cli/option_checks.h"

#include <catch2/catch.hpp>

#include <cmath>

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps", "[cli]") {
    CHECK(cli::edit_distance("", "") == 0);
    CHECK(cli::edit_distance("--sp", "--spp") == 1);        // insertion
    CHECK(cli::edit_distance("--spp", "--sp") == 1);        // deletion
    CHECK(cli::edit_distance("--seed", "--sead") == 1);     // substitution
    CHECK(cli::edit_distance("rednre", "render") == 2);     // two swaps
    CHECK(cli::edit_distance("validate", "valdiate") == 1); // one swap
    CHECK(cli::edit_distance("kitten", "sitting") == 3);    // the textbook pair
}

TEST_CASE("closest_match suggests likely slips and nothing for unrelated words", "[cli]") {
    const std::vector<std::string> opts = {"--spp", "--seed", "--threads", "--tile", "--t-max"};
    CHECK(cli::closest_match("--sp", opts) == "--spp");
    CHECK(cli::closest_match("--thread", opts) == "--threads");
    CHECK(cli::closest_match("--thr", opts) == "--threads"); // a unique prefix
    CHECK(cli::closest_match("--frobnicate", opts).empty());
    CHECK(cli::closest_match("--t", opts).empty()); // the prefix of three options
    const std::vector<std::string> cmds = {"render", "validate", "figures", "regress"};
    CHECK(cli::closest_match("rendr", cmds) == "render");
    CHECK(cli::closest_match("regres", cmds) == "regress");
    CHECK(cli::closest_match("xyz", cmds).empty());
}

namespace {
// What a validator says of `value` ("" when it accepts it).
std::string verdict(CLI::Validator v, std::string value) {
    return v(value);
}
} // namespace

TEST_CASE("option checks accept their range and name it when they refuse", "[cli]") {
    CHECK(verdict(cli::int_range(1, 65536), "1").empty());
    CHECK(verdict(cli::int_range(1, 65536), "65536").empty());
    CHECK(verdict(cli::int_range(1, 65536), "100000") ==
          "expected an integer from 1 to 65536, got '100000'");
    CHECK_FALSE(verdict(cli::int_range(1, 65536), "4.5").empty());
    CHECK_FALSE(verdict(cli::int_range(1, 65536), "").empty());
    CHECK_FALSE(verdict(cli::int_range(0, 10), "99999999999999999999").empty()); // overflow
    CHECK(verdict(cli::positive_number(), "1e-5").empty());
    CHECK(verdict(cli::positive_number(), "-1") ==
          "expected a number > 0 (from 1.2e-38 to 3.4e+38), got '-1'");
    CHECK_FALSE(verdict(cli::positive_number(), "1e-50").empty()); // a float eps of 0
    CHECK_FALSE(verdict(cli::positive_number(), "1e39").empty());  // a float t_max of inf
    CHECK(verdict(cli::non_negative_number(), "0").empty());
    CHECK_FALSE(verdict(cli::positive_number(), "0").empty());
    CHECK_FALSE(verdict(cli::positive_number(), "nan").empty());
    CHECK_FALSE(verdict(cli::positive_number(), "inf").empty());
    CHECK(verdict(cli::non_negative_number(), "0").empty());
    CHECK(verdict(cli::number_range(1, 1.99), "3") == "expected a number from 1 to 1.99, got '3'");
    CHECK(verdict(cli::one_of({"cpu", "cuda"}), "cuda").empty());
    CHECK(verdict(cli::one_of({"cpu", "cuda"}), "cdua") ==
          "expected one of cpu, cuda, got 'cdua' (did you mean cuda?)");
    CHECK(verdict(cli::list_of({"embree", "povray"}), "embree,povray").empty());
    CHECK(verdict(cli::list_of({"embree", "povray"}), "embree,pvoray") ==
          "expected one of embree, povray, got 'pvoray' (did you mean povray?)");
}

TEST_CASE("a lone --width or --height keeps the scene's aspect ratio", "[cli]") {
    const scene::ImageSettings scene{640, 480, 4, 7};
    cli::ImageOptions o;
    o.width = 320;
    CHECK(o.apply(scene).width == 320);
    CHECK(o.apply(scene).height == 240);
    o = {};
    o.height = 100; // 100 * 4/3 = 133.3
    CHECK(o.apply(scene).width == 133);
    o = {};
    o.width = 1; // 0.75 rounds to 1, and never 0
    CHECK(o.apply(scene).height == 1);
    o = {};
    o.width = 50;
    o.height = 50;
    o.spp = 2;
    o.seed = 9;
    const scene::ImageSettings both = o.apply(scene);
    CHECK(both.width == 50);
    CHECK(both.height == 50);
    CHECK(both.spp == 2);
    CHECK(both.seed == 9);
    CHECK(cli::ImageOptions{}.apply(scene).spp == 4); // nothing given: the scene's own
    o = {};
    o.height = 32768; // 43691 wide: over the limit of a side
    CHECK_THROWS_AS(o.apply(scene), std::invalid_argument);
}

TEST_CASE("the time left waits for enough work and then moves smoothly", "[cli]") {
    cli::EtaEstimator eta;
    CHECK_FALSE(eta.update(0.2, 0.0));
    CHECK_FALSE(eta.update(1.0, 0.002)); // too little done to say anything
    CHECK_FALSE(eta.update(2.0, 0.05));  // too early
    // Work done at a steady rate of 1 % a second: the estimate is the true time left.
    cli::EtaEstimator steady;
    for (int t = 3; t <= 50; ++t) {
        const auto left = steady.update(t, t / 100.0);
        REQUIRE(left);
        CHECK(std::abs(*left - (100.0 - t)) < 1e-6 * 100);
    }
    // The raw estimate swings as cheap and costly tiles finish (the issue saw 1645, 2055 and
    // 1077 s within seconds); the shown one moves by far less and keeps counting down.
    cli::EtaEstimator swinging;
    const double elapsed[] = {10.0, 10.2, 10.4, 10.6, 10.8, 11.0};
    const double fraction[] = {0.010, 0.012, 0.0121, 0.015, 0.0151, 0.0152};
    double raw_lo = 1e300, raw_hi = 0, lo = 1e300, hi = 0, previous = 1e300;
    for (int i = 0; i < 6; ++i) {
        const double raw = elapsed[i] * (1 - fraction[i]) / fraction[i];
        raw_lo = std::min(raw_lo, raw), raw_hi = std::max(raw_hi, raw);
        const auto left = swinging.update(elapsed[i], fraction[i]);
        REQUIRE(left);
        CHECK(*left < previous);
        previous = *left;
        lo = std::min(lo, *left), hi = std::max(hi, *left);
    }
    REQUIRE(raw_hi - raw_lo > 0.25 * raw_hi); // the input does swing
    CHECK(hi - lo < 0.05 * hi);
    CHECK(*swinging.update(12.0, 1.0) == 0.0); // done
}
