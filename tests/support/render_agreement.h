// When two renders of one scene agree "up to float rounding" (the CUDA issue: GPU against CPU,
// the same sample positions): a pure function of their planes, so the rule itself is tested on
// the CPU (tests/support/render_agreement_test.cpp) though the GPU test that applies it runs
// only where a GPU is.
//
// The rule. Both renderers run the same float code with the same IEEE operations in the same
// order (neither fuses multiply-adds: CMakeLists.txt), but the GPU's sin, pow and friends
// differ from glibc's in the last bits. Distances then differ by an ulp or so. Revisited for
// issue 15 (hits refined, AD normals): the march's own hit could land anywhere within
// eps / cos theta of the surface, so an ulp that changed one step moved it by up to ~5e-6 of
// the depth; refinement puts both renderers' hits at the SDF's float zero, a few ulps apart
// whatever path the march took, hence 2e-6 of the depth (the Mandelbulb, whose hits are not
// refined, is not among the scenes compared). Normals are now exact gradients with no 1/h to
// magnify an ulp, but the specular term and the clouds' textures still turn ulps of position
// into colour, hence 1e-3 per colour channel, as before. (Measured on the CPU before issue 15:
// toggling FMA contraction alone moved interior colours by up to 4.9e-3 on clouds.json and
// depths by up to 5.6e-6 of the depth. Not yet measured on a GPU: no GPU has been lent.)
//
// A sample ray that grazes a silhouette may hit on one renderer and miss (or hit another
// surface) on the other: a whole-sample jump in colour. So pixels on an edge of either
// renderer's id map (a surface boundary, or hit against miss) may exceed the tolerances, up to
// 0.1 % of the image; every other pixel must meet them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace test {

struct RenderPlanes {
    int width = 0, height = 0;
    std::vector<float> rgb, z, normal, mask, steps, id;
    RenderPlanes(int w, int h)
        : width(w), height(h), rgb(3 * size_t(w) * h), z(size_t(w) * h), normal(3 * size_t(w) * h),
          mask(size_t(w) * h), steps(size_t(w) * h), id(size_t(w) * h) {}
};

struct AgreementRule {
    double colour = 1e-3;      // per channel
    double depth = 2e-6;       // relative, where both hit
    double edge_budget = 1e-3; // share of the image that may exceed them, on edges only
};

struct Agreement {
    size_t pixels = 0, edges = 0, edge_outliers = 0, interior_outliers = 0, mask_differs = 0;
    double max_interior_colour = 0.0, max_interior_depth = 0.0, max_colour = 0.0;
    int worst_x = -1, worst_y = -1; // the interior pixel of max_interior_colour
    bool ok = false;

    std::string summary() const {
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "interior: max colour difference %.2e (at %d,%d), max relative Z %.2e, %zu "
                      "over tolerance; edges: %zu pixels, %zu over tolerance; mask differs on "
                      "%zu; overall max colour difference %.2e; of %zu pixels",
                      max_interior_colour, worst_x, worst_y, max_interior_depth, interior_outliers,
                      edges, edge_outliers, mask_differs, max_colour, pixels);
        return buf;
    }
};

inline Agreement compare_renders(const RenderPlanes& a, const RenderPlanes& b,
                                 const AgreementRule& rule = {}) {
    Agreement r;
    const int w = a.width, h = a.height;
    r.pixels = size_t(w) * h;
    // An edge pixel: its 3x3 neighbourhood holds more than one id in either render, or the two
    // renders' ids differ there.
    auto edge = [&](int x, int y) {
        const float ia = a.id[size_t(y) * w + x], ib = b.id[size_t(y) * w + x];
        if (ia != ib) return true;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                const size_t n = size_t(ny) * w + nx;
                if (a.id[n] != ia || b.id[n] != ib) return true;
            }
        return false;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            double colour = 0.0;
            for (int c = 0; c < 3; ++c)
                colour = std::max(colour, double(std::abs(a.rgb[3 * i + c] - b.rgb[3 * i + c])));
            const bool both_hit = a.mask[i] > 0.5f && b.mask[i] > 0.5f;
            const double depth =
                both_hit ? std::abs(double(a.z[i]) - double(b.z[i])) / double(a.z[i]) : 0.0;
            if ((a.mask[i] > 0.5f) != (b.mask[i] > 0.5f)) ++r.mask_differs;
            r.max_colour = std::max(r.max_colour, colour);
            const bool over = colour > rule.colour || depth > rule.depth;
            if (edge(x, y)) {
                ++r.edges;
                r.edge_outliers += over ? 1 : 0;
                continue;
            }
            r.interior_outliers += over ? 1 : 0;
            if (colour > r.max_interior_colour)
                r.max_interior_colour = colour, r.worst_x = x, r.worst_y = y;
            r.max_interior_depth = std::max(r.max_interior_depth, depth);
        }
    const double budget = rule.edge_budget * double(r.pixels);
    r.ok = r.interior_outliers == 0 && double(r.edge_outliers) <= budget &&
           double(r.mask_differs) <= budget;
    return r;
}

} // namespace test
