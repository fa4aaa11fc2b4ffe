// The sample points of a case: uniform in the shell |shell_distance| <= Options::shell around
// its surface, by counter-based randomness, so they do not depend on the thread count; and
// that randomness itself, for the other point sets (function_check.h's ball and sphere).
#pragma once

#include "experiments/sdfcheck/sdfcheck.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace sdfcheck {

// Uniform in [0, 1): a hash of (seed, key, sample i, attempt j, axis) alone, so a point set
// drawn from it is the same for any thread count.
double uniform01(std::uint64_t seed, std::uint64_t key, std::uint64_t i, std::uint64_t j,
                 std::uint64_t axis);
// The key of a point set: FNV-1a of its name.
std::uint64_t name_key(const std::string& s);

// Points (float, as the SDF takes them) uniform in the shell |shell_distance| <= o.shell: n of
// them in [c.lo, c.hi] (shell_distance defaults to truth), each a function of (o.seed, c.name,
// c.parameters, its index) alone. Throws when 100000 attempts find no shell point for one.
std::vector<glm::vec3> sample_shell(const Case& c, const Options& o, int n);

} // namespace sdfcheck
