// Repeated timings of one configuration and their summary (median, min, max). The median is
// the reported figure: it ignores the odd slow run (another process, a clock ramp) that a mean
// would absorb.
#pragma once

#include <vector>

namespace speedup {

struct Timings {
    std::vector<double> samples;
    double median() const; // of an even count: the mean of the middle two; 0 when empty
    double min() const;
    double max() const;
    bool empty() const { return samples.empty(); }
};

} // namespace speedup
