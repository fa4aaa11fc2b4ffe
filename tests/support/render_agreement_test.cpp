// The GPU-against-CPU agreement rule (tests/support/render_agreement.h) on hand-made planes, so
// the rule the GPU test applies is itself checked where no GPU is.
#include "tests/support/render_agreement.h"

#include <catch2/catch.hpp>

namespace {

// 100 x 100 px: surface 0 on the left half, surface 1 on the right, everything hit at depth 2,
// grey. The edge is the two columns x = 49 and 50.
test::RenderPlanes two_halves() {
    test::RenderPlanes p(100, 100);
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 100; ++x) {
            const size_t i = size_t(y) * 100 + x;
            p.id[i] = x < 50 ? 0.0f : 1.0f;
            p.mask[i] = 1.0f, p.z[i] = 2.0f;
            p.rgb[3 * i] = p.rgb[3 * i + 1] = p.rgb[3 * i + 2] = 0.5f;
        }
    return p;
}

size_t at(int x, int y) {
    return size_t(y) * 100 + x;
}

} // namespace

TEST_CASE("identical renders agree, with 200 edge pixels found", "[agreement]") {
    const auto a = two_halves();
    const auto r = test::compare_renders(a, a);
    CAPTURE(r.summary());
    CHECK(r.ok);
    CHECK(r.edges == 200);
    CHECK(r.max_colour == 0.0);
}

TEST_CASE("an interior pixel beyond 1e-3 in colour or 2e-6 in depth fails", "[agreement]") {
    const auto a = two_halves();
    auto b = a;
    b.rgb[3 * at(10, 20) + 1] += 9e-4f; // within
    CHECK(test::compare_renders(a, b).ok);
    b.rgb[3 * at(10, 20) + 1] += 2e-4f; // 1.1e-3 in all
    auto r = test::compare_renders(a, b);
    CAPTURE(r.summary());
    CHECK_FALSE(r.ok);
    CHECK(r.interior_outliers == 1);
    CHECK(r.worst_x == 10);
    CHECK(r.worst_y == 20);

    auto c = a;
    c.z[at(70, 70)] = 2.0f * (1.0f + 1e-6f);
    CHECK(test::compare_renders(a, c).ok);
    c.z[at(70, 70)] = 2.0f * (1.0f + 4e-6f);
    r = test::compare_renders(a, c);
    CHECK_FALSE(r.ok);
    CHECK(r.max_interior_depth == Approx(4e-6).epsilon(0.05));
}

TEST_CASE("edge pixels may jump a whole sample, on at most 0.1 % of the image", "[agreement]") {
    const auto a = two_halves();
    auto b = a;
    // 10 of 10,000 pixels (the budget) on the edge column, each a whole-sample colour jump, one
    // of them also a silhouette: hit on one render, missed on the other.
    for (int y = 0; y < 10; ++y) b.rgb[3 * at(49, y)] = 0.8f;
    b.mask[at(50, 5)] = 0.0f, b.id[at(50, 5)] = -1.0f, b.z[at(50, 5)] = 1e30f;
    auto r = test::compare_renders(a, b);
    CAPTURE(r.summary());
    CHECK(r.ok);
    CHECK(r.edge_outliers == 10);
    CHECK(r.mask_differs == 1);
    CHECK(r.max_colour == Approx(0.3));
    // One more is over the budget.
    b.rgb[3 * at(50, 90)] = 0.1f;
    r = test::compare_renders(a, b);
    CHECK_FALSE(r.ok);
    CHECK(r.edge_outliers == 11);
}

TEST_CASE("a new id inside a surface makes its neighbourhood an edge", "[agreement]") {
    const auto a = two_halves();
    auto b = a;
    b.id[at(20, 20)] = 1.0f; // the other render saw surface 1 there
    b.rgb[3 * at(21, 21)] = 0.9f;
    const auto r = test::compare_renders(a, b);
    CAPTURE(r.summary());
    CHECK(r.edges == 200 + 9);
    CHECK(r.interior_outliers == 0);
    CHECK(r.ok);
}
