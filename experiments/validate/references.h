// The references `marchlab validate` judges the marcher with, and what each makes of a given
// scene: how it renders it (the captions of the contact sheet and the summary table), and
// whether it can at all (the refusal names the node, and validate names a reference that can).
//
// Whether a reference can render a scene is asked of its own translation of the scene, with
// nothing rendered: Embree's tracer construction, POV-Ray's SDL writer, Blender's export (at a
// coarse tessellation, which changes no refusal). So the answer is the reference's, not a
// second list of rules that could drift from it.
//
// Header only: the experiments' CMake target lists its sources, and this is small.
#pragma once

#include "reference/blender/scene_export.h"
#include "reference/embree/tracer.h"
#include "reference/povray/isosurface_writer.h"
#include "reference/povray/sdl_writer.h"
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

// The top-level surfaces POV-Ray renders as isosurfaces (its root finder, not an exact
// object: reference/povray/sdl_writer.h), as "surfaces[1], surfaces[3]"; empty when none.
inline std::string povray_isosurfaces(const scene::Scene& s) {
    std::string paths;
    for (const auto& n : s.surfaces)
        if (reference::povray::needs_function(n)) paths += (paths.empty() ? "" : ", ") + n.path;
    return paths;
}

// How `reference` renders s: "exact" (Embree; POV-Ray's own objects), "isosurface" (POV-Ray
// when any surface has no exact form), "meshes" (Blender).
inline std::string method(const scene::Scene& s, const std::string& reference) {
    if (reference == "blender") return "meshes";
    if (reference == "povray" && !povray_isosurfaces(s).empty()) return "isosurface";
    return "exact";
}

// "Embree (exact)", "POV-Ray (isosurface)", "Blender (meshes)".
inline std::string caption(const scene::Scene& s, const std::string& reference) {
    const std::string name = reference == "embree"    ? "Embree"
                             : reference == "povray"  ? "POV-Ray"
                             : reference == "blender" ? "Blender"
                                                      : reference;
    return name + " (" + method(s, reference) + ")";
}

// Why `reference` cannot render s, in its own words and naming the node ("surfaces[1]:
// smooth_union with k > 0 has no analytic form"); nothing when it can.
inline std::optional<std::string> refusal(const scene::Scene& s, const std::string& reference) {
    try {
        if (reference == "embree") {
            const reference::EmbreeTracer tracer(s);
        } else if (reference == "povray") {
            reference::povray::SdlOptions opt;
            opt.trace_file.clear(); // the scene alone
            (void)reference::povray::to_sdl(s, opt);
        } else if (reference == "blender") {
            reference::blender::ExportOptions opt;
            opt.tessellation = {8, 4, 8, 1e3, 1};
            (void)reference::blender::export_scene(s, opt);
        }
    } catch (const reference::UnsupportedScene& e) {
        return e.what();
    } catch (const reference::povray::Unsupported& e) {
        return e.what();
    } catch (const reference::blender::Unsupported& e) {
        return e.what();
    }
    return std::nullopt;
}

} // namespace validate
