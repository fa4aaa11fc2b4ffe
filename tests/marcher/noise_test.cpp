// Tests of marcher/noise.h against independent truth.
//
// Perlin noise is compared with a double-precision reference written here from the
// documented construction (an explicit sum over the eight corners of fade-weighted gradient
// dot products, the hash taken modulo 256 instead of through the doubled table), and its
// analytic gradient gives the sampled maximum slope. The Lipschitz constant is checked three
// ways: difference quotients of the float code on random pairs, the reference gradient on
// random points and on every cell centre of a block, and the table-independent worst case F
// of the derivation (closed form at the cell centre, a grid of positions, and a branch and
// bound whose full certification is the hidden test "[.certify]"). Gardner's texture is
// compared with a double reference that spells the documented formula out term by term.
#include "marcher/noise.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

namespace {

using glm::dvec3;
using glm::vec3;
using marcher::GardnerParams;
using marcher::kPerlinLipschitz;
using marcher::PerlinTable;

// --- Perlin reference ------------------------------------------------------------------------

// The documented gradient numbering: 12 edge midpoints, then the 4 padding vectors.
constexpr int kGrad[16][3] = {
    {1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
    {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}, {1, 1, 0}, {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};

double fade(double t) {
    return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
}
double dfade(double t) {
    return 30.0 * t * t * (1.0 - t) * (1.0 - t);
}

// Hash of lattice point (x, y, z): nested lookups, each index reduced modulo 256.
int corner_hash(const PerlinTable& t, long x, long y, long z) {
    auto P = [&](long i) { return static_cast<long>(t.perm[((i % 256) + 256) % 256]); };
    return static_cast<int>(P(P(P(x) + y) + z) & 15);
}

struct RefValue {
    double n;
    dvec3 grad;
};

// Corner c = (c & 1, c >> 1 & 1, c >> 2 & 1) of the cell at position f: its weight W_c(f) (the
// product of fades), the weight's gradient and the offset f - c.
struct Corner {
    double W;
    dvec3 gradW, r;
};
Corner corner(int c, dvec3 f) {
    const int ci[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
    double w[3], dw[3];
    for (int a = 0; a < 3; ++a) {
        w[a] = ci[a] ? fade(f[a]) : 1.0 - fade(f[a]);
        dw[a] = ci[a] ? dfade(f[a]) : -dfade(f[a]);
    }
    return {w[0] * w[1] * w[2],
            dvec3(dw[0] * w[1] * w[2], w[0] * dw[1] * w[2], w[0] * w[1] * dw[2]),
            f - dvec3(ci[0], ci[1], ci[2])};
}

// Noise and analytic gradient at cell position f in [0, 1)^3 for corner gradients g[c]
// (corner c = (c & 1, c >> 1 & 1, c >> 2 & 1)), from n = sum_c W_c(f) g_c . (f - c).
RefValue cell_ref(const int (&g)[8][3], dvec3 f) {
    RefValue out{0.0, dvec3(0.0)};
    for (int c = 0; c < 8; ++c) {
        const Corner k = corner(c, f);
        const double d = g[c][0] * k.r[0] + g[c][1] * k.r[1] + g[c][2] * k.r[2];
        out.n += k.W * d;
        out.grad += k.W * dvec3(g[c][0], g[c][1], g[c][2]) + d * k.gradW;
    }
    return out;
}

// The reference noise at p: the cell's gradients from the hash, then cell_ref.
RefValue perlin_ref(const PerlinTable& t, dvec3 p) {
    const dvec3 fl = glm::floor(p);
    int g[8][3];
    for (int c = 0; c < 8; ++c) {
        const int h = corner_hash(t, static_cast<long>(fl.x) + (c & 1),
                                  static_cast<long>(fl.y) + ((c >> 1) & 1),
                                  static_cast<long>(fl.z) + ((c >> 2) & 1));
        for (int a = 0; a < 3; ++a) g[c][a] = kGrad[h][a];
    }
    return cell_ref(g, p - fl);
}

// --- The table-independent worst case F of the Lipschitz derivation --------------------------

double top2(double a, double b, double c) {
    a = std::abs(a), b = std::abs(b), c = std::abs(c);
    return a + b + c - std::min(a, std::min(b, c));
}

// sum_c |W_c u + (grad W_c . u) r_c|_(2): the largest u . grad n over all gradient choices.
double worst_directional(dvec3 f, dvec3 u) {
    double total = 0.0;
    for (int c = 0; c < 8; ++c) {
        const Corner k = corner(c, f);
        const double gu = k.gradW.x * u.x + k.gradW.y * u.y + k.gradW.z * u.z;
        total += top2(k.W * u.x + gu * k.r[0], k.W * u.y + gu * k.r[1], k.W * u.z + gu * k.r[2]);
    }
    return total;
}

// Interval arithmetic for the branch and bound.
struct Iv {
    double lo, hi;
};
Iv operator+(Iv a, Iv b) {
    return {a.lo + b.lo, a.hi + b.hi};
}
Iv operator-(Iv a, Iv b) {
    return {a.lo - b.hi, a.hi - b.lo};
}
Iv operator*(Iv a, Iv b) {
    const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
Iv operator*(Iv a, double s) {
    return s >= 0 ? Iv{a.lo * s, a.hi * s} : Iv{a.hi * s, a.lo * s};
}
double absmax(Iv a) {
    return std::max(std::abs(a.lo), std::abs(a.hi));
}
Iv fade_iv(Iv t) {
    return {fade(t.lo), fade(t.hi)};
} // fade increases on [0, 1]
Iv dfade_iv(Iv t) { // dfade rises on [0, 1/2], falls on [1/2, 1]
    const double a = dfade(t.lo), b = dfade(t.hi);
    return {std::min(a, b), (t.lo <= 0.5 && t.hi >= 0.5) ? dfade(0.5) : std::max(a, b)};
}

// A box of cell positions f and of directions u = e_face + a e_(face+1) + b e_(face+2).
struct Box {
    Iv f[3], a, b;
    int face;
};

// An upper bound of F over the box. For each f, F(f, u) is convex in u (a sum of norms of
// linear maps), so over the (a, b) rectangle it peaks at a corner; each corner direction is
// bounded by interval arithmetic over the f box and divided by the smallest |u| of the box.
double box_upper_bound(const Box& B) {
    Iv W[8], gW[8][3], r[8][3];
    Iv s[3], ds[3];
    for (int a = 0; a < 3; ++a) s[a] = fade_iv(B.f[a]), ds[a] = dfade_iv(B.f[a]);
    for (int c = 0; c < 8; ++c) {
        Iv w[3], dw[3];
        for (int a = 0; a < 3; ++a) {
            const bool hi = (c >> a) & 1;
            w[a] = hi ? s[a] : Iv{1, 1} - s[a];
            dw[a] = hi ? ds[a] : Iv{-ds[a].hi, -ds[a].lo};
            r[c][a] = hi ? B.f[a] - Iv{1, 1} : B.f[a];
        }
        W[c] = w[0] * w[1] * w[2];
        gW[c][0] = dw[0] * w[1] * w[2];
        gW[c][1] = w[0] * dw[1] * w[2];
        gW[c][2] = w[0] * w[1] * dw[2];
    }
    double best = 0.0;
    for (double av : {B.a.lo, B.a.hi}) {
        for (double bv : {B.b.lo, B.b.hi}) {
            double u[3];
            u[B.face] = 1.0, u[(B.face + 1) % 3] = av, u[(B.face + 2) % 3] = bv;
            double total = 0.0;
            for (int c = 0; c < 8; ++c) {
                const Iv gu = gW[c][0] * u[0] + gW[c][1] * u[1] + gW[c][2] * u[2];
                total +=
                    top2(absmax(W[c] * u[0] + gu * r[c][0]), absmax(W[c] * u[1] + gu * r[c][1]),
                         absmax(W[c] * u[2] + gu * r[c][2]));
            }
            best = std::max(best, total);
        }
    }
    auto min_sq = [](Iv v) {
        return v.lo <= 0 && v.hi >= 0 ? 0.0 : std::min(v.lo * v.lo, v.hi * v.hi);
    };
    return best / std::sqrt(1.0 + min_sq(B.a) + min_sq(B.b));
}

// True when F <= target over the whole cell. By symmetry (reflections f_a -> 1 - f_a and axis
// permutations map the gradient set to itself) f ranges over sorted [0, 1/2]^3; u and -u give
// the same F, so the three cube faces with (a, b) in [-1, 1]^2 cover every direction.
bool certify_worst_case(double target, long* boxes) {
    std::vector<Box> stack;
    for (int face = 0; face < 3; ++face)
        stack.push_back(Box{{{0, 0.5}, {0, 0.5}, {0, 0.5}}, {-1, 1}, {-1, 1}, face});
    *boxes = 0;
    while (!stack.empty()) {
        const Box b = stack.back();
        stack.pop_back();
        ++*boxes;
        if (b.f[0].lo > b.f[1].hi || b.f[1].lo > b.f[2].hi) continue; // outside the sorted wedge
        if (box_upper_bound(b) <= target) continue;
        // Split the widest side (positions weighted 4x: they span 1/2, directions span 2).
        Box lo = b, hi = b;
        Iv* lo_side[5] = {&lo.f[0], &lo.f[1], &lo.f[2], &lo.a, &lo.b};
        Iv* hi_side[5] = {&hi.f[0], &hi.f[1], &hi.f[2], &hi.a, &hi.b};
        int k = 0;
        double widest = -1.0;
        for (int i = 0; i < 5; ++i) {
            const double w = (lo_side[i]->hi - lo_side[i]->lo) * (i < 3 ? 4.0 : 1.0);
            if (w > widest) widest = w, k = i;
        }
        if (widest < 1e-9) return false; // a point above target
        const double mid = 0.5 * (lo_side[k]->lo + lo_side[k]->hi);
        lo_side[k]->hi = mid;
        hi_side[k]->lo = mid;
        stack.push_back(lo);
        stack.push_back(hi);
    }
    return true;
}

// --- Gardner reference -------------------------------------------------------------------------

// The documented formula term by term, in double, with explicit arrays FX_i, FY_i, C_i, PX_i,
// PY_i (1-based as in the paper).
double gardner_raw_ref(const GardnerParams& g, dvec3 p) {
    const double kPi = 3.14159265358979323846;
    const int n = std::clamp(g.n, 4, 7);
    double FX[8], FY[8], C[8], PX[8], PY[8];
    FX[1] = g.fx, FY[1] = g.fy, C[1] = g.c;
    for (int i = 2; i <= n; ++i) {
        FX[i] = 2.0 * FX[i - 1];
        FY[i] = 2.0 * FY[i - 1];
        C[i] = 0.707 * C[i - 1];
    }
    PX[1] = PY[1] = 0.0;
    for (int i = 2; i <= n; ++i) {
        PX[i] = kPi / 2 * std::sin(0.5 * FY[i - 1] * p.y) + kPi * std::sin(FX[i] * p.z / 2);
        PY[i] = kPi / 2 * std::sin(0.5 * FX[i - 1] * p.x) + kPi * std::sin(FY[i] * p.z / 2);
    }
    double sx = 0.0, sy = 0.0;
    for (int i = 1; i <= n; ++i) {
        sx += C[i] * std::sin(FX[i] * p.x + PX[i]) + g.t0;
        sy += C[i] * std::sin(FY[i] * p.y + PY[i]) + g.t0;
    }
    return sx * sy;
}

// --- Sampling helpers ------------------------------------------------------------------------

std::vector<vec3> random_points(std::uint32_t seed, int count, float lo, float hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<vec3> out(count);
    for (auto& p : out) p = vec3(u(rng), u(rng), u(rng));
    return out;
}

vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    vec3 v;
    do v = vec3(n(rng), n(rng), n(rng));
    while (glm::length(v) < 1e-3f);
    return glm::normalize(v);
}

} // namespace

// --- The permutation table ---------------------------------------------------------------------

TEST_CASE("make_perlin_table is a permutation of 0..255, stored twice", "[noise]") {
    for (std::uint32_t seed : {0u, 1u, 2u, 7u, 42u, 12345u, 0xdeadbeefu, 0xffffffffu}) {
        CAPTURE(seed);
        const PerlinTable t = marcher::make_perlin_table(seed);
        std::array<int, 256> count{};
        for (int i = 0; i < 256; ++i) ++count[t.perm[i]];
        for (int v = 0; v < 256; ++v) {
            CAPTURE(v);
            REQUIRE(count[v] == 1);
        }
        for (int i = 0; i < 256; ++i) REQUIRE(t.perm[256 + i] == t.perm[i]);
    }
}

TEST_CASE("make_perlin_table is fixed by its seed and differs between seeds", "[noise]") {
    const PerlinTable a = marcher::make_perlin_table(3), b = marcher::make_perlin_table(3);
    REQUIRE(std::equal(a.perm, a.perm + 512, b.perm));
    // Different seeds: nearly every entry differs (a random pair agrees at ~1 of 256).
    for (std::uint32_t other : {0u, 4u, 1000u}) {
        const PerlinTable c = marcher::make_perlin_table(other);
        int same = 0;
        for (int i = 0; i < 256; ++i) same += a.perm[i] == c.perm[i];
        CAPTURE(other, same);
        REQUIRE(same < 16);
    }
    // Not the identity either.
    int fixed = 0;
    for (int i = 0; i < 256; ++i) fixed += a.perm[i] == i;
    REQUIRE(fixed < 16);
}

namespace {

// Wellons' "lowbias32" as published (https://nullprogram.com/blog/2018/07/31/), written out
// here rather than taken from rng.h: the hash noise.h documents for its shuffle.
std::uint32_t lowbias32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// The documented table: a Fisher-Yates shuffle of the identity, i from 255 down to 1, swapping
// entries i and j = floor(h (i + 1) / 2^32) with h = hash32(i ^ hash32(seed)); then stored
// twice.
PerlinTable documented_table(std::uint32_t seed) {
    std::array<int, 256> p;
    for (int i = 0; i < 256; ++i) p[i] = i;
    for (int i = 255; i >= 1; --i) {
        const std::uint64_t h = lowbias32(std::uint32_t(i) ^ lowbias32(seed));
        const int j = int((h * std::uint64_t(i + 1)) / (std::uint64_t(1) << 32));
        std::swap(p[i], p[j]);
    }
    PerlinTable t;
    for (int i = 0; i < 512; ++i) t.perm[i] = static_cast<unsigned char>(p[i % 256]);
    return t;
}

} // namespace

TEST_CASE("make_perlin_table builds the documented shuffle; every platform builds the same",
          "[noise]") {
    // rng.h's hash32 is the published lowbias32 (spot values and a sweep).
    for (std::uint32_t x : {0u, 1u, 2u, 255u, 0x80000000u, 0xdeadbeefu, 0xffffffffu})
        REQUIRE(marcher::hash32(x) == lowbias32(x));
    for (std::uint32_t x = 0; x < 4096; ++x)
        REQUIRE(marcher::hash32(x * 0x9e3779b9u) == lowbias32(x * 0x9e3779b9u));
    // The table from the documented construction, for several seeds (seed 0 is the default
    // that every noise image uses, so a change to it must be deliberate).
    for (std::uint32_t seed : {0u, 1u, 5u, 42u, 12345u, 0xdeadbeefu, 0xffffffffu}) {
        CAPTURE(seed);
        const PerlinTable want = documented_table(seed), got = marcher::make_perlin_table(seed);
        for (int i = 0; i < 512; ++i) {
            CAPTURE(i, int(got.perm[i]), int(want.perm[i]));
            REQUIRE(got.perm[i] == want.perm[i]);
        }
    }
}

// --- Perlin noise ----------------------------------------------------------------------------

TEST_CASE("perlin is exactly 0 at integer lattice points", "[noise]") {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> coord(-5000, 5000);
    for (std::uint32_t seed : {0u, 9u}) {
        const PerlinTable t = marcher::make_perlin_table(seed);
        for (int i = 0; i < 20000; ++i) {
            const vec3 p(float(coord(rng)), float(coord(rng)), float(coord(rng)));
            CAPTURE(seed, p.x, p.y, p.z);
            REQUIRE(marcher::perlin(t, p) == 0.0f);
        }
        REQUIRE(marcher::perlin(t, vec3(0.0f)) == 0.0f);
        REQUIRE(marcher::perlin(t, vec3(-1.0f, -256.0f, 255.0f)) == 0.0f);
    }
}

TEST_CASE("perlin matches the documented construction", "[noise]") {
    // Double reference: corner sum, gradient table as documented, hash modulo 256. Both take
    // frac of the same float p, which is exact, so only the float rounding of the fade and the
    // interpolation differs (a few ulp of corner values up to 2).
    for (std::uint32_t seed : {0u, 5u}) {
        const PerlinTable t = marcher::make_perlin_table(seed);
        double worst = 0.0;
        for (const vec3& p : random_points(21 + seed, 40000, -300.0f, 300.0f)) {
            const double ref = perlin_ref(t, dvec3(p)).n;
            const double got = marcher::perlin(t, p);
            worst = std::max(worst, std::abs(got - ref));
            CAPTURE(seed, p.x, p.y, p.z, ref, got);
            REQUIRE(std::abs(got - ref) <= 4e-6);
        }
        WARN("seed " << seed << ": max |perlin - reference| " << worst);
    }
}

TEST_CASE("perlin is continuous across cell faces and repeats every 256 units", "[noise]") {
    const PerlinTable t = marcher::make_perlin_table(0);
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> cell(-100, 100);
    std::uniform_real_distribution<float> frac(0.0f, 1.0f);
    for (int i = 0; i < 2000; ++i) {
        // Just either side of a face x = integer: the values meet (Lipschitz step only).
        const float x = float(cell(rng)), y = cell(rng) + frac(rng), z = cell(rng) + frac(rng);
        const float below = marcher::perlin(t, vec3(std::nextafter(x, -1e9f), y, z));
        const float at = marcher::perlin(t, vec3(x, y, z));
        REQUIRE(std::abs(below - at) <= 1e-5f);
        // Period 256 along each axis (exact: the fractional parts are the same floats).
        REQUIRE(marcher::perlin(t, vec3(x + 256.0f, y, z)) == at);
    }
}

TEST_CASE("perlin is deterministic across calls and threads", "[noise]") {
    const PerlinTable t = marcher::make_perlin_table(0);
    const std::vector<vec3> pts = random_points(77, 50000, -1000.0f, 1000.0f);
    auto evaluate = [&](std::vector<std::uint32_t>& out) {
        out.resize(pts.size());
        for (std::size_t i = 0; i < pts.size(); ++i)
            out[i] = std::bit_cast<std::uint32_t>(marcher::perlin(t, pts[i]) +
                                                  marcher::fbm(t, pts[i], 4, 2.0f, 0.5f) +
                                                  marcher::gardner(GardnerParams{}, pts[i]));
    };
    std::vector<std::uint32_t> main_a, main_b, th1, th2;
    evaluate(main_a);
    evaluate(main_b);
    std::thread a([&] { evaluate(th1); });
    std::thread b([&] { evaluate(th2); });
    a.join();
    b.join();
    REQUIRE(main_a == main_b);
    REQUIRE(th1 == main_a);
    REQUIRE(th2 == main_a);
    // And a few fixed values against the double reference on the documented table (built in
    // this file, not by make_perlin_table), which pin the construction as a whole. Margin
    // 1e-6: frac(p) is exact for these small coordinates, so only the float fade, corner
    // values (|g . r| <= 2) and seven lerps round, a few ulps of 1 each (sampled worst over
    // random points below 4e-6 at |p| up to 300, where frac itself loses bits).
    const PerlinTable doc = documented_table(0);
    for (const vec3 p : {vec3(0.5f, 0.25f, -1.75f), vec3(10.3f, -7.1f, 3.3f),
                         vec3(-3.7f, 0.9f, 12.05f), vec3(100.5f, -0.5f, 1.5f)}) {
        const double want = perlin_ref(doc, dvec3(p)).n;
        CAPTURE(p.x, p.y, p.z, want);
        REQUIRE(std::abs(want) > 0.05); // not a value near 0 that any table could give
        REQUIRE(marcher::perlin(t, p) == Approx(want).margin(1e-6));
    }
}

TEST_CASE("perlin's range and spread", "[noise]") {
    const PerlinTable t = marcher::make_perlin_table(0);
    double lo = 1e9, hi = -1e9, sum = 0.0, sum2 = 0.0;
    const std::vector<vec3> pts = random_points(3, 100000, -100.0f, 100.0f);
    for (const vec3& p : pts) {
        const double v = marcher::perlin(t, p);
        lo = std::min(lo, v), hi = std::max(hi, v), sum += v, sum2 += v * v;
    }
    const double n = double(pts.size()), mean = sum / n;
    const double sd = std::sqrt((sum2 - n * mean * mean) / (n - 1));
    WARN("perlin over 1e5 samples: range [" << lo << ", " << hi << "], mean " << mean << ", sd "
                                            << sd);
    CHECK(lo >= -1.05);
    CHECK(hi <= 1.05);
    CHECK(hi - lo > 1.2); // it does use its range
    CHECK(std::abs(mean) < 0.01);
    CHECK(sd > 0.1);
    CHECK(sd < 0.5);
}

TEST_CASE("perlin obeys its Lipschitz bound, which is not loose", "[noise]") {
    const PerlinTable t = marcher::make_perlin_table(0);
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> pos(-60.0f, 60.0f), logd(-3.0f, 0.0f);
    double worst_quotient = 0.0;
    for (int i = 0; i < 100000; ++i) {
        const vec3 p(pos(rng), pos(rng), pos(rng));
        const vec3 q = p + std::pow(10.0f, logd(rng)) * random_unit(rng);
        const double dist = glm::length(dvec3(q) - dvec3(p)); // of the floats actually used
        const double diff = std::abs(double(marcher::perlin(t, q)) - marcher::perlin(t, p));
        worst_quotient = std::max(worst_quotient, diff / dist);
        CAPTURE(p.x, p.y, p.z, q.x, q.y, q.z, diff, dist);
        REQUIRE(diff <= kPerlinLipschitz * dist + 1e-6); // 1e-6: float rounding of the values
    }
    // The steepest gradient actually present, from the reference's analytic gradient: at
    // random points, and at every cell centre of a 64^3 block (where the worst case sits).
    double max_grad = 0.0;
    for (const vec3& p : random_points(4, 200000, -60.0f, 60.0f))
        max_grad = std::max(max_grad, glm::length(perlin_ref(t, dvec3(p)).grad));
    const double random_max = max_grad;
    for (int x = 0; x < 64; ++x)
        for (int y = 0; y < 64; ++y)
            for (int z = 0; z < 64; ++z)
                max_grad = std::max(
                    max_grad, glm::length(perlin_ref(t, dvec3(x + 0.5, y + 0.5, z + 0.5)).grad));
    WARN("K = " << kPerlinLipschitz << "; max difference quotient " << worst_quotient
                << "; max |grad| at 2e5 random points " << random_max
                << ", with the 64^3 cell centres " << max_grad);
    CHECK(max_grad <= kPerlinLipschitz);
    CHECK(worst_quotient <= kPerlinLipschitz);
    CHECK(max_grad >= 0.5 * kPerlinLipschitz); // within a factor 2: not absurdly loose
    CHECK(random_max >= 0.5 * kPerlinLipschitz);
}

TEST_CASE("kPerlinLipschitz bounds the worst case over every gradient assignment", "[noise]") {
    // At the cell centre along x the worst case is 15/4 in closed form.
    REQUIRE(worst_directional(dvec3(0.5), dvec3(1, 0, 0)) == Approx(3.75).epsilon(1e-12));
    REQUIRE(kPerlinLipschitz >= 3.75f);
    // It is attained: with gradients (0, +-1, +-1) making the corner values -1 on x = 0 and +1
    // on x = 1 (at the centre r_c = (1/2 - c)), the gradient there is (15/4, 0, 0).
    int g[8][3];
    for (int c = 0; c < 8; ++c) {
        const int side = (c & 1) ? 1 : -1; // wanted sign of g_c . r_c
        const int ry = ((c >> 1) & 1) ? -1 : 1, rz = ((c >> 2) & 1) ? -1 : 1; // signs of r_c
        g[c][0] = 0, g[c][1] = side * ry, g[c][2] = side * rz;
    }
    const RefValue centre = cell_ref(g, dvec3(0.5));
    REQUIRE(centre.grad.x == Approx(3.75).epsilon(1e-12));
    REQUIRE(std::abs(centre.grad.y) < 1e-12);
    REQUIRE(std::abs(centre.grad.z) < 1e-12);
    // On a grid of positions and directions nothing exceeds K.
    std::mt19937 rng(8);
    std::vector<dvec3> dirs;
    for (int i = 0; i < 400; ++i) dirs.push_back(dvec3(random_unit(rng)));
    for (int a = 0; a < 3; ++a) {
        dvec3 e(0.0);
        e[a] = 1.0;
        dirs.push_back(e);
    }
    double worst = 0.0;
    for (int i = 0; i <= 12; ++i)
        for (int j = 0; j <= 12; ++j)
            for (int k = 0; k <= 12; ++k)
                for (const dvec3& u : dirs)
                    worst = std::max(worst, worst_directional(dvec3(i, j, k) / 12.0, u));
    CAPTURE(worst);
    REQUIRE(worst <= kPerlinLipschitz);
    REQUIRE(worst >= 3.75 - 1e-9); // the grid contains the centre
    // A quick branch and bound: F <= 4.5 over the whole cell (the 3.76 certificate is
    // "[.certify]").
    long boxes = 0;
    REQUIRE(certify_worst_case(4.5, &boxes));
}

TEST_CASE("certify kPerlinLipschitz by branch and bound (minutes)", "[.certify][noise]") {
    long boxes = 0;
    const bool ok = certify_worst_case(double(kPerlinLipschitz), &boxes);
    WARN("branch and bound: " << boxes << " boxes");
    REQUIRE(ok);
}

// --- fBm and to_unit ---------------------------------------------------------------------------

TEST_CASE("to_unit maps noise to [0, 1]", "[noise]") {
    REQUIRE(marcher::to_unit(-1.0f) == 0.0f);
    REQUIRE(marcher::to_unit(0.0f) == 0.5f);
    REQUIRE(marcher::to_unit(1.0f) == 1.0f);
    REQUIRE(marcher::to_unit(-3.0f) == 0.0f);
    REQUIRE(marcher::to_unit(7.0f) == 1.0f);
    const PerlinTable t = marcher::make_perlin_table(0);
    for (const vec3& p : random_points(6, 20000, -50.0f, 50.0f)) {
        const float n = marcher::perlin(t, p), v = marcher::to_unit(n);
        REQUIRE(v >= 0.0f);
        REQUIRE(v <= 1.0f);
        REQUIRE(v == Approx(0.5 * (n + 1.0)).margin(1e-6));
    }
}

TEST_CASE("fbm stays in perlin's range and obeys fbm_lipschitz", "[noise]") {
    const PerlinTable t = marcher::make_perlin_table(0);
    // One octave is perlin itself; the bound's closed form for 4 octaves, lacunarity 2, gain
    // 1/2: sum (1/2)^i 2^i K / sum (1/2)^i = 4 K / 1.875.
    for (const vec3& p : random_points(12, 1000, -20.0f, 20.0f))
        REQUIRE(marcher::fbm(t, p, 1, 2.0f, 0.5f) == marcher::perlin(t, p));
    REQUIRE(marcher::fbm_lipschitz(1, 2.0f, 0.5f) == Approx(kPerlinLipschitz));
    REQUIRE(marcher::fbm_lipschitz(4, 2.0f, 0.5f) == Approx(4.0 * kPerlinLipschitz / 1.875));
    REQUIRE(marcher::fbm_lipschitz(0, 2.0f, 0.5f) == Approx(kPerlinLipschitz));

    struct Case {
        int octaves;
        float lacunarity, gain;
    };
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> pos(-30.0f, 30.0f), logd(-3.5f, -0.5f);
    for (const Case c :
         {Case{4, 2.0f, 0.5f}, Case{6, 2.0f, 0.5f}, Case{3, 3.0f, 0.35f}, Case{5, 1.9f, 0.7f}}) {
        CAPTURE(c.octaves, c.lacunarity, c.gain);
        const float K = marcher::fbm_lipschitz(c.octaves, c.lacunarity, c.gain);
        double lo = 1e9, hi = -1e9, worst_quotient = 0.0;
        for (int i = 0; i < 30000; ++i) {
            const vec3 p(pos(rng), pos(rng), pos(rng));
            const vec3 q = p + std::pow(10.0f, logd(rng)) * random_unit(rng);
            const double a = marcher::fbm(t, p, c.octaves, c.lacunarity, c.gain);
            const double b = marcher::fbm(t, q, c.octaves, c.lacunarity, c.gain);
            lo = std::min(lo, a), hi = std::max(hi, a);
            const double dist = glm::length(dvec3(q) - dvec3(p));
            worst_quotient = std::max(worst_quotient, std::abs(a - b) / dist);
            REQUIRE(std::abs(a - b) <= K * dist + 2e-6);
        }
        CAPTURE(lo, hi, worst_quotient, K);
        CHECK(lo >= -1.05);
        CHECK(hi <= 1.05);
        CHECK(hi - lo > 0.5);
        CHECK(worst_quotient >= 0.25 * K); // octaves' peaks rarely align: a looser factor
    }
}

// --- Gardner ---------------------------------------------------------------------------------

TEST_CASE("noise_sin agrees with the library sine", "[noise]") {
    // Against double-precision std::sin of the same float argument.
    std::mt19937 rng(18);
    for (float range : {4.0f, 100.0f, 1000.0f}) {
        std::uniform_real_distribution<float> x(-range, range);
        double worst = 0.0;
        for (int i = 0; i < 200000; ++i) {
            const float v = x(rng);
            worst = std::max(worst, std::abs(double(marcher::noise_sin(v)) - std::sin(double(v))));
        }
        CAPTURE(range, worst);
        REQUIRE(worst <= 2e-7);
    }
    // Exact zeros and extremes where the reduction is exact.
    REQUIRE(marcher::noise_sin(0.0f) == 0.0f);
    REQUIRE(marcher::noise_sin(1.57079633f) == Approx(1.0).margin(1e-7));
    REQUIRE(marcher::noise_sin(-1.57079633f) == Approx(-1.0).margin(1e-7));
    REQUIRE(std::abs(marcher::noise_sin(1e6f)) <= 1.0f); // far out: bounded, if less accurate
}

TEST_CASE("gardner_raw follows the documented formula", "[noise]") {
    for (const GardnerParams g : {GardnerParams{}, GardnerParams{4, 1.3f, 0.7f, 0.8f, 0.25f},
                                  GardnerParams{7, 0.5f, 2.0f, 1.5f, 1.0f}}) {
        CAPTURE(g.n, g.fx, g.fy, g.c, g.t0);
        for (const vec3& p : random_points(14, 5000, -5.0f, 5.0f)) {
            const double ref = gardner_raw_ref(g, dvec3(p));
            CAPTURE(p.x, p.y, p.z, ref);
            // float sines of arguments up to 2^6 * 5 * 2: a few 1e-5 of the raw scale (~40)
            REQUIRE(marcher::gardner_raw(g, p) == Approx(ref).margin(2e-3));
        }
    }
}

TEST_CASE("gardner_k is 1 / (sum C_i + n T0)^2", "[noise]") {
    double sum_c = 0.0, c = 1.0;
    for (int i = 0; i < 6; ++i) sum_c += c, c *= 0.707;
    REQUIRE(marcher::gardner_k(GardnerParams{}) ==
            Approx(1.0 / ((sum_c + 3.0) * (sum_c + 3.0))).epsilon(1e-6));
    REQUIRE(marcher::gardner_k(GardnerParams{6, 1, 1, 0, 0}) == 0.0f);
}

TEST_CASE("gardner is in [0, 1], varies, and k normalises its maximum", "[noise]") {
    for (int n = 4; n <= 7; ++n) {
        for (float t0 : {0.5f, 0.75f, 1.0f}) {
            GardnerParams g;
            g.n = n;
            g.t0 = t0;
            CAPTURE(n, t0);
            const float k = marcher::gardner_k(g);
            double lo = 1e9, hi = -1e9, raw_max = -1e9, raw_absmax = 0.0;
            for (const vec3& p : random_points(15 + n, 100000, -10.0f, 10.0f)) {
                const double v = marcher::gardner(g, p), raw = k * marcher::gardner_raw(g, p);
                REQUIRE(v >= 0.0);
                REQUIRE(v <= 1.0);
                lo = std::min(lo, v), hi = std::max(hi, v);
                raw_max = std::max(raw_max, raw);
                raw_absmax = std::max(raw_absmax, std::abs(raw));
            }
            CAPTURE(lo, hi, raw_max);
            CHECK(hi - lo > 0.2);            // not constant
            CHECK(raw_max >= 0.5);           // k does not under-use the range...
            CHECK(raw_max <= 1.05);          // ...nor overflow it
            CHECK(raw_absmax <= 1.0 + 1e-6); // the bound |k raw| <= 1 of the derivation
            if (n == 6 && t0 == 0.5f)
                WARN("gardner defaults: T in [" << lo << ", " << hi << "], max k*raw " << raw_max);
        }
    }
}

TEST_CASE("gardner depends on z through the phases", "[noise]") {
    // A solid texture: moving along z alone changes it (PX_1 = PY_1 = 0, so only terms i > 1).
    const GardnerParams g;
    int changed = 0;
    for (const vec3& p : random_points(16, 1000, -5.0f, 5.0f))
        changed += std::abs(marcher::gardner_raw(g, p) -
                            marcher::gardner_raw(g, p + vec3(0.0f, 0.0f, 0.37f))) > 1e-3f;
    REQUIRE(changed > 900);
}

TEST_CASE("gardner clamps n to Gardner's 4..7", "[noise]") {
    const std::vector<vec3> pts = random_points(17, 1000, -5.0f, 5.0f);
    auto same = [&](int n_out, int n_in) {
        GardnerParams a, b;
        a.n = n_out;
        b.n = n_in;
        if (marcher::gardner_k(a) != marcher::gardner_k(b)) return false;
        for (const vec3& p : pts)
            if (marcher::gardner_raw(a, p) != marcher::gardner_raw(b, p)) return false;
        return true;
    };
    REQUIRE(marcher::gardner_terms(GardnerParams{-3}) == 4);
    REQUIRE(marcher::gardner_terms(GardnerParams{12}) == 7);
    REQUIRE(same(0, 4));
    REQUIRE(same(3, 4));
    REQUIRE(same(8, 7));
    REQUIRE(same(100, 7));
    REQUIRE_FALSE(same(5, 4));
}
