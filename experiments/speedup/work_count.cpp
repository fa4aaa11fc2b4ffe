#include "experiments/speedup/work_count.h"

#include "marcher/pixel.h"
#include "marcher/sdf_procedural.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace speedup {
namespace {

// Building blocks, counted once here so the per-op table below reads as sums.
constexpr int kTransform = 3 + 15; // p - origin (3 subs), then a 3x3 matrix times it (9 mul, 6 add)
constexpr int kRescale = 1;        // d * scale
constexpr int kLength3 = 6;        // 3 mul, 2 add, 1 sqrt
constexpr int kLength2 = 4;        // 2 mul, 1 add, 1 sqrt
// noise_sin: round (mul, add, floor) 3, three-part reduction (3 mul, 3 sub) 6, r^2 1, the odd
// polynomial 7, the even one 9, quadrant (mul, floor, mul, sub) 4, three selects 3, clamp 2.
constexpr int kNoiseSin = 3 + 6 + 1 + 7 + 9 + 4 + 3 + 2;
// perlin: floor 3, fraction 3, three quintic fades (7 each) 21, the three "- 1" offsets 3,
// eight gradient dots (one add each) 8, seven lerps (sub, mul, add) 21.
constexpr int kPerlin = 3 + 3 + 21 + 3 + 8 + 21;
// displaced_bound: far (add, sub) 2, far > reach 1, near (mul) 1, far > 0 1, max 1, min 1,
// 2 reach - far 2.
constexpr int kDisplacedBound = 9;
// The displaced leaves' shared prologue: |p| 6, len - (r + reach) > reach 3.
constexpr int kDisplacedPrologue = kLength3 + 3;

// A translate-only leaf's frame change is local = p - origin, 3 subs. A Bound guard is counted
// as its test, 12 (p - centre 3, length 6, - radius 1, max 1, compare 1), with the guarded
// subtree counted in full: an upper bound.
int transform_flops(const marcher::Instr& in) {
    return in.translate_only ? 3 : kTransform;
}
constexpr int kBoundGuard = 12;

// complex_power.h's binary powering: w^n is floor(log2 n) squarings (3 mul, sub, add) and
// popcount(n) - 1 products (4 mul, sub, add); x^n the same count of single multiplications.
int squarings(int n) {
    int k = 0;
    while (n > 1) n >>= 1, ++k;
    return k;
}
int products(int n) {
    int bits = 0;
    for (; n > 0; n >>= 1) bits += n & 1;
    return bits - 1;
}
int complex_pow_flops(int n) {
    return 5 * squarings(n) + 6 * products(n);
}
int real_pow_flops(int n) {
    return squarings(n) + products(n);
}

int leaf_flops(const marcher::Instr& in) {
    using marcher::Op;
    switch (in.op) {
    case Op::Sphere: // |p| - r
        return kLength3 + 1;
    case Op::Box: // q = |p| - b 3, max(q, 0) 3, its length 6, max of 3 components 2, min 1, add 1
        return 3 + 3 + kLength3 + 2 + 1 + 1;
    case Op::TriPrism:
        // sdEquilateralTriangle: r (div) 1, half side (mul) 1, base (sub) 1, right edge (2 mul,
        // 2 add) 4, two tests 2, the outside path: 2r (mul) 1 and two 2D segment distances
        // (pa, ba 4; dot/dot 3+3 and div 1; clamp 2; pa - h ba 4; length 4: 21 each) 42,
        // min 1; then opExtrude: |z| - l/2 (mul, sub) 2, max, min 2, max(w, 0) 2, length 4,
        // add 1. Longest path (outside the triangle).
        return 1 + 1 + 1 + 4 + 2 + 1 + 42 + 1 + (2 + 2 + 2 + kLength2 + 1);
    case Op::CappedCylinder: // |p.xz| 4, - (r, h/2) 3, max, min 2, max(d, 0) 2, length 4, add 1
        return kLength2 + 3 + 2 + 2 + kLength2 + 1;
    case Op::Pyramid:
        // hb 1, swap test 1, normalize (length 6, 3 div) 9, side (3 sub, dot 5) 8, two tests 2;
        // outside path: udTriangle = the normal (2 edges 6, cross 9) 15, three inside tests
        // (edge 3, cross 9, p - a 3, dot 5, compare 1) 63, the edge path (three 3D udSegment of
        // pa, ba 6, two dots 10, div 1, clamp 2, h ba 3, sub 3, length 6 = 31, and 2 min) 95;
        // the base offset (2 sub, 2 max) 4, its length (dot 3, p.y^2 2, sqrt 1) 6, min 1.
        return 1 + 1 + 9 + 8 + 2 + (15 + 63 + 95) + 4 + 6 + 1;
    case Op::InfiniteCylinder: // |p.xz| - r
        return kLength2 + 1;
    case Op::Plane: // dot(p, n) - offset
        return 5 + 1;
    case Op::PerturbedSphere:
        // |p| - r 7, three arguments (mul, add) 6, three sines, two products, c times, add.
        return kDisplacedPrologue + kLength3 + 1 + 6 + 3 * kNoiseSin + 2 + 1 + 1 + kDisplacedBound;
    case Op::PerlinSphere: {
        // |p| - r 7, f p 3, fbm: per octave freq p 3, perlin, sum/norm/amp/freq updates 5 (mul
        // amp, add sum, add norm, mul amp, mul freq); then the division 1; a times it, add.
        const int octaves = int(in.param.w) < 1 ? 1 : int(in.param.w);
        return kDisplacedPrologue + 1 /* reach = |a| * bound */ + kLength3 + 1 + 3 +
               octaves * (3 + kPerlin + 5) + 1 + 1 + 1 + kDisplacedBound;
    }
    case Op::Mandelbulb: {
        // r_set (pow, sub, div) T + 2, |p| 6, the ball test (add, compare) 2, then the
        // iterations; at the end r > 0 1, log T, 3 mul/div.
        const int iterations = int(in.param.y) < 0 ? 0 : int(in.param.y);
        constexpr int T = kTranscendentalFlops;
        const float power = in.param.x;
        int per_iteration;
        if (marcher::mandelbulb_integer_power(power)) {
            // bailout and r == 0 tests 2, rho 4, (z.z + i rho)^n, the two divisions 2 and
            // ((x + iy) / rho)^n, rho > 0 1, r^(n-1), the dr update (2 mul, add) 3, the vector
            // (2 mul) 2, + p 3, |z| 6.
            const int n = int(power);
            per_iteration = 2 + kLength2 + complex_pow_flops(n) + 2 + complex_pow_flops(n) + 1 +
                            real_pow_flops(n - 1) + 3 + 2 + 3 + kLength3;
        } else {
            // bailout and r == 0 tests 2, z.z / r 1, clamp 2, acos T, * power 1, atan T,
            // * power 1, pow T, dr update (div, 2 mul, add) 4, two + pi/2 2, four sines, the
            // spherical vector (2 mul) 2, rn * it 3, + p 3, |z| 6.
            per_iteration =
                2 + 1 + 2 + T + 1 + T + 1 + T + 4 + 2 + 4 * kNoiseSin + 2 + 3 + 3 + kLength3;
        }
        return T + 2 + kLength3 + 2 + iterations * per_iteration + 1 + T + 3;
    }
    case Op::Function: // |p| and the ball test, then about two flops per instruction
        return kLength3 + 1 + 2 * int(in.param.z) + 1;
    default:
        return 0;
    }
}

} // namespace

int flops_per_instruction(const marcher::Instr& in) {
    using marcher::Op;
    if (marcher::is_leaf(in.op)) return transform_flops(in) + leaf_flops(in) + kRescale;
    if (in.op == Op::Bound) return kBoundGuard;
    switch (in.op) {
    case Op::Union:        // a <= b ? a : b, a min
    case Op::Intersection: // a max
    case Op::Difference:   // a >= -b ? a : -b, a max (negation free)
        return 1;
    case Op::SmoothUnion:        // k > 0 test 1, |a - b| 1, k - it 1, max 1, min 1, h h / 4 / k 3,
    case Op::SmoothIntersection: // the final sub 1, the leaf-picking compare 1 (negations free)
    case Op::SmoothDifference:
        return 10;
    default:
        return 0;
    }
}

std::int64_t flops_per_evaluation(const marcher::Program& prog) {
    std::int64_t sum = 0;
    for (int i = 0; i < prog.count; ++i) sum += flops_per_instruction(prog.code[i]);
    return sum;
}

Work count_work(const marcher::Program& prog, const marcher::MarchParams& mp,
                const marcher::RenderSettings& settings) {
    const marcher::Frame frame = marcher::make_frame(prog, settings);
    const marcher::MarchParams fmp = marcher::params_for_frame(mp, frame); // as render_cpu
    const int width = settings.width, height = settings.height;
    auto rows = [&](const tbb::blocked_range<int>& r, Work w) {
        for (int y = r.begin(); y < r.end(); ++y)
            for (int x = 0; x < width; ++x)
                for (int s = 0; s < frame.spp; ++s) {
                    const marcher::Ray ray = marcher::pixel_ray(frame, x, y, s);
                    const marcher::Hit h = marcher::march(prog, fmp, ray);
                    w.rays += 1;
                    w.march_evaluations += h.steps;
                    if (!h.hit) continue;
                    w.hits += 1;
                    if (marcher::hit_needs_refiner(fmp))
                        marcher::refine_hit(prog, fmp, ray, h, &w.gradient_evaluations);
                    if (fmp.normals == marcher::Normals::Central) w.probe_evaluations += 6;
                }
        return w;
    };
    auto sum = [](Work a, const Work& b) {
        a.rays += b.rays, a.march_evaluations += b.march_evaluations, a.hits += b.hits;
        a.gradient_evaluations += b.gradient_evaluations;
        a.probe_evaluations += b.probe_evaluations;
        return a;
    };
    return tbb::parallel_reduce(tbb::blocked_range<int>(0, height, 4), Work{}, rows, sum);
}

} // namespace speedup
