// The exact reference: finds where a ray meets every solid of a scene with Embree 3 (triangle
// meshes for polyhedra, user geometry with closed-form roots for quadrics and the plane), then
// evaluates the scene's CSG tree as Boolean operations on the ray's intervals.
//
// Embree serves as the broad phase and triangle hit finder; every hit distance is then
// recomputed in double from the exact geometry. Scenes without an analytic form (smooth blends
// with k > 0) are refused, naming the node.
#pragma once

#include "reference/common/view.h"
#include "reference/embree/interval.h"
#include "reference/embree/solid.h"
#include "scenes/scene_desc.h"

#include <memory>
#include <stdexcept>
#include <vector>

namespace reference {

class UnsupportedScene : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct RefHit {
    bool hit = false;
    double t = 0.0;         // distance along the unit ray
    glm::dvec3 normal{0.0}; // outward unit normal of the solid hit
    int leaf = -1;          // index into EmbreeTracer::solids()
};

class EmbreeTracer {
public:
    explicit EmbreeTracer(const scene::Scene& scene);
    ~EmbreeTracer();
    EmbreeTracer(const EmbreeTracer&) = delete;
    EmbreeTracer& operator=(const EmbreeTracer&) = delete;

    // The first crossing at t >= 0. Scenes without CSG take Embree's closest hit directly;
    // others evaluate the CSG tree on every crossing's intervals.
    RefHit trace(const RayD& ray) const;
    // The intervals of the whole scene along the ray's t >= 0 part (an interval the origin is
    // inside starts at -inf), for tests and diagnostics.
    IntervalList intervals(const RayD& ray) const;

    const std::vector<Solid>& solids() const { return solids_; }

private:
    struct Node {
        int leaf = -1; // >= 0: a solid
        BoolOp op = BoolOp::Union;
        std::vector<int> children;
    };
    int add(const scene::Node& n, const SimilarityD& parent, int material, int surface);
    IntervalList evaluate(int node, const std::vector<std::optional<Interval>>& leaves) const;
    RefHit first_hit(const RayD& ray) const;    // Embree's closest hit (no CSG)
    RefHit crossing_hit(const RayD& ray) const; // the first interval of the CSG tree

    std::vector<scene::Material> materials_; // a copy: the tracer may outlive the scene
    std::vector<Solid> solids_;
    std::vector<Node> nodes_;
    std::vector<int> roots_;
    bool csg_free_ = false; // every top-level surface is a leaf
    struct Embree;
    std::unique_ptr<Embree> embree_;
};

} // namespace reference
