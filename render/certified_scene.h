// The scene as the references must see it: each function surface's "lipschitz": "auto"
// replaced by the bound the marcher's compiler certified for it (marcher::function_lipschitz,
// the very float compile() divides by), and its expression's constants folded in float as the
// marcher computes them (marcher::fold_constants), so that both judge the same function. The
// references never include marcher/, so they cannot certify; yet a function surface's value is f /
// L, and where it meets another surface in a smooth blend the reference must use the marcher's L to
// give the marcher's values. This is where the two layers meet, above both.
#pragma once

#include "marcher/compile.h"
#include "scenes/scene_desc.h"

#include <vector>

namespace render {

// A copy of s with every "auto" bound resolved and every expression folded (s itself when it
// has no function surface), and the bounds of all function surfaces in `report` when given.
// Throws marcher::CompileError where "auto" cannot be certified or a constant folds to inf or
// NaN (its message names the node and the reason).
scene::Scene with_certified_lipschitz(const scene::Scene& s,
                                      std::vector<marcher::FunctionReport>* report = nullptr);

} // namespace render
