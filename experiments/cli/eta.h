// The time-left estimate of a progress bar. The raw estimate, elapsed * (1 - f) / f, swings by
// minutes while few tiles are done (a sky tile is cheap, a tile of a displaced sphere is not),
// so this one waits until enough work is done to say anything ("estimating" until then), then
// counts down between updates and blends each new raw estimate in with a time constant, so the
// shown number moves smoothly. A pure function of (elapsed, fraction) samples, so it is tested
// without a clock.
#pragma once

#include <optional>

namespace cli {

class EtaEstimator {
public:
    // No estimate before this fraction of the work and this many seconds.
    static constexpr double kMinFraction = 0.01;
    static constexpr double kMinSeconds = 3.0;
    // Time constant of the blend, in seconds.
    static constexpr double kTau = 10.0;

    // Records that `fraction` of the work was done after `elapsed` seconds; returns the
    // seconds left, or nothing while still estimating.
    std::optional<double> update(double elapsed, double fraction);

private:
    std::optional<double> estimate_;
    double last_elapsed_ = 0.0;
};

} // namespace cli
