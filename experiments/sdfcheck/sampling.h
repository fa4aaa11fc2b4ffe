// The sample points of a case: uniform in the shell |shell_distance| <= Options::shell around
// its surface, by counter-based randomness, so they do not depend on the thread count.
#pragma once

#include "experiments/sdfcheck/sdfcheck.h"

#include <glm/glm.hpp>

#include <vector>

namespace sdfcheck {

// Points (float, as the SDF takes them) uniform in the shell |shell_distance| <= o.shell: n of
// them in [c.lo, c.hi] (shell_distance defaults to truth), each a function of (o.seed, c.name,
// c.parameters, its index) alone. Throws when 100000 attempts find no shell point for one.
std::vector<glm::vec3> sample_shell(const Case& c, const Options& o, int n);

} // namespace sdfcheck
