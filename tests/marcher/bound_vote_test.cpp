// marcher/bound_vote.h: the GPU's per-warp Bound skips, run on the CPU. A group that never
// agrees defers every skip a thread wants (it evaluates the subtree, then replaces its value by
// the skip's), which is the path a warp takes where its threads disagree, and one that agrees
// every other time mixes group skips with deferred ones; the three interpreters must then give
// their own-skip results bit for bit, hierarchy visits included, on every shipped scene (their
// bounded unions and CSG), on a hierarchy under a Bound and on one over bounded operands, at
// points in view and around them. For the value and gradient a Bound skips only where its
// subtree cannot lower the union, so a missing replacement shows in the segment evaluator's
// lines and in the visits (mutants of either fail this test).
#include "marcher/compile.h"
#include "marcher/eval_gradient.h"
#include "marcher/eval_segment.h"
#include "marcher/frame.h"
#include "marcher/pixel.h"
#include "marcher/preset.h"
#include "scenes/loader.h"
#include "tests/support/scene_files.h"
#include "tests/support/scene_text.h"
#include "tests/support/simd_targets.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <random>
#include <utility>
#include <vector>

namespace {

// NeverAgree, counting the skips it defers: the test's evidence that the path ran.
struct CountingNeverAgree {
    static inline long deferred = 0;
    static bool all(bool skip) {
        deferred += skip;
        return false;
    }
};

// A warp that agrees now and then: every other skip wanted is taken by the whole group, the
// rest deferred, so jumps past a subtree and deferred subtrees nest in one evaluation (a jump
// that lands on a deferred subtree's last instruction must settle it too).
struct SometimesAgree {
    static inline unsigned calls = 0;
    static bool all(bool skip) { return skip && (++calls & 1u); }
};

// Points along the scene's own camera rays, and uniform ones in a box around them.
std::vector<glm::vec3> points_for(const marcher::Program& prog, const scene::ImageSettings& image,
                                  unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const marcher::Frame f = marcher::make_frame(prog, image);
    std::vector<glm::vec3> pts;
    for (int i = 0; i < 3000; ++i) {
        const marcher::Ray r = marcher::pixel_ray(f, int(u(rng) * float(image.width - 1)),
                                                  int(u(rng) * float(image.height - 1)), 0);
        pts.push_back(r.origin + (30.0f * u(rng)) * r.dir);
    }
    for (int i = 0; i < 1000; ++i)
        pts.push_back(glm::vec3(8.0f * u(rng) - 4.0f, 8.0f * u(rng) - 4.0f, 8.0f * u(rng) - 4.0f));
    return pts;
}

bool same(const marcher::Sample& a, const marcher::Sample& b) {
    return test::same_bits(a.d, b.d) && a.leaf == b.leaf;
}
bool same(const marcher::DualSample& a, const marcher::DualSample& b) {
    return test::same_bits(a.d.v, b.d.v) && test::same_bits(a.d.g.x, b.d.g.x) &&
           test::same_bits(a.d.g.y, b.d.g.y) && test::same_bits(a.d.g.z, b.d.g.z) &&
           a.leaf == b.leaf;
}
bool same(const marcher::SegmentSample& a, const marcher::SegmentSample& b) {
    return test::same_bits(a.d, b.d) && a.leaf == b.leaf && test::same_bits(a.lo, b.lo) &&
           test::same_bits(a.hi, b.hi);
}

} // namespace

TEST_CASE("deferred Bound skips give every interpreter its own skips' bits, on every scene",
          "[bounds][cuda-indexing]") {
    namespace fs = std::filesystem;
    std::vector<std::pair<std::string, scene::Scene>> scenes;
    std::vector<fs::path> files = test::json_files_in(fs::path(test::kSourceDir) / "scenes");
    files.push_back(fs::path(test::kSourceDir) / "tests/data/perturbed.json");
    for (const fs::path& file : files)
        scenes.emplace_back(file.filename().string(), scene::load_scene(file.string()));
    // a hierarchy under a Bound: a sphere beside a far union of nine (its own BvhUnion, the
    // top union's costly operand), so deferred subtrees hold hierarchy visits
    std::string nine =
        R"([{"type": "sphere", "radius": 0.5, "material": "white", "transform": {"translate": [0, 0, -3]}}, {"type": "union", "material": "white", "transform": {"translate": [0, 0, -9]}, "children": [)";
    for (int i = 0; i < 9; ++i)
        nine +=
            std::string(i ? ", " : "") +
            R"({"type": "perlin_sphere", "radius": 0.3, "amplitude": 0.05, "frequency": 5, "octaves": 1, "transform": {"translate": [)" +
            std::to_string(i - 4) + R"(, 0, 0]}})";
    nine += "]}]";
    scenes.emplace_back("nine", scene::parse_scene(test::scene_json(nine, 48, 32), "nine.json"));
    // and a hierarchy over bounded operands: twelve displaced spheres and a CSG object in a row
    std::string row = "[";
    for (int i = 0; i < 12; ++i)
        row +=
            std::string(
                i % 2
                    ? R"({"type": "perlin_sphere", "radius": 0.4, "amplitude": 0.1, "frequency": 4, "octaves": 2)"
                    : R"({"type": "perturbed_sphere", "radius": 0.4, "amplitude": 0.08, "frequency": 9)") +
            R"(, "material": "white", "transform": {"translate": [)" + std::to_string(i - 6) +
            R"(, 0.2, -4]}}, )";
    row +=
        R"({"type": "difference", "material": "white", "transform": {"translate": [0, -1, -3]}, "children": [{"type": "perlin_sphere", "radius": 0.6, "amplitude": 0.1, "frequency": 3, "octaves": 1}, {"type": "box", "half_extents": [0.3, 0.3, 0.9]}]}])";
    scenes.emplace_back("row", scene::parse_scene(test::scene_json(row, 64, 32), "row.json"));
    int bounded = 0, hierarchies = 0, guarded_hierarchies = 0;
    for (const auto& [name, s] : scenes) {
        CAPTURE(name);
        const auto prog = marcher::compile(s, marcher::precise_preset().compile);
        int bounds = 0;
        for (int i = 0; i < prog->count; ++i) {
            bounds += prog->code[i].op == marcher::Op::Bound;
            hierarchies += prog->code[i].op == marcher::Op::BvhUnion;
            if (prog->code[i].op == marcher::Op::Bound)
                for (int j = i + 1; j <= i + prog->code[i].skip; ++j)
                    guarded_hierarchies += prog->code[j].op == marcher::Op::BvhUnion;
        }
        const long before = CountingNeverAgree::deferred;
        int bad = 0;
        for (const glm::vec3 p : points_for(*prog, s.image, 5)) {
            int visits = 0, visits_voted = 0;
            const marcher::Sample a =
                marcher::evaluate_range<true>(*prog, 0, prog->count, p, &visits);
            const marcher::Sample b = marcher::evaluate_range<true, CountingNeverAgree>(
                *prog, 0, prog->count, p, &visits_voted);
            const marcher::DualSample ga =
                marcher::evaluate_range_with_gradient<true>(*prog, 0, prog->count, p);
            const marcher::DualSample gb =
                marcher::evaluate_range_with_gradient<true, CountingNeverAgree>(*prog, 0,
                                                                                prog->count, p);
            const marcher::RaySegment seg{p, glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f)), 0.4f};
            const marcher::TracerParams tp;
            const marcher::SegmentSample sa =
                marcher::evaluate_segment_range<true>(*prog, 0, prog->count, seg, tp);
            const marcher::SegmentSample sb =
                marcher::evaluate_segment_range<true, CountingNeverAgree>(*prog, 0, prog->count,
                                                                          seg, tp);
            int visits_mixed = 0, seg_visits = 0, seg_visits_mixed = 0;
            const marcher::Sample c = marcher::evaluate_range<true, SometimesAgree>(
                *prog, 0, prog->count, p, &visits_mixed);
            const marcher::DualSample gc =
                marcher::evaluate_range_with_gradient<true, SometimesAgree>(*prog, 0, prog->count,
                                                                            p);
            const marcher::SegmentSample sa2 =
                marcher::evaluate_segment_range<true>(*prog, 0, prog->count, seg, tp, &seg_visits);
            const marcher::SegmentSample sc = marcher::evaluate_segment_range<true, SometimesAgree>(
                *prog, 0, prog->count, seg, tp, &seg_visits_mixed);
            const bool mixed_ok = same(a, c) && same(ga, gc) && same(sa2, sc) &&
                                  visits == visits_mixed && seg_visits == seg_visits_mixed;
            // a deferred subtree's hierarchy visits are not counted: the skip would make none
            if (same(a, b) && same(ga, gb) && same(sa, sb) && visits == visits_voted && mixed_ok)
                continue;
            if (++bad <= 3) {
                CAPTURE(p.x, p.y, p.z, a.d, b.d, a.leaf, b.leaf, ga.d.v, gb.d.v, sa.lo, sb.lo,
                        visits, visits_voted);
                CHECK(false);
            }
        }
        CHECK(bad == 0);
        // every bounded program had skips to defer
        if (bounds > 0) {
            ++bounded;
            CHECK(CountingNeverAgree::deferred > before);
        }
    }
    CHECK(bounded >= 3);
    CHECK(hierarchies >= 2);
    CHECK(guarded_hierarchies >= 1);
}

TEST_CASE("a warp that agrees skips as the thread does: the vote is the thread's own test on "
          "the CPU",
          "[bounds]") {
    CHECK(marcher::WarpVote::all(true));
    CHECK_FALSE(marcher::WarpVote::all(false));
    // nested deferrals settle innermost first, each at its own end
    marcher::Instr outer{}, inner{};
    outer.skip = 6, inner.skip = 2;
    marcher::DeferredSkips d;
    CHECK_FALSE(d.group_skips<marcher::NeverAgree>(true, outer, 10));  // ends at 16
    CHECK_FALSE(d.group_skips<marcher::NeverAgree>(true, inner, 12));  // ends at 14
    CHECK_FALSE(d.group_skips<marcher::NeverAgree>(false, inner, 13)); // not this thread's
    marcher::Sample top{1.0f, 3};
    const marcher::Sample far{marcher::kFarAway, -1};
    d.settle(13, top, far);
    CHECK(top.leaf == 3);
    d.settle(14, top, far);
    CHECK(top.leaf == -1);
    CHECK(d.pending());
    top = {2.0f, 7};
    d.settle(15, top, far);
    CHECK(top.leaf == 7);
    d.settle(16, top, far);
    CHECK(top.leaf == -1);
    CHECK_FALSE(d.pending());
}
