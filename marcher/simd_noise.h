// The integer half of noise.h's perlin in SIMD lanes, shared by simd_eval.cpp (distances) and
// simd_gradient.cpp (AD gradients): a lattice cell's index from the floor of a coordinate, and
// the hashes of its eight corners, perm[perm[perm[X + i] + Y + j] + Z + k], gathered from a
// table of packed neighbours (PermPairs: entry h holds perm[h] and perm[h + 1], the two each
// level of the hash reads), so a cell takes seven gathers instead of fourteen. The integers
// are the scalar code's, so the noise keeps its bits. Per target, included inside a
// foreach_target.h file as simd_ops.h is.
#if defined(MARCHER_SIMD_NOISE_H_) == defined(HWY_TARGET_TOGGLE) // NOLINT
#ifdef MARCHER_SIMD_NOISE_H_
#undef MARCHER_SIMD_NOISE_H_
#else
#define MARCHER_SIMD_NOISE_H_
#endif

#include "marcher/noise.h"
#include "marcher/simd_ops.h" // per target too: VI, VF, S(), gabs

#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace marcher {
namespace HWY_NAMESPACE {

// Built from the program's permutation at the first vector that needs the noise (2 KiB).
struct PermPairs {
    const PerlinTable& perm;
    bool built = false;
    HWY_ALIGN std::int32_t pairs[512];

    explicit PermPairs(const PerlinTable& t) : perm(t) {}
    const std::int32_t* get() {
        if (!built) {
            for (int i = 0; i < 512; ++i)
                pairs[i] = std::int32_t(perm.perm[i]) |
                           (i + 1 < 512 ? std::int32_t(perm.perm[i + 1]) << 16 : 0);
            built = true;
        }
        return pairs;
    }
};

// noise.h's perlin_cell: floor & 255, and 0 where the floor is not an int (NaN, |x| >= 2^31),
// on every target (the vector conversions saturate, the one-lane ones would be undefined).
HWY_INLINE VI perlin_cell(VF fl) {
    fl = hn::IfThenElseZero(gabs(fl) < S(2147483648.0f), fl);
    return hn::And(hn::ConvertTo(DI(), fl), hn::Set(DI(), 255));
}

// The corner (i, j, k) hash of cell (X, Y, Z), as h[i + 2 j + 4 k].
struct CornerHashes {
    VI h[8];
};
HWY_INLINE CornerHashes perlin_hashes(const std::int32_t* pairs, VI X, VI Y, VI Z) {
    const DI di;
    const VI low16 = hn::Set(di, 0xFFFF);
    const auto pair = [&](VI at, VI& first, VI& next) { // perm[at], perm[at + 1]
        const VI g = hn::GatherIndex(di, pairs, at);
        first = hn::And(g, low16), next = hn::ShiftRight<16>(g);
    };
    VI pX, pX1, pA, pA1, pB, pB1;
    pair(X, pX, pX1);
    const VI A = pX + Y, B = pX1 + Y;
    pair(A, pA, pA1), pair(B, pB, pB1);
    CornerHashes c;
    pair(pA + Z, c.h[0], c.h[4]);  // AA
    pair(pB + Z, c.h[1], c.h[5]);  // BA
    pair(pA1 + Z, c.h[2], c.h[6]); // AB
    pair(pB1 + Z, c.h[3], c.h[7]); // BB
    return c;
}

} // namespace HWY_NAMESPACE
} // namespace marcher
HWY_AFTER_NAMESPACE();

#endif // MARCHER_SIMD_NOISE_H_
