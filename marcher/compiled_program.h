// A Program that owns its arrays, on the host: what compile() returns. The Program it is (its
// base) is the view every evaluator reads; this keeps the arrays that view points into, and
// re-points it whenever they move, so a CompiledProgram copies (deeply: tests alter copies)
// and a Program taken from it stays valid while it lives. Host only; the CUDA backend copies
// the arrays to the device and gives the kernel a Program pointing there. Own one through
// unique_ptr<CompiledProgram>, never unique_ptr<Program>: Program has no virtual destructor
// (it is copied to the device byte for byte), so deleting through it leaks the arrays (the
// sanitizer build reports it).
#pragma once

#include "marcher/program.h"

#include <cstddef>
#include <vector>

namespace marcher {

class CompiledProgram : public Program {
public:
    CompiledProgram() = default;
    CompiledProgram(const CompiledProgram& o) : Program(o), arrays_(o.arrays_) { bind(); }
    CompiledProgram& operator=(const CompiledProgram& o) {
        static_cast<Program&>(*this) = o;
        arrays_ = o.arrays_;
        bind();
        return *this;
    }

    // The arrays, to be filled by the compiler; call bind() after changing their sizes.
    struct Arrays {
        std::vector<Instr> code;
        std::vector<Material> materials;
        std::vector<Light> lights;
        std::vector<ExprInstr> expr;
        std::vector<BvhNode> bvh_nodes;
        std::vector<BvhItem> bvh_items;
    };
    Arrays& arrays() { return arrays_; }
    const Arrays& arrays() const { return arrays_; }

    // Points the Program's pointers and counts at the arrays.
    void bind() {
        code = arrays_.code.data(), count = int(arrays_.code.size());
        materials = arrays_.materials.data(), material_count = int(arrays_.materials.size());
        lights = arrays_.lights.data(), light_count = int(arrays_.lights.size());
        expr = arrays_.expr.data(), expr_count = int(arrays_.expr.size());
        bvh_nodes = arrays_.bvh_nodes.data(), bvh_node_count = int(arrays_.bvh_nodes.size());
        bvh_items = arrays_.bvh_items.data(), bvh_item_count = int(arrays_.bvh_items.size());
    }

    // The bytes the arrays take (what the device must hold besides the header).
    std::size_t array_bytes() const {
        return arrays_.code.size() * sizeof(Instr) + arrays_.materials.size() * sizeof(Material) +
               arrays_.lights.size() * sizeof(Light) + arrays_.expr.size() * sizeof(ExprInstr) +
               arrays_.bvh_nodes.size() * sizeof(BvhNode) +
               arrays_.bvh_items.size() * sizeof(BvhItem);
    }

private:
    Arrays arrays_;
};

} // namespace marcher
