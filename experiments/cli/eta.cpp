#include "experiments/cli/eta.h"

#include <algorithm>
#include <cmath>

namespace cli {

std::optional<double> EtaEstimator::update(double elapsed, double fraction) {
    const double dt = std::max(0.0, elapsed - last_elapsed_);
    last_elapsed_ = elapsed;
    if (fraction >= 1.0) return estimate_ = 0.0;
    if (fraction < kMinFraction || elapsed < kMinSeconds) return estimate_ = std::nullopt;
    const double raw = elapsed * (1.0 - fraction) / fraction;
    if (!estimate_) return estimate_ = raw;
    const double counted_down = std::max(0.0, *estimate_ - dt);
    const double w = 1.0 - std::exp(-dt / kTau);
    estimate_ = counted_down + w * (raw - counted_down);
    return estimate_;
}

} // namespace cli
