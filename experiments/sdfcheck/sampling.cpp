#include "experiments/sdfcheck/sampling.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sdfcheck {
namespace {

using glm::dvec3;
using glm::vec3;

std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}
} // namespace

// Counter-based randomness: each coordinate of each attempt of each sample is a hash of
// (seed, case, sample, attempt, axis), so the points do not depend on the thread count.
double uniform01(std::uint64_t seed, std::uint64_t key, std::uint64_t i, std::uint64_t j,
                 std::uint64_t axis) {
    const std::uint64_t h = mix(seed ^ mix(key ^ mix(i ^ mix(j * 4 + axis))));
    return double(h >> 11) * 0x1p-53;
}
std::uint64_t name_key(const std::string& s) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char ch : s) h = (h ^ ch) * 0x100000001b3ULL;
    return h;
}

std::vector<vec3> sample_shell(const Case& c, const Options& o, int n) {
    const auto& shell = c.shell_distance ? c.shell_distance : c.truth;
    const std::uint64_t key = name_key(c.name + "|" + c.parameters);
    std::vector<vec3> pts(size_t(std::max(n, 0)));
    tbb::parallel_for(0, n, [&](int i) {
        for (std::uint64_t j = 0; j < 100000; ++j) {
            dvec3 u;
            for (int a = 0; a < 3; ++a) u[a] = uniform01(o.seed, key, std::uint64_t(i), j, a);
            const vec3 p(c.lo + u * (c.hi - c.lo));
            if (std::abs(shell(dvec3(p))) <= o.shell) {
                pts[size_t(i)] = p;
                return;
            }
        }
        throw std::runtime_error("sdfcheck: no shell point found for " + c.name);
    });
    return pts;
}

} // namespace sdfcheck
