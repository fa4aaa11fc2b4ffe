// The references `marchlab validate` judges the marcher with, and what each makes of a given
// scene: how it renders it (the captions of the contact sheet and the summary table), and
// whether it can at all (the refusal names the node, and validate names a reference that can).
//
// Both are read from render::reference_support (render/scene_check.h), the dry runs of each
// reference's own translation of the scene that `marchlab check` reports too: one list of
// what the references refuse, not a second set of rules that could drift from it.
//
// Header only: the experiments' CMake target lists its sources, and this is small.
#pragma once

#include "render/scene_check.h"
#include "scenes/scene_desc.h"

#include <optional>
#include <string>
#include <vector>

namespace validate {

// In a run's order: exact Embree first, POV-Ray, tessellated Blender last.
inline const std::vector<std::string>& reference_names() {
    static const std::vector<std::string> names = {"embree", "povray", "blender"};
    return names;
}

// What each reference makes of one scene: render::reference_support's answers, asked by name.
class Support {
public:
    explicit Support(const scene::Scene& s) : refs_(render::reference_support(s)) {
        if (const render::ReferenceSupport* r = find("povray"))
            for (const int i : r->isosurfaces)
                isosurfaces_ += (isosurfaces_.empty() ? "" : ", ") + s.surfaces.at(size_t(i)).path;
    }

    // Why `reference` cannot render the scene, in its own words and naming the node
    // ("surfaces[1]: smooth_union with k > 0 has no analytic form"); nothing when it can.
    std::optional<std::string> refusal(const std::string& reference) const {
        const render::ReferenceSupport* r = find(reference);
        if (!r || r->renders) return std::nullopt;
        return r->refusal;
    }

    // The top-level surfaces POV-Ray renders as isosurfaces (its root finder, not an exact
    // object: reference/povray/sdl_writer.h), as "surfaces[1], surfaces[3]"; empty when none.
    const std::string& povray_isosurfaces() const { return isosurfaces_; }

    // How `reference` renders the scene: "exact" (Embree; POV-Ray's own objects), "isosurface"
    // (POV-Ray when any surface has no exact form), "meshes" (Blender).
    std::string method(const std::string& reference) const {
        if (reference == "blender") return "meshes";
        if (reference == "povray" && !povray_isosurfaces().empty()) return "isosurface";
        return "exact";
    }

    // "Embree (exact)", "POV-Ray (isosurface)", "Blender (meshes)".
    std::string caption(const std::string& reference) const {
        const std::string name = reference == "embree"    ? "Embree"
                                 : reference == "povray"  ? "POV-Ray"
                                 : reference == "blender" ? "Blender"
                                                          : reference;
        return name + " (" + method(reference) + ")";
    }

private:
    const render::ReferenceSupport* find(const std::string& reference) const {
        for (const auto& r : refs_)
            if (render::backend_name(r.backend) == reference) return &r;
        return nullptr;
    }

    std::vector<render::ReferenceSupport> refs_;
    std::string isosurfaces_;
};

} // namespace validate
