#include "render/certified_scene.h"

#include "marcher/expr_compile.h"

#include <map>
#include <string>

namespace render {
namespace {

void resolve(scene::Node& n, const std::map<std::string, float>& bound) {
    if (auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        for (auto& c : csg->children) resolve(c, bound);
    } else if (auto* f = std::get_if<scene::FunctionSurface>(&n.shape)) {
        if (!f->lipschitz) f->lipschitz = bound.at(n.path);
        // The constants as the marcher rounds them (function_lipschitz has refused any that
        // fold to inf or NaN, so this cannot throw).
        f->expression = marcher::fold_constants(f->expression);
    }
}

bool has_function(const scene::Node& n) {
    if (const auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        for (const auto& c : csg->children)
            if (has_function(c)) return true;
        return false;
    }
    return std::holds_alternative<scene::FunctionSurface>(n.shape);
}

} // namespace

scene::Scene with_certified_lipschitz(const scene::Scene& s,
                                      std::vector<marcher::FunctionReport>* report) {
    std::vector<marcher::FunctionReport> functions = marcher::function_lipschitz(s);
    std::map<std::string, float> certified;
    for (const auto& f : functions)
        if (f.certified) certified[f.path] = f.lipschitz;
    if (report) *report = std::move(functions);
    bool any = false;
    for (const auto& n : s.surfaces) any = any || has_function(n);
    if (!any) return s;
    scene::Scene out = s;
    for (auto& n : out.surfaces) resolve(n, certified);
    return out;
}

} // namespace render
