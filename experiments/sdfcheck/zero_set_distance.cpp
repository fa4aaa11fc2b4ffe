#include "experiments/sdfcheck/zero_set_distance.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace sdfcheck {

using glm::dvec3;
using glm::vec3;

ZeroSetDistance::ZeroSetDistance(std::function<float(vec3)> f, dvec3 lo, dvec3 hi, double h)
    : f_(std::move(f)), h_(h), cell_(4.0 * h), lo_(lo - 2.0 * h) {
    const dvec3 top = hi + 2.0 * h;
    const glm::ivec3 n = glm::ivec3(glm::ceil((top - lo_) / h)) + 1;
    const auto at = [&](int i, int j, int k) { return lo_ + h * dvec3(i, j, k); };
    std::vector<float> val(size_t(n.x) * size_t(n.y) * size_t(n.z));
    const auto idx = [&](int i, int j, int k) {
        return (size_t(i) * size_t(n.y) + size_t(j)) * size_t(n.z) + size_t(k);
    };
    tbb::parallel_for(0, n.x, [&](int i) {
        for (int j = 0; j < n.y; ++j)
            for (int k = 0; k < n.z; ++k) val[idx(i, j, k)] = f_(vec3(at(i, j, k)));
    });
    // Every grid edge with a sign change: bisect to the zero (points are float, as in f).
    std::vector<std::vector<dvec3>> slabs(size_t(n.x));
    tbb::parallel_for(0, n.x, [&](int i) {
        auto& out = slabs[size_t(i)];
        for (int j = 0; j < n.y; ++j)
            for (int k = 0; k < n.z; ++k) {
                const float v0 = val[idx(i, j, k)];
                const glm::ivec3 nb[3] = {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}};
                for (const auto& q : nb) {
                    if (q.x >= n.x || q.y >= n.y || q.z >= n.z) continue;
                    const float v1 = val[idx(q.x, q.y, q.z)];
                    if ((v0 < 0.0f) == (v1 < 0.0f)) continue;
                    dvec3 a = at(i, j, k), b = at(q.x, q.y, q.z);
                    const bool a_neg = v0 < 0.0f;
                    for (int it = 0; it < 40; ++it) {
                        const dvec3 m = 0.5 * (a + b);
                        ((f_(vec3(m)) < 0.0f) == a_neg ? a : b) = m;
                    }
                    out.push_back(0.5 * (a + b));
                }
            }
    });
    std::vector<dvec3> all;
    for (auto& s : slabs) all.insert(all.end(), s.begin(), s.end());
    // Bucket by cell (counting sort): a uniform grid for nearest-seed lookups.
    dims_ = glm::ivec3(glm::ceil((top - lo_) / cell_)) + 1;
    const size_t cells = size_t(dims_.x) * size_t(dims_.y) * size_t(dims_.z);
    auto cell_of = [&](dvec3 x) {
        const glm::ivec3 c =
            glm::clamp(glm::ivec3(glm::floor((x - lo_) / cell_)), glm::ivec3(0), dims_ - 1);
        return (size_t(c.x) * size_t(dims_.y) + size_t(c.y)) * size_t(dims_.z) + size_t(c.z);
    };
    starts_.assign(cells + 1, 0);
    for (const auto& x : all) ++starts_[cell_of(x) + 1];
    for (size_t i = 0; i < cells; ++i) starts_[i + 1] += starts_[i];
    seeds_.resize(all.size());
    std::vector<std::uint32_t> fill(starts_.begin(), starts_.end() - 1);
    for (const auto& x : all) seeds_[fill[cell_of(x)]++] = x;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Golden-section minimisation of g on [a, b]; exact for any unimodal g, kinks included.
template <class G>
double golden_min(G&& g, double a, double b, double tol, double& arg) {
    constexpr double kR = 0.6180339887498949;
    double x1 = b - kR * (b - a), x2 = a + kR * (b - a);
    double f1 = g(x1), f2 = g(x2);
    while (b - a > tol) {
        if (f1 <= f2) {
            b = x2, x2 = x1, f2 = f1;
            x1 = b - kR * (b - a), f1 = g(x1);
        } else {
            a = x1, x1 = x2, f1 = f2;
            x2 = a + kR * (b - a), f2 = g(x2);
        }
    }
    arg = f1 <= f2 ? x1 : x2;
    return std::min(f1, f2);
}

// A scan of 9 points and a hint, then golden sections within one scan spacing of the best:
// robust to plateaus (rays that miss) and jumps (occlusion boundaries), where plain golden
// sections would pick a side at random; the hint (the previous minimum) keeps track of a thin
// basin that the scan may step over.
template <class G>
double scan_golden_min(G&& g, double a, double b, double tol, double hint, double& arg) {
    constexpr int n = 9;
    double best = g(std::clamp(hint, a, b));
    arg = std::clamp(hint, a, b);
    for (int i = 0; i < n; ++i) {
        const double x = a + (b - a) * i / (n - 1), v = g(x);
        if (v < best) best = v, arg = x;
    }
    const double spacing = (b - a) / (n - 1);
    const double lo = std::max(arg - spacing, a), hi = std::min(arg + spacing, b);
    double garg;
    if (const double gv = golden_min(g, lo, hi, tol, garg); gv < best) best = gv, arg = garg;
    return best;
}

void tangent_basis(dvec3 w, dvec3& e1, dvec3& e2) {
    const dvec3 a = std::abs(w.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    e1 = glm::normalize(glm::cross(w, a)), e2 = glm::cross(w, e1);
}

// The zero set seen from p along rays: every distance returned is that of a point across it.
struct Probe {
    const std::function<float(vec3)>& f;
    dvec3 p;
    double sp; // sign of f(p)

    double g(double t, dvec3 u) const { return sp * double(f(vec3(p + t * u))); }
    bool across(double t, dvec3 u) const { return g(t, u) <= 0.0; }

    // A zero on the ray along v in (0, cap], the first one beyond min(guess, cap) if the ray is
    // not across there: the scan steps away from it geometrically (dense near the guess, where
    // near a crease a ray may cross only a thin sliver of the solid). Bracketed, then Illinois
    // (regula falsi with halving), returning the across end; cap when none is found.
    double hit(dvec3 v, double cap, double guess) const {
        const double t0 = std::min(guess, cap);
        double lo = 0.0, hi = t0;
        if (across(t0, v)) {
            for (double s = 1e-7 * t0; s < t0; s *= 2.0) {
                if (!across(t0 - s, v)) {
                    lo = t0 - s;
                    break;
                }
                hi = t0 - s;
            }
        } else {
            lo = t0;
            for (double s = 1e-7 * t0;; s *= 2.0) {
                const double t = std::min(t0 + s, cap);
                if (across(t, v)) {
                    hi = t;
                    break;
                }
                lo = t;
                if (t >= cap) return cap;
            }
        }
        double glo = g(lo, v), ghi = g(hi, v);
        int side = 0;
        for (int it = 0; it < 80 && hi - lo > 1e-13 * (1.0 + hi) && ghi < 0.0; ++it) {
            double t = hi - ghi * (hi - lo) / (ghi - glo);
            if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
            const double gt = g(t, v);
            if (gt <= 0.0) {
                hi = t, ghi = gt;
                if (side == -1) glo *= 0.5;
                side = -1;
            } else {
                lo = t, glo = gt;
                if (side == 1) ghi *= 0.5;
                side = 1;
            }
        }
        return hi;
    }

    // Compass search over ray directions from a seed: fast on smooth parts of the zero set.
    // Returns the distance and the direction u.
    double compass(dvec3 x0, double h, dvec3& u) const {
        double best = glm::length(x0 - p);
        if (best == 0.0) return 0.0;
        u = (x0 - p) / best;
        // A seed on a feature thinner than float rounding (fractal dust) may not be found
        // again along the ray: its own distance is kept, that of a sign change of f.
        for (double step = 1e-9; !across(best, u); step *= 2.0) {
            if (step > 4.0 * h) return glm::length(x0 - p);
            best += step;
        }
        double theta = std::clamp(2.0 * h / best, 1e-4, 0.5), rot = 0.0;
        constexpr int kDirs = 8;
        for (int iter = 0; iter < 400 && theta > 1e-6; ++iter) {
            dvec3 e1, e2;
            tangent_basis(u, e1, e2);
            double bt = best;
            dvec3 bu = u;
            for (int k = 0; k < kDirs; ++k) {
                const double phi = rot + 2.0 * M_PI * k / kDirs;
                const dvec3 u2 =
                    glm::normalize(u + theta * (std::cos(phi) * e1 + std::sin(phi) * e2));
                const double t2 = hit(u2, best, best);
                if (t2 < bt) bt = t2, bu = u2;
            }
            if (bt < best) {
                best = bt, u = bu;
                theta = std::min(theta * 1.25, 0.5);
            } else {
                theta *= 0.5;
            }
            rot += 2.399963229728653; // golden angle: a fresh set of directions each round
        }
        return best;
    }

    // Whether the compass result sits where the distance is not smooth. At a smooth minimum
    // every direction rises quadratically (by ~t theta^2 / 2 = 5e-7 t at theta = 1e-3); at a
    // crease or an occlusion boundary some rise linearly.
    bool kinked(double t, dvec3 u) const {
        dvec3 e1, e2;
        tangent_basis(u, e1, e2);
        for (int k = 0; k < 8; ++k) {
            const double phi = 2.0 * M_PI * k / 8;
            const dvec3 v = glm::normalize(u + 1e-3 * (std::cos(phi) * e1 + std::sin(phi) * e2));
            if (hit(v, t * 1.01, t) - t > 2e-5 * t) return true;
        }
        return false;
    }

    // At a crease of the zero set the distance has a V-shaped valley in direction space, where
    // polling stalls. Nested golden sections over a window of directions find the minimum of
    // any such valley whatever its orientation: the inner search the valley floor on each
    // line, the outer one the lowest point along the floor. Each pass resolves its window to
    // 1e-4 of its size; the next one is 10 of those steps wide around the new minimum (4 times
    // wider if the minimum sat at the window's edge), down to ~1e-8 rad.
    double polish(double best, dvec3 u) const {
        double w = 0.08;
        for (int pass = 0; pass < 10 && w > 1e-6; ++pass) {
            const double tol = 1e-4 * w;
            dvec3 e1, e2;
            tangent_basis(u, e1, e2);
            const double cap = best * (1.0 + 2.0 * w) + 1e-9, guess = best;
            double bt = best;
            dvec3 bu = u;
            auto value = [&](double a, double b) {
                const dvec3 v = glm::normalize(u + a * e1 + b * e2);
                const double t = hit(v, cap, guess);
                if (t < bt) bt = t, bu = v;
                return t;
            };
            double arg_a = 0.0, hint_b = 0.0;
            scan_golden_min(
                [&](double a) {
                    return scan_golden_min([&](double b) { return value(a, b); }, -w, w, tol,
                                           hint_b, hint_b);
                },
                -w, w, tol, 0.0, arg_a);
            const double shift = glm::length(bu - u);
            best = bt, u = bu;
            w = shift < 0.5 * w ? 10.0 * tol : std::min(4.0 * w, 0.08);
        }
        return best;
    }
};

} // namespace

double ZeroSetDistance::operator()(dvec3 p) const {
    const float fp = f_(vec3(p));
    if (fp == 0.0f) return 0.0;
    const Probe probe{f_, p, fp > 0.0f ? 1.0 : -1.0};
    // Nearest seeds: scan cube rings of cells around p's cell; after ring R every unscanned
    // seed is farther than R cells, so ring R + 1 is needed while R cells < best + margin.
    const glm::ivec3 pc = glm::ivec3(glm::floor((p - lo_) / cell_));
    const double margin = 2.0 * h_;
    const int max_ring =
        std::max({dims_.x, dims_.y, dims_.z}) + std::abs(pc.x) + std::abs(pc.y) + std::abs(pc.z);
    double best = kInf;
    std::vector<std::pair<double, std::uint32_t>> near;
    for (int R = 0; R <= max_ring && (R - 1) * cell_ < best + margin; ++R) {
        for (int dx = -R; dx <= R; ++dx)
            for (int dy = -R; dy <= R; ++dy)
                for (int dz = -R; dz <= R; ++dz) {
                    if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != R) continue;
                    const glm::ivec3 c = pc + glm::ivec3(dx, dy, dz);
                    if (glm::any(glm::lessThan(c, glm::ivec3(0))) ||
                        glm::any(glm::greaterThanEqual(c, dims_)))
                        continue;
                    const size_t ci =
                        (size_t(c.x) * size_t(dims_.y) + size_t(c.y)) * size_t(dims_.z) +
                        size_t(c.z);
                    for (std::uint32_t s = starts_[ci]; s < starts_[ci + 1]; ++s) {
                        const double d = glm::length(seeds_[s] - p);
                        if (d > best + margin) continue;
                        best = std::min(best, d);
                        near.push_back({d, s});
                    }
                }
    }
    if (near.empty()) throw std::runtime_error("ZeroSetDistance: no zero-set seed near the point");
    std::sort(near.begin(), near.end());
    // One compass search per basin of the distance: per seed within `margin` of the nearest
    // that is a discrete local minimum (no nearer seed within 1.2 h, the seeds' spacing on the
    // surface), however close the basins (a box corner poking a little out of a sphere).
    struct Basin {
        double t;
        dvec3 u;
    };
    std::vector<std::uint32_t> minima;
    for (size_t i = 0; i < near.size() && near[i].first <= best + margin; ++i) {
        bool is_min = true;
        for (size_t j = 0; j < i && is_min; ++j)
            is_min = glm::length(seeds_[near[j].second] - seeds_[near[i].second]) >= 1.2 * h_;
        if (is_min) minima.push_back(near[i].second);
        if (minima.size() == 12) break;
    }
    std::vector<Basin> basins;
    for (std::uint32_t s : minima) {
        Basin b;
        b.t = probe.compass(seeds_[s], h_, b.u);
        if (b.t < kInf) basins.push_back(b);
    }
    if (basins.empty()) throw std::runtime_error("ZeroSetDistance: no seed could be refined");
    auto by_t = [](const Basin& a, const Basin& b) { return a.t < b.t; };
    std::sort(basins.begin(), basins.end(), by_t);
    // A feature thinner than the seed spacing next to another surface (a box edge poking
    // 0.003 out of a sphere) may have no seed of its own. On the sphere of the best distance
    // about p it shows as a dip of f: scan a fan of directions there; from each local minimum
    // of the scan other than the best basin's own, descend f on that sphere; one that gets
    // across the zero set starts a new search, nearer than the best.
    {
        const Basin b0 = basins.front();
        dvec3 e1, e2;
        tangent_basis(b0.u, e1, e2);
        const double R = std::clamp(3.0 * h_ / b0.t, 0.02, 0.6);
        constexpr int n = 21;
        const double step = 2.0 * R / (n - 1);
        auto dir = [&](double a, double b) { return glm::normalize(b0.u + a * e1 + b * e2); };
        std::vector<double> gv(n * n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                gv[size_t(i * n + j)] = probe.g(b0.t, dir(-R + step * i, -R + step * j));
        std::vector<std::pair<double, glm::dvec2>> dips;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double v = gv[size_t(i * n + j)];
                bool is_min = !(i == n / 2 && j == n / 2);
                for (int di = -1; di <= 1 && is_min; ++di)
                    for (int dj = -1; dj <= 1 && is_min; ++dj) {
                        const int a = i + di, b = j + dj;
                        if ((di || dj) && a >= 0 && a < n && b >= 0 && b < n)
                            is_min = v < gv[size_t(a * n + b)];
                    }
                if (is_min) dips.push_back({v, glm::dvec2(-R + step * i, -R + step * j)});
            }
        std::sort(dips.begin(), dips.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        for (size_t k = 0; k < dips.size() && k < 3; ++k) {
            glm::dvec2 q = dips[k].second;
            double v = dips[k].first;
            for (double th = 0.5 * step; th > 1e-6 && v > 0.0;) {
                double bv = v;
                glm::dvec2 bq = q;
                for (int m = 0; m < 8; ++m) {
                    const glm::dvec2 q2 =
                        q + th * glm::dvec2(std::cos(M_PI * m / 4), std::sin(M_PI * m / 4));
                    const double v2 = probe.g(b0.t, dir(q2.x, q2.y));
                    if (v2 < bv) bv = v2, bq = q2;
                }
                if (bv < v)
                    v = bv, q = bq;
                else
                    th *= 0.5;
            }
            if (v > 0.0) continue;
            const dvec3 u = dir(q.x, q.y);
            Basin b;
            b.t = probe.compass(p + probe.hit(u, b0.t, b0.t) * u, h_, b.u);
            if (b.t < basins.front().t) basins.insert(basins.begin(), b);
        }
    }
    double t = basins.front().t;
    // A stalled compass search ends at most ~1e-3 t above its basin's minimum; those within
    // that of the best are polished, once per place (searches from seeds of one basin stall
    // along the same valley, within ~0.1 rad of each other).
    std::vector<dvec3> polished;
    for (const Basin& b : basins) {
        if (b.t > basins.front().t * (1.0 + 2e-3) + 1e-9) break;
        bool done = false;
        for (const auto& v : polished) done |= glm::length(v - b.u) < 0.2;
        if (done || !probe.kinked(b.t, b.u)) continue;
        polished.push_back(b.u);
        t = std::min(t, probe.polish(b.t, b.u));
    }
    return probe.sp * t;
}

} // namespace sdfcheck
