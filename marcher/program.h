// The compiled scene: flat plain data that the CPU renderer and the CUDA kernels evaluate
// with the same code. No virtual calls, no std:: containers: a Program is a small header of
// counts and pointers to its arrays (instructions, materials, lights, expression code, the
// unions' hierarchies), which live where the renderer reads them: on the host in a
// CompiledProgram (compiled_program.h, which compile() returns), on the device in global
// memory, the header itself in constant memory (cuda/render_cuda.cu). Nothing is sized in
// advance: a scene's arrays are as long as the scene needs, limited only by memory (compile.h
// says how that is checked).
//
// The SDF is a postfix program. Leaves push (distance, leaf index); combinators pop two and
// push one. An n-ary CSG node of the scene file is emitted as a left fold of binary ops
// (difference: a - b - c = a - (b u c)), and the top-level surfaces as a union. Each leaf
// carries the composition of all transforms above it (similarities compose exactly), so
// evaluation needs no transform stack.
#pragma once

#include "marcher/bvh.h"
#include "marcher/camera.h"
#include "marcher/compile_options.h"
#include "marcher/expr_code.h"
#include "marcher/hd.h"
#include "marcher/material.h"
#include "marcher/noise.h"
#include "marcher/ray_clip.h"
#include "marcher/similarity.h"

#include <cstdint>

namespace marcher {

enum class Op : unsigned char {
    // leaves; param holds the primitive's parameters
    Sphere,           // radius
    Box,              // half extents xyz
    TriPrism,         // height, length
    CappedCylinder,   // radius, height
    Pyramid,          // base, height
    InfiniteCylinder, // radius
    Plane,            // normal xyz, offset
    PerturbedSphere,  // radius, amplitude, frequency, phase
    PerlinSphere,     // radius, amplitude, frequency, octaves
    Mandelbulb,       // power, iterations, bailout
    Function,         // ball radius, then its ExprCode's begin, count, stack_depth (function_code)
    // binary combinators; param.x holds k for the smooth ones
    Union,
    Intersection,
    Difference,
    SmoothUnion,
    SmoothIntersection,
    SmoothDifference,
    // guards the subtree of the next `skip` instructions with a bounding sphere (param: centre
    // xyz, radius) that contains every point where the subtree's distance is <= delta, for
    // any delta >= 0, within delta of the sphere. The subtree is an operand of a hard union
    // after its first: where the point is farther from the sphere than the union's value so
    // far, the subtree cannot lower it, so it is skipped (its value taken as kFarAway).
    Bound,
    // the hard union of its operands, whose code (one block each) follows it for `skip`
    // instructions, through a bounding-volume hierarchy (bvh.h; param: bvh_ref)
    BvhUnion,
};

MARCH_HD constexpr bool is_leaf(Op op) {
    return op < Op::Union;
}
MARCH_HD constexpr bool is_combinator(Op op) {
    return op >= Op::Union && op < Op::Bound;
}

struct Instr {
    Op op = Op::Union;
    bool translate_only = false; // leaves: xf is a pure translation (local = p - origin)
    // leaves: under the carved operand of a difference, where segment tracing needs a bound on
    // d's slope from above too (eval_segment.h); set by compile()
    bool carved = false;
    std::int32_t material = -1; // leaves: index into Program::materials
    std::int32_t surface = -1;  // leaves: index of the top-level surface it belongs to
    std::int32_t skip = 0;      // Bound: length of the guarded subtree
    glm::vec4 param{0.0f};
    Similarity xf; // leaves: world to local
    // leaves: 1 / L of the local function (displaced spheres; function surfaces, L declared or
    // certified by compile()), or the step factor of an estimate that is not a proven bound
    // (the Mandelbulb)
    float inv_lipschitz = 1.0f;
};

// A Function leaf's code in Program::expr. Held in param as floats so that Instr keeps its
// size for the leaves that are not functions: exact while the pool holds at most 2^24
// instructions, which compile() checks (kMaxExprPool).
MARCH_HD inline ExprCode function_code(const Instr& in) {
    return {std::int32_t(in.param.y), std::int32_t(in.param.z), std::int32_t(in.param.w)};
}

// A BvhUnion's hierarchy in Program::bvh_nodes and bvh_items, held in param as floats (exact:
// compile() keeps both arrays below 2^24).
MARCH_HD inline BvhRef bvh_ref(const Instr& in) {
    return {int(in.param.x), int(in.param.y), int(in.param.z)};
}

// The one fixed capacity: the evaluation stack, a local array of every evaluator (a GPU
// thread's registers and local memory). A union of any number of surfaces needs 2 entries
// (left folds); only nesting through right operands deepens it. compile() refuses deeper.
inline constexpr int kMaxStack = 32;
// The expression pool's size, so that function_code's floats stay exact.
inline constexpr int kMaxExprPool = 1 << 24;

struct Program {
    // What compile() built into this, which may be less than it was asked for: bvh is false
    // where no union had enough operands for a hierarchy; clip is false where even the
    // regions' fallback overflowed or no surface is bounded (no region, so every ray is
    // marched from t = 0).
    CompileOptions options;

    int count = 0;         // instructions
    int stack_depth = 0;   // the largest evaluation stack the code needs (<= kMaxStack)
    Instr* code = nullptr; // count of them
    // False where a leaf is a distance estimate rather than a bound (the Mandelbulb). The
    // overlap test of over-relaxation (march.h) is only sound for bounds, so such a program is
    // marched with omega 1 whatever the parameters ask; and its hits are not refined
    // (refine.h): an estimate is flat near its zero, so the zero along the ray moves with
    // wherever the march happened to stop.
    bool all_bounds = true;
    RayRegions regions; // where rays can meet a surface; empty without bounds (ray_clip.h)

    int material_count = 0;
    Material* materials = nullptr;
    int light_count = 0;
    Light* lights = nullptr;
    glm::vec3 ambient{1.0f};
    Background background;
    PerlinTable noise; // for Perlin-displaced surfaces, noise() in functions, Perlin clouds
    // The CUDA backend's copy of `noise` in global memory (noise_table says why); null on the
    // CPU, which reads `noise` itself.
    const PerlinTable* device_noise = nullptr;

    // The code of every Function leaf, one pool (expr_code.h says why).
    int expr_count = 0;
    ExprInstr* expr = nullptr;

    // The hierarchies of every BvhUnion, one pool each for nodes and items.
    int bvh_node_count = 0;
    BvhNode* bvh_nodes = nullptr;
    int bvh_item_count = 0;
    BvhItem* bvh_items = nullptr;

    CameraPose camera; // the image size, spp and seed are the render's (frame.h)
};

// The Perlin table an evaluation reads: the Program's own on the CPU, and on the GPU the
// backend's copy in global memory. The header, `noise` included, lives in constant memory
// there (cuda/render_cuda.cu), which serves one address per warp at a time: a lattice hash is
// a different address in every thread, so a warp's 32 reads of it would be 32 serialised
// transactions, where global memory serves them through the L1 cache together.
MARCH_HD inline const PerlinTable& noise_table(const Program& p) {
#ifdef __CUDA_ARCH__
    return *p.device_noise;
#else
    return p.noise;
#endif
}

} // namespace marcher
