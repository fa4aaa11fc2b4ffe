#include "experiments/cli/did_you_mean.h"

#include <algorithm>

namespace cli {

int edit_distance(const std::string& a, const std::string& b) {
    const size_t n = a.size(), m = b.size();
    // d[i][j]: distance between the first i characters of a and the first j of b.
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (size_t i = 0; i <= n; ++i) d[i][0] = int(i);
    for (size_t j = 0; j <= m; ++j) d[0][j] = int(j);
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    int best_distance = std::max<int>(1, int(word.size()) / 4) + 1;
    for (const auto& c : candidates) {
        const int dist = edit_distance(word, c);
        if (dist < best_distance) best_distance = dist, best = c;
    }
    if (!best.empty() || word.size() < 3) return best;
    // A unique prefix ("--thr" for "--threads") is as likely a slip as a typo.
    std::vector<std::string> prefixed;
    for (const auto& c : candidates)
        if (c.size() > word.size() && c.compare(0, word.size(), word) == 0) prefixed.push_back(c);
    return prefixed.size() == 1 ? prefixed.front() : std::string();
}

} // namespace cli
