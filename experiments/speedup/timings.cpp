#include "experiments/speedup/timings.h"

#include <algorithm>

namespace speedup {

double Timings::median() const {
    if (samples.empty()) return 0.0;
    std::vector<double> s = samples;
    std::sort(s.begin(), s.end());
    const size_t n = s.size();
    return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

double Timings::min() const {
    return samples.empty() ? 0.0 : *std::min_element(samples.begin(), samples.end());
}

double Timings::max() const {
    return samples.empty() ? 0.0 : *std::max_element(samples.begin(), samples.end());
}

} // namespace speedup
