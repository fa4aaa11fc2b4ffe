#include "marcher/bvh_build.h"

#include <algorithm>
#include <array>
#include <cstddef>

namespace marcher {
namespace {

constexpr int kBins = 16;

struct Box {
    glm::vec3 lo{INFINITY}, hi{-INFINITY};
    void grow(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
    float area() const {
        const glm::vec3 e = glm::max(hi - lo, glm::vec3(0.0f));
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

Box box_of(const BvhItem& it) {
    const glm::vec3 c(it.ball);
    return {c - it.ball.w, c + it.ball.w};
}

class Builder {
public:
    Builder(std::vector<BvhItem>& work, std::vector<BvhNode>& nodes, std::vector<BvhItem>& items)
        : work_(work), nodes_(nodes), items_(items) {}

    // Fills node `at` with the items work_[begin, end).
    void build(size_t at, size_t begin, size_t end, int depth) {
        Box box, centres;
        for (size_t i = begin; i < end; ++i) {
            box.grow(box_of(work_[i]));
            const glm::vec3 c(work_[i].ball);
            centres.grow({c, c});
        }
        nodes_[at].lo = box.lo, nodes_[at].hi = box.hi;
        const size_t count = end - begin;
        const glm::vec3 spread = centres.hi - centres.lo;
        const int axis = spread.x >= spread.y && spread.x >= spread.z ? 0
                         : spread.y >= spread.z                       ? 1
                                                                      : 2;
        if (count <= size_t(kBvhLeafSize) || depth >= kBvhStack - 2 || !(spread[axis] > 0.0f)) {
            leaf(at, begin, end);
            return;
        }
        const size_t mid = split(begin, end, axis, centres.lo[axis], spread[axis], box.area());
        if (mid == end) { // a leaf is cheaper than any split
            leaf(at, begin, end);
            return;
        }
        const size_t children = nodes_.size();
        nodes_.resize(children + 2);
        nodes_[at].first = std::int32_t(children), nodes_[at].count = 0;
        build(children, begin, mid, depth + 1);
        build(children + 1, mid, end, depth + 1);
    }

private:
    void leaf(size_t at, size_t begin, size_t end) {
        nodes_[at].first = std::int32_t(items_.size());
        nodes_[at].count = std::int32_t(end - begin);
        items_.insert(items_.end(), work_.begin() + std::ptrdiff_t(begin),
                      work_.begin() + std::ptrdiff_t(end));
    }

    // Partitions work_[begin, end) at the best binned SAH split along `axis` and returns the
    // first item of the right side; `end` where no split beats a leaf.
    size_t split(size_t begin, size_t end, int axis, float lo, float spread, float parent_area) {
        const auto bin = [&](const BvhItem& it) {
            const int b = int(float(kBins) * (it.ball[axis] - lo) / spread);
            return std::clamp(b, 0, kBins - 1);
        };
        std::array<Box, kBins> boxes;
        std::array<size_t, kBins> counts{};
        for (size_t i = begin; i < end; ++i) {
            const int b = bin(work_[i]);
            boxes[size_t(b)].grow(box_of(work_[i]));
            ++counts[size_t(b)];
        }
        // Areas and counts of every prefix and suffix of the bins.
        std::array<float, kBins> left_area{}, right_area{};
        std::array<size_t, kBins> left_count{}, right_count{};
        Box acc;
        size_t n = 0;
        for (int b = 0; b < kBins; ++b) {
            acc.grow(boxes[size_t(b)]), n += counts[size_t(b)];
            left_area[size_t(b)] = acc.area(), left_count[size_t(b)] = n;
        }
        acc = Box{}, n = 0;
        for (int b = kBins - 1; b >= 0; --b) {
            acc.grow(boxes[size_t(b)]), n += counts[size_t(b)];
            right_area[size_t(b)] = acc.area(), right_count[size_t(b)] = n;
        }
        float best = float(end - begin) * parent_area; // a leaf
        int best_bin = -1;                             // split before this bin
        for (int b = 1; b < kBins; ++b) {
            if (left_count[size_t(b - 1)] == 0 || right_count[size_t(b)] == 0) continue;
            const float cost = left_area[size_t(b - 1)] * float(left_count[size_t(b - 1)]) +
                               right_area[size_t(b)] * float(right_count[size_t(b)]);
            if (cost < best) best = cost, best_bin = b;
        }
        if (best_bin < 0) {
            // No split beats a leaf: a leaf if small enough to scan cheaply, else halve.
            if (end - begin <= size_t(4 * kBvhLeafSize)) return end;
            const size_t mid = begin + (end - begin) / 2;
            std::nth_element(
                work_.begin() + std::ptrdiff_t(begin), work_.begin() + std::ptrdiff_t(mid),
                work_.begin() + std::ptrdiff_t(end), [&](const BvhItem& a, const BvhItem& b) {
                    return a.ball[axis] < b.ball[axis] ||
                           (a.ball[axis] == b.ball[axis] && a.index < b.index);
                });
            return mid;
        }
        const auto it = std::stable_partition(work_.begin() + std::ptrdiff_t(begin),
                                              work_.begin() + std::ptrdiff_t(end),
                                              [&](const BvhItem& x) { return bin(x) < best_bin; });
        return size_t(it - work_.begin());
    }

    std::vector<BvhItem>& work_;
    std::vector<BvhNode>& nodes_;
    std::vector<BvhItem>& items_;
};

} // namespace

int build_bvh(std::vector<BvhItem> bounded, std::vector<BvhNode>& nodes,
              std::vector<BvhItem>& items) {
    if (bounded.empty()) return -1;
    const size_t root = nodes.size();
    nodes.emplace_back();
    Builder(bounded, nodes, items).build(root, 0, bounded.size(), 0);
    return int(root);
}

} // namespace marcher
