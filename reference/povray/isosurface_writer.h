// Top-level surfaces as POV-Ray isosurfaces, `#declare ML_Surface<i> = isosurface {..}`, for
// sdl_writer.h: every surface in its Isosurface mode, else those with no exact form
// (needs_function), so that POV-Ray's own root finder checks what Embree cannot.
//
// The function is the scene's SDF, written in SDL from scenes/scene_desc.h's closed forms
// (nothing comes from marcher/, which it judges; the formulas are the marcher's exact SDFs, so
// that smooth blends of them agree with it value for value):
//
//   - one declared function per node, `ML_F<surface>_<k> = function(x, y, z)`, in the node's
//     own frame, children before parents; a parent calls a child as s F(R^T (p - t) / s),
//     the coordinates written as affine forms of x, y, z (world = T R S local, R from
//     reference/common/similarity.h);
//   - leaves through shared helpers (`ML_Box`, `ML_Extrude`, `ML_Tri`, `ML_Pyr`, ...) declared
//     once: exact box, capped and infinite cylinder, plane, prism and pyramid (Inigo Quilez's
//     folds, as the marcher's), sphere, and the perturbed sphere d = |p| - r + A sin(phase +
//     f x) sin(phase + f y) sin(phase + f z) as the value the marcher gives it (scenes/
//     README.md): d / L with L = 1 + |A f| near the shell, |p| - (r + |A|) beyond 2|A| of
//     it, clamped in between (marcher/sdf_procedural.h's displaced_bound); the zero set is
//     d's, and inside a smooth blend the values are the marcher's;
//   - a function surface (scenes/scene_desc.h FunctionSurface) as the value the marcher gives
//     it (marcher/eval.h, Op::Function), with R its bound radius and L its Lipschitz bound:
//     the expression declared once as `ML_E<surface>_<k> = function(x, y, z)` (expression_
//     writer.h; k is the leaf's ML_F index), and `ML_B<surface>_<k>(x, y, z, len)`, len = |p|,
//     far = len - R: far where far > 0.1 R, max(far, f(q) / L (1 - far / 0.1 R)) with q =
//     R p / len the ball's nearest point where 0 < far <= 0.1 R (continuous across the shell),
//     f(p) / L inside the ball. "lipschitz": "auto" is
//     refused: the caller resolves it to the certified bound before export (render/backend.cpp,
//     with the marcher's certifier), since this writer needs the number;
//   - n-ary nodes as left folds, as the marcher's program evaluates them: min / max(a, -b, ..)
//     for hard CSG, ML_SMin(a, b, k) = min(a, b) - max(k - |a - b|, 0)^2 / (4k) for smooth
//     union, ML_SMax(a, b, k) = -smin(-a, -b) for smooth intersection, and ML_SMax(a, -b, k)
//     for smooth difference (marcher/csg.h's polynomial smooth min).
//
// `threshold 0`. `max_gradient 1`, a true bound: every leaf function is 1-Lipschitz (exact
// SDFs; the perturbed sphere's d / L, since |grad of the sine product| <= f), and min, max,
// the smooth min (its gradient a convex combination of its operands') and similarities keep
// that. (Raw d would need 1 + |A f|; 1 + sqrt(3) |A f| is looser still.) A function surface's
// value is 1-Lipschitz inside its ball when L bounds |grad f| there; in the shell, where f(q) / L
// fades out, it may be steeper, but everywhere its magnitude is at most the distance to the
// surface, which is all POV-Ray's test (no root in [t1, t2] where |f(t1)| + |f(t2)| >
// max_gradient (t2 - t1)) relies on.
//
// POV-Ray halves the ray interval until it is shorter than `accuracy`, 1e-7 of the scene's
// extent (the diagonal of the bounded surfaces' box), which keeps depths to about 1e-7 of it.
// `contained_by` is a box of {f <= 0}, derived from the tree (leaves exact, a function surface the
// cube around its ball, a smooth union grows its operands by k/4 since smin >= min - k/4, a smooth
// intersection or difference stays inside the hard one), grown by 1e-3 of the extent. Unbounded
// solids (planes, infinite cylinders) are clipped by a cube around the camera of half side
// max(1000, 10 x the farthest bounded corner): every hit within 1000 of the camera (ten times the
// precise preset's t_max) is kept. An isosurface has one texture, so a subtree whose leaves carry
// two materials is refused, naming the leaf.
#pragma once

#include "scenes/scene_desc.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <optional>
#include <ostream>

namespace reference::povray {

// True where the subtree holds a smooth blend with k > 0, a perturbed sphere or a function
// surface: no exact form.
bool needs_function(const scene::Node& n);

// Writes a scene's isosurfaces into one stream; the helper functions, and the accuracy and
// clip box that all of them share, come before and with the first.
class IsosurfaceWriter {
public:
    IsosurfaceWriter(const scene::Scene& s, std::ostream& out) : s_(s), out_(out) {}

    // Writes s.surfaces[i]. Throws Unsupported, naming the node, for a leaf with no function
    // (Perlin sphere, Mandelbulb), a function surface whose sdf calls noise (naming its column)
    // or whose lipschitz is "auto", two materials in one surface, or a material with no texture.
    void surface(size_t i);

private:
    struct Limits {
        double accuracy, margin;
        glm::dvec3 far_lo, far_hi; // clips unbounded solids
    };
    static Limits limits_of(const scene::Scene& s);

    const scene::Scene& s_;
    std::ostream& out_;
    std::optional<Limits> limits_;
};

} // namespace reference::povray
