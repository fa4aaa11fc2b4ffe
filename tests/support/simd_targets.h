// What the SIMD tests share: a guard that restores the CPU's best Highway target and the SIMD
// switch when a case ends, passed or not, the bitwise float comparison they hold the SIMD code
// to, and the batch of points they feed it.
#pragma once

#include "marcher/simd_eval.h"

#include <bit>
#include <cstdint>
#include <vector>

namespace test {

struct SimdTargetGuard {
    ~SimdTargetGuard() {
        marcher::simd_force_target("");
        marcher::set_simd_enabled(true);
    }
};

// Equal bits: -0 against +0 and any two NaNs of other payloads differ.
inline bool same_bits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

// Equal bits, or both NaN: where a NaN's sign and payload may differ (simd_eval.h).
inline bool same_or_both_nan(float a, float b) {
    return same_bits(a, b) || (a != a && b != b);
}

// points[first, first + count) as a PointBatch (count <= kBatch).
inline marcher::PointBatch point_batch(const std::vector<glm::vec3>& points, size_t first,
                                       int count) {
    marcher::PointBatch pts;
    for (int i = 0; i < count; ++i) {
        const glm::vec3 p = points[first + size_t(i)];
        pts.x[i] = p.x, pts.y[i] = p.y, pts.z[i] = p.z;
    }
    return pts;
}

} // namespace test
