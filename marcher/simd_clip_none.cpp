// simd_clip.h where Highway is not installed (the minimal build, as simd_eval_none.cpp): the
// scalar ray_interval per ray, which is what the SIMD version must equal anyway.
#include "marcher/simd_clip.h"

namespace marcher {

void simd_ray_intervals(const RayRegions& regions, float eps, const RayLanes& rays, int n,
                        float* lo, float* hi, const BvhNode* nodes, const BvhItem* items) {
    for (int i = 0; i < n; ++i) {
        const Ray ray{{rays.ox[i], rays.oy[i], rays.oz[i]}, {rays.dx[i], rays.dy[i], rays.dz[i]}};
        const Interval t = ray_interval(regions, eps, ray, nodes, items);
        lo[i] = t.lo, hi[i] = t.hi;
    }
}

} // namespace marcher
