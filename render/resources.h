// What a render will need, checked before it starts: a render that cannot fit in memory is
// refused with a clear message instead of being killed by the kernel halfway through.
#pragma once

#include <cstdint>
#include <string>

namespace render {

// Host bytes a width x height render holds at its peak: the image planes (colour; with AOVs
// also Z, normal, mask, steps, id) and the interleaved copy an output file is written from.
std::uint64_t estimated_bytes(int width, int height, bool aovs);

// MemAvailable from /proc/meminfo, or 0 where it cannot be read (then nothing is refused).
std::uint64_t available_bytes();

// Throws std::runtime_error naming the size when `needed` exceeds 3/4 of `available`
// (available 0: unknown, no check).
void check_memory(int width, int height, bool aovs, std::uint64_t available);

} // namespace render
