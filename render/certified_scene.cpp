#include "render/certified_scene.h"

#include <map>
#include <string>

namespace render {
namespace {

void resolve(scene::Node& n, const std::map<std::string, float>& bound) {
    if (auto* csg = std::get_if<scene::Csg>(&n.shape)) {
        for (auto& c : csg->children) resolve(c, bound);
    } else if (auto* f = std::get_if<scene::FunctionSurface>(&n.shape); f && !f->lipschitz) {
        f->lipschitz = bound.at(n.path);
    }
}

} // namespace

scene::Scene with_certified_lipschitz(const scene::Scene& s,
                                      std::vector<marcher::FunctionReport>* report) {
    std::vector<marcher::FunctionReport> functions = marcher::function_lipschitz(s);
    std::map<std::string, float> certified;
    for (const auto& f : functions)
        if (f.certified) certified[f.path] = f.lipschitz;
    if (report) *report = std::move(functions);
    if (certified.empty()) return s;
    scene::Scene out = s;
    for (auto& n : out.surfaces) resolve(n, certified);
    return out;
}

} // namespace render
