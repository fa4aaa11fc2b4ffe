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

// The scene's image settings (size, spp, seed) are not compiled in: each render is given its
// own (frame.h), the scene file's or others.
std::unique_ptr<Program> compile(const scene::Scene& scene, const CompileOptions& options = {});

} // namespace marcher
