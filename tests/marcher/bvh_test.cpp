// marcher/bvh.h and bvh_build.h: a hard union under a bounding-volume hierarchy gives the
// flat fold's distance and leaf bit for bit (its truth: the same scene compiled without bounds,
// every operand evaluated in order), in every interpreter and in whole images, while visiting
// a small share of the operands; the builder's tree holds every operand once, in boxes that
// hold their balls.
#include "image/aov_image.h"
#include "marcher/bvh_build.h"
#include "marcher/compile.h"
#include "marcher/eval.h"
#include "marcher/eval_batch.h"
#include "marcher/eval_batch_gradient.h"
#include "marcher/eval_gradient.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"
#include "tests/support/scene_text.h"
#include "tests/support/simd_targets.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using glm::vec3;

constexpr marcher::CompileOptions kFlat{.bounds = false, .clip = false};

std::string num(float v) {
    return std::to_string(v);
}

// n operands spread over a 30 x 4 x 30 slab: spheres, boxes and capped cylinders, some
// rotated or scaled; every 7th a small union of two (an operand with code of its own); two
// exact duplicates (ties everywhere inside them); a ground plane first and an infinite
// cylinder in the middle (operands without a ball); every 50th a function surface whose value
// is NaN on a slab of its ball (the fold's NaN rule), and every 50th an intersection of a
// sphere with such a function, NaN outside the sphere. Materials alternate.
std::string field(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> xz(-15.0f, 15.0f), y(-2.0f, 2.0f), r(0.1f, 0.6f),
        angle(0.0f, 90.0f);
    const char* materials[] = {"white", "n", "phong"};
    std::string s = R"([{"type": "plane", "normal": [0, 1, 0], "offset": -3, "material": "n"})";
    const auto place = [&] {
        return R"("transform": {"translate": [)" + num(xz(rng)) + ", " + num(y(rng)) + ", " +
               num(xz(rng)) + R"(], "rotate": [)" + num(angle(rng)) + ", " + num(angle(rng)) +
               R"(, 0], "scale": )" + num(0.5f + r(rng)) + "}";
    };
    std::string duplicate;
    for (int i = 0; i < n; ++i) {
        const std::string m = R"("material": ")" + std::string(materials[i % 3]) + R"(", )";
        std::string op;
        if (i % 50 == 17) {
            op =
                R"j({"type": "function", "sdf": "length(x, y, z) - 0.5 + 0 / (1 - step(0.2, x))", )j"
                R"("lipschitz": 1, "bound": {"radius": 0.6}, )" +
                m + place() + "}";
        } else if (i % 50 == 33) {
            // NaN outside the sphere that confines the intersection, inside the function's
            // ball: its ball must hold the function's (bounds.cpp), or the NaN is left out.
            op = R"({"type": "intersection", )" + m + place() +
                 R"j(, "children": [{"type": "sphere", "radius": 0.3}, {"type": "function", )j"
                 R"j("sdf": "length(x, y, z) - 0.5 + 0 / (1 - step(0.2, x))", "lipschitz": 1, )j"
                 R"("bound": {"radius": 0.6}}]})";
        } else if (i % 50 == 21) {
            // a displaced sphere: its gradient has a SIMD form (simd_gradient.h), here on the
            // packet's gathered lanes
            op = R"({"type": "perlin_sphere", "radius": 0.4, "amplitude": 0.05, "frequency": 4, )"
                 R"("octaves": 2, )" +
                 m + place() + "}";
        } else if (i % 7 == 3) {
            op =
                R"({"type": "union", )" + m + place() +
                R"(, "children": [{"type": "sphere", "radius": )" + num(r(rng)) +
                R"(}, {"type": "box", "half_extents": [0.3, 0.2, 0.4], "transform": {"translate": [0.4, 0, 0]}}]})";
        } else if (i % 3 == 0) {
            op = R"({"type": "sphere", "radius": )" + num(r(rng)) + ", " + m + place() + "}";
        } else if (i % 3 == 1) {
            op = R"({"type": "box", "half_extents": [)" + num(r(rng)) + ", " + num(r(rng)) + ", " +
                 num(r(rng)) + "], " + m + place() + "}";
        } else {
            op = R"({"type": "capped_cylinder", "radius": )" + num(r(rng)) + R"(, "height": 1, )" +
                 m + place() + "}";
        }
        if (i == 10) duplicate = op;
        s += "," + op;
        if (i == n / 2)
            s +=
                R"(, {"type": "infinite_cylinder", "radius": 0.2, "material": "white", "transform": {"translate": [3, 0, -40], "rotate": [90, 0, 0]}})";
    }
    return s + "," + duplicate + "," + duplicate + "]";
}

scene::Scene field_scene(int n, unsigned seed, bool nested) {
    std::string surfaces = field(n, seed);
    // Nested: the whole field as one union under a top-level surface beside a sphere.
    if (nested)
        surfaces =
            R"([{"type": "union", "material": "white", "children": )" + surfaces +
            R"(}, {"type": "sphere", "radius": 1, "material": "n", "transform": {"translate": [0, 8, 0]}}])";
    std::string text = test::scene_json(surfaces, 48, 32);
    // A camera that sees the slab from above at an angle.
    const std::string from = R"("lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90)";
    text.replace(text.find(from), from.size(),
                 R"("lookfrom": [0, 25, 30], "lookat": [0, 0, 0], "vfov": 60)");
    return scene::parse_scene(text, "field.json");
}

bool same(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

vec3 random_point(std::mt19937& rng) {
    std::uniform_real_distribution<float> xz(-18.0f, 18.0f), y(-4.0f, 4.0f);
    return {xz(rng), y(rng), xz(rng)};
}

// The batched interpreters at the first n points of `batch` against the scalar ones, bit for
// bit, gradients too; returns the operands the batch visited.
long check_batch(const marcher::Program& tree, const marcher::PointBatch& batch, int n) {
    float d[marcher::kBatch];
    int leaf[marcher::kBatch], lane_visits[marcher::kBatch] = {};
    marcher::evaluate_batch(tree, batch, n, d, leaf, lane_visits);
    marcher::GradSample g[marcher::kBatch];
    marcher::evaluate_batch_with_gradient(tree, batch, n, g);
    long visits = 0;
    for (int i = 0; i < n; ++i) {
        const vec3 p(batch.x[i], batch.y[i], batch.z[i]);
        const marcher::Sample e = marcher::evaluate(tree, p);
        const marcher::GradSample ge = marcher::evaluate_with_gradient(tree, p);
        CAPTURE(n, i, p.x, p.y, p.z);
        REQUIRE(same(d[i], e.d));
        REQUIRE(leaf[i] == e.leaf);
        REQUIRE(same(g[i].d, e.d));
        REQUIRE(g[i].leaf == e.leaf);
        REQUIRE((same(g[i].grad.x, ge.grad.x) && same(g[i].grad.y, ge.grad.y) &&
                 same(g[i].grad.z, ge.grad.z)));
        REQUIRE(lane_visits[i] >= 1);
        REQUIRE(lane_visits[i] <= tree.bvh_item_count);
        visits += lane_visits[i];
    }
    return visits;
}

} // namespace

TEST_CASE("a union under a hierarchy gives the fold's distance and leaf bit for bit", "[bvh]") {
    for (const bool nested : {false, true}) {
        DYNAMIC_SECTION((nested ? "nested union" : "top-level surfaces")) {
            const scene::Scene s = field_scene(600, 5, nested);
            const auto tree = marcher::compile(s);
            const auto flat = marcher::compile(s, kFlat);
            REQUIRE(tree->options.bvh);
            REQUIRE(tree->bvh_item_count == 604); // 600, two duplicates, the plane, the cylinder
            std::mt19937 rng(11);
            marcher::PointBatch batch;
            std::vector<vec3> pts;
            long nans = 0, visits = 0;
            for (int i = 0; i < 4000; ++i) {
                // Half near the operands (where ties, kinks and NaNs are), half anywhere.
                vec3 p = random_point(rng);
                if (i % 2) {
                    const marcher::BvhItem& it =
                        tree->bvh_items[size_t(i * 7919) % size_t(tree->bvh_item_count)];
                    if (std::isfinite(it.ball.w)) p = vec3(it.ball) + 0.5f * (p / 18.0f);
                }
                const marcher::Sample a = marcher::evaluate(*flat, p);
                int v = 0;
                const marcher::Sample b = marcher::evaluate_counting(*tree, p, v);
                visits += v;
                nans += std::isnan(a.d);
                CAPTURE(p.x, p.y, p.z, a.d, b.d, a.leaf, b.leaf);
                REQUIRE(same(a.d, b.d));
                // The same leaf: the operand's own instruction in each program, so compare
                // what it is (material, surface, parameters), not its index.
                REQUIRE(a.leaf >= 0);
                REQUIRE(b.leaf >= 0);
                const marcher::Instr &la = flat->code[a.leaf], &lb = tree->code[b.leaf];
                REQUIRE(la.op == lb.op);
                REQUIRE(la.surface == lb.surface);
                REQUIRE(la.material == lb.material);
                REQUIRE(la.param == lb.param);
                REQUIRE(la.xf.origin == lb.xf.origin);
                const marcher::GradSample ga = marcher::evaluate_with_gradient(*flat, p),
                                          gb = marcher::evaluate_with_gradient(*tree, p);
                REQUIRE(same(ga.d, gb.d));
                REQUIRE((same(ga.grad.x, gb.grad.x) && same(ga.grad.y, gb.grad.y) &&
                         same(ga.grad.z, gb.grad.z)));
                pts.push_back(p);
            }
            // The batched interpreters, in batches of 64, 17 and 1 points (a packet traversal
            // of the hierarchy, bvh_union_batch), against the scalar ones, gradients too.
            long batch_visits = 0;
            size_t k = 0;
            for (int round = 0; k < pts.size(); ++round) {
                const int n = int(std::min<size_t>(pts.size() - k, round % 3 == 0   ? 64
                                                                   : round % 3 == 1 ? 17
                                                                                    : 1));
                for (int i = 0; i < n; ++i)
                    batch.x[i] = pts[k + size_t(i)].x, batch.y[i] = pts[k + size_t(i)].y,
                    batch.z[i] = pts[k + size_t(i)].z;
                batch_visits += check_batch(*tree, batch, n);
                k += size_t(n);
            }
            // Coherent batches, as a tile's rays give: 64 points within 1.5 of an operand's
            // centre, where the packet traversal runs (a spread batch, as above, goes lane by
            // lane: eval_batch.h's kPacketSpread).
            // On every SIMD target: the leaves with a SIMD gradient (simd_gradient.h) get the
            // packet's gathered lanes.
            std::uniform_real_distribution<float> near(-1.5f, 1.5f);
            test::SimdTargetGuard guard;
            marcher::simd_force_target("");
            for (const std::string& target : marcher::simd_available_targets()) {
                REQUIRE(marcher::simd_force_target(target));
                CAPTURE(target);
                for (int round = 0; round < 150; ++round) {
                    const marcher::BvhItem& it =
                        tree->bvh_items[size_t(round * 104729) % size_t(tree->bvh_item_count)];
                    if (!std::isfinite(it.ball.w)) continue;
                    for (int i = 0; i < marcher::kBatch; ++i)
                        batch.x[i] = it.ball.x + near(rng), batch.y[i] = it.ball.y + near(rng),
                        batch.z[i] = it.ball.z + near(rng);
                    check_batch(*tree, batch, marcher::kBatch);
                }
            }
            // The packet may visit more than a lane's own traversal (its order is the batch's),
            // but still a small share of the operands.
            CHECK(double(batch_visits) / 4000.0 < 60.0);
            CAPTURE(nans, visits);
            CHECK(nans > 0); // the NaN rule was exercised
            // Culling: far fewer than the 604 operands per evaluation on average.
            CHECK(double(visits) / 4000.0 < 60.0);
        }
    }
}

TEST_CASE("images with the hierarchy equal the fold's, every plane", "[bvh][render]") {
    const scene::Scene s = field_scene(300, 9, false);
    const auto tree = marcher::compile(s);
    const auto flat = marcher::compile(s, {.bounds = true, .bvh = false, .clip = true});
    REQUIRE(tree->options.bvh);
    REQUIRE_FALSE(flat->options.bvh);
    // Too many surfaces for the region program: clipped by the fallback (ray_clip.h), the
    // hierarchy's balls and the plane and cylinder's own regions. The fold's program gets the
    // same clipping (its header pointed at the tree's hierarchy, which only the clipping then
    // reads), so that the images compare the evaluation alone.
    REQUIRE(tree->options.clip);
    REQUIRE(tree->regions.count == 5);
    int hierarchies = 0;
    for (int i = 0; i < tree->regions.count; ++i)
        hierarchies += tree->regions.code[i].op == marcher::RegionOp::Hierarchy;
    REQUIRE(hierarchies == 1);
    marcher::Program fold = *flat;
    fold.regions = tree->regions;
    fold.bvh_nodes = tree->bvh_nodes, fold.bvh_node_count = tree->bvh_node_count;
    fold.bvh_items = tree->bvh_items, fold.bvh_item_count = tree->bvh_item_count;
    const marcher::MarchParams mp = marcher::precise_preset().march;
    const auto render = [&](const marcher::Program& prog) {
        image::AovImage img(s.image.width, s.image.height, true);
        marcher::render_cpu(prog, mp, s.image, image::view_of(img));
        return img;
    };
    const image::AovImage a = render(*tree), b = render(fold);
    int hits = 0;
    for (size_t i = 0; i < a.z.size(); ++i) {
        REQUIRE(same(a.z[i], b.z[i]));
        REQUIRE(a.id[i] == b.id[i]);
        REQUIRE(a.mask[i] == b.mask[i]);
        hits += a.mask[i] > 0.0f;
    }
    for (size_t i = 0; i < a.rgb.size(); ++i) REQUIRE(same(a.rgb[i], b.rgb[i]));
    for (size_t i = 0; i < a.normal.size(); ++i) REQUIRE(same(a.normal[i], b.normal[i]));
    CHECK(hits > 200);
}

TEST_CASE("the builder's tree holds every item once, in boxes that hold their balls", "[bvh]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-100.0f, 100.0f), r(0.01f, 2.0f);
    for (const int n : {1, 2, 5, 17, 1000, 20000}) {
        std::vector<marcher::BvhItem> in(static_cast<size_t>(n));
        for (int i = 0; i < n; ++i) {
            in[size_t(i)].ball = glm::vec4(u(rng), u(rng), i % 3 ? u(rng) : 0.0f, r(rng));
            in[size_t(i)].index = i;
        }
        // A cluster of coincident centres: no split can separate them.
        for (int i = 0; i < n / 10; ++i) in[size_t(i)].ball = glm::vec4(1, 2, 3, 0.5f);
        std::vector<marcher::BvhNode> nodes;
        std::vector<marcher::BvhItem> items;
        const int root = marcher::build_bvh(in, nodes, items);
        REQUIRE(root == 0);
        REQUIRE(items.size() == size_t(n));
        std::vector<int> seen(size_t(n), 0);
        // Walk the tree: every leaf's items lie in every box above them.
        struct At {
            int node, depth;
        };
        std::vector<At> todo = {{root, 1}};
        int max_depth = 0;
        std::vector<int> path_of_item(size_t(n), -1);
        while (!todo.empty()) {
            const At at = todo.back();
            todo.pop_back();
            max_depth = std::max(max_depth, at.depth);
            const marcher::BvhNode& nd = nodes[size_t(at.node)];
            if (nd.count == 0) {
                for (const int c : {nd.first, nd.first + 1}) {
                    // a child's box lies in its parent's
                    CHECK(glm::all(glm::greaterThanEqual(nodes[size_t(c)].lo, nd.lo)));
                    CHECK(glm::all(glm::lessThanEqual(nodes[size_t(c)].hi, nd.hi)));
                    todo.push_back({c, at.depth + 1});
                }
                continue;
            }
            REQUIRE(nd.count > 0);
            for (int k = nd.first; k < nd.first + nd.count; ++k) {
                const marcher::BvhItem& it = items[size_t(k)];
                ++seen[size_t(it.index)];
                const vec3 c(it.ball);
                CHECK(glm::all(glm::lessThanEqual(nd.lo, c - it.ball.w)));
                CHECK(glm::all(glm::greaterThanEqual(nd.hi, c + it.ball.w)));
            }
        }
        for (int i = 0; i < n; ++i) REQUIRE(seen[size_t(i)] == 1);
        CAPTURE(n, max_depth, nodes.size());
        CHECK(max_depth < marcher::kBvhStack);
        // Balanced enough: depth about log2(n / leaf size), far below n.
        if (n >= 1000) CHECK(max_depth <= 4 * int(std::log2(double(n))));
    }
}
