// Scene description -> Program: flattens the node tree into postfix code, composes the
// transforms into each leaf, and converts materials, lights, background and camera.
#pragma once

#include "marcher/program.h"
#include "scenes/scene_desc.h"

#include <memory>
#include <stdexcept>

namespace marcher {

// A valid scene that exceeds the Program's capacities; the message names the node.
class CompileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct CompileOptions {
    // Guard costly operands of hard unions with bounding spheres (Op::Bound, bounds.h). The
    // distances are unchanged; only work is saved.
    bool bounds = true;
    // Build the ray-clipping regions (Program::regions, ray_clip.h); without them rays are
    // marched from t = 0.
    bool clip = true;
};

// The scene's image settings (size, spp, seed) are taken as they stand in `scene`: callers
// apply command-line overrides to the description first.
std::unique_ptr<Program> compile(const scene::Scene& scene, const CompileOptions& options = {});

} // namespace marcher
