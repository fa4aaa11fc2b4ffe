// simd_eval.h where Highway is not installed (the minimal build of GPU machines,
// CMakeLists.txt's MARCHLAB_MINIMAL): no program is covered, so trace_batch keeps eval_batch.h's
// interpreter, and the provenance says why.
#include "marcher/simd_eval.h"
#include "marcher/simd_gradient.h"

namespace marcher {

bool simd_covers(const Program&, std::string* why) {
    if (why) *why = "built without Highway";
    return false;
}

void simd_evaluate_batch(const Program& prog, const PointBatch& pts, int n, float* d, int* leaf) {
    evaluate_batch(prog, pts, n, d, leaf);
}

const char* simd_target_name() {
    return "none (built without Highway)";
}

std::vector<std::string> simd_available_targets() {
    return {};
}

bool simd_force_target(const std::string& name) {
    return name.empty();
}

bool simd_enabled() {
    return false;
}

void set_simd_enabled(bool) {}

std::string simd_description(const Program&) {
    return "eval_batch (built without Highway)";
}

bool simd_leaf_gradient(const Program&, const Instr&, int, const PointBatch&, int, float*, float*,
                        float*, float*, int*) {
    return false; // eval_batch_gradient.h's lane loop
}

} // namespace marcher
