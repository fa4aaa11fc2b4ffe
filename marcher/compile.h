// Scene description -> Program: flattens the node tree into postfix code, composes the
// transforms into each leaf, and converts materials, lights, background and camera.
#pragma once

#include "marcher/compiled_program.h"
#include "scenes/scene_desc.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace marcher {

// A valid scene the marcher cannot compile; the message names the node (or the file).
class CompileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// What compile() decided that the scene did not state: the Lipschitz bound of each function
// surface (declared, or certified for "auto" by marcher/expr_lipschitz.h), in program order.
// The Program holds each as 1 / L in its leaf; this keeps the node and the certificate.
struct FunctionReport {
    std::string path;        // the node's JSON path
    float lipschitz = 0.0f;  // the L its value is divided by
    bool certified = false;  // "auto"
    std::string certificate; // certified: describe()'s line (bound, sampled maximum, boxes)
};
struct CompileReport {
    std::vector<FunctionReport> functions;
};

// The Lipschitz bound of every function surface, in program order, as compile() divides by
// it: the declared one, or "auto"'s certified one (rounded up to a float). Throws CompileError
// where "auto" cannot be certified. For the exporters, which need the same L (render/).
std::vector<FunctionReport> function_lipschitz(const scene::Scene& scene);

// The scene's image settings (size, spp, seed) are not compiled in: each render is given its
// own (frame.h), the scene file's or others. A function surface with "lipschitz": "auto"
// whose bound cannot be certified is a CompileError naming the node and the reason; so is a
// CSG tree nested past the evaluation stack (kMaxStack), an expression past its code limit,
// and a program that does not fit in memory (its arrays grow with the scene: nothing else
// limits its size). The CUDA backend checks the device's memory before it copies them.
std::unique_ptr<CompiledProgram> compile(const scene::Scene& scene,
                                         const CompileOptions& options = {},
                                         CompileReport* report = nullptr);

} // namespace marcher
