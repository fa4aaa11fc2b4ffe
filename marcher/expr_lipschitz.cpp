#include "marcher/expr_lipschitz.h"

#include "marcher/expr_enclosure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <queue>
#include <vector>

namespace marcher {

namespace {

using scene::ExprKind;
using scene::Function;

struct Item {
    double upper; // +inf when unbounded
    double size;  // longest side
    Box box;
    int culprit;
    Trouble trouble;
};

bool before(const Item& a, const Item& b) { // priority_queue's "less": b comes first
    return a.upper != b.upper ? a.upper < b.upper : a.size < b.size;
}

double mid(Interval a) {
    return 0.5 * (a.lo + a.hi);
}

double distance2_to_origin(const Box& b) {
    double s = 0;
    for (Interval a : b.axis) {
        const double d = std::max({0.0, a.lo, -a.hi});
        s += d * d;
    }
    return s;
}

std::string what(const scene::ExprNode& n, Trouble t) {
    std::string name = "this operation";
    if (n.kind == ExprKind::Call) {
        name = "'";
        name += scene::function_info(n.function).name;
        name += "'";
    } else if (n.kind == ExprKind::Divide) {
        name = "division";
    } else if (n.kind == ExprKind::Power) {
        name = "'^'";
    }
    if (t == Trouble::Jump) {
        if (n.kind == ExprKind::Call && n.function == Function::Noise)
            return name + " is NaN where an argument reaches 2^31 in magnitude (its lattice "
                          "index would not fit an int): scale its arguments down";
        const char* where = n.function == Function::Mod    ? "a / b reaches an integer"
                            : n.function == Function::Sign ? "its argument reaches 0"
                            : n.function == Function::Step ? "x reaches the edge"
                            : n.function == Function::Atan2
                                ? "its first argument changes sign where the second "
                                  "is negative (atan2's cut)"
                                : "its argument reaches an integer";
        return name + " jumps: " + where + "; a function with a jump has no Lipschitz bound";
    }
    std::string why = "its value or derivative has no finite bound";
    if (n.kind == ExprKind::Divide) why = "the divisor reaches 0";
    if (n.kind == ExprKind::Power) why = "its base reaches 0 or below";
    if (n.kind == ExprKind::Call) switch (n.function) {
        case Function::Sqrt:
            why = "its argument reaches 0, where its derivative is unbounded (for a distance "
                  "such as sqrt(x*x + y*y + z*z), write length(x, y, z): its gradient is "
                  "bounded everywhere)";
            break;
        case Function::Log:
            why = "its argument reaches 0, where its derivative is unbounded";
            break;
        case Function::Asin:
        case Function::Acos:
            why = "its argument reaches -1 or 1, where its derivative is unbounded";
            break;
        case Function::Tan:
            why = "its argument reaches a pole, pi/2 + k pi";
            break;
        case Function::Atan2:
            why = "(x, y) reaches the origin, where its gradient is unbounded";
            break;
        case Function::Mod:
            why = "its divisor reaches 0";
            break;
        case Function::Smoothstep:
            why = "its edges may be equal (e1 - e0 reaches 0)";
            break;
        case Function::Pow:
            why = "its base reaches 0 or below";
            break;
        default:
            break;
        }
    return name + ": " + why;
}

} // namespace

LipschitzCertificate certify_lipschitz(const scene::Expression& e, float ball_radius,
                                       const LipschitzOptions& options) {
    LipschitzCertificate out;
    if (e.nodes.empty()) {
        out.refusal = LipschitzRefusal{-1, 0, "column 0: no Lipschitz bound: empty expression"};
        return out;
    }
    ExprEncloser enc(e);
    const double r = ball_radius, r2 = r * r * (1 + 1e-12);

    const auto evaluate = [&](const Box& b) {
        const Enclosure& en = enc.enclose(b);
        Item it{en.bounded() ? en.lipschitz : INFINITY, 0, b, en.culprit, en.trouble};
        for (Interval a : b.axis) it.size = std::max(it.size, a.hi - a.lo);
        ++out.boxes;
        Box centre;
        for (int i = 0; i < 3; ++i) centre.axis[i] = point(mid(b.axis[i]));
        if (distance2_to_origin(centre) <= r * r) {
            const Enclosure& at = enc.enclose(centre);
            if (at.bounded()) {
                double s = 0;
                for (Interval g : at.gradient) s += mig(g) * mig(g);
                out.sampled = std::max(out.sampled, std::sqrt(s));
            }
        }
        return it;
    };

    std::priority_queue<Item, std::vector<Item>, decltype(&before)> heap(before);
    heap.push(evaluate(Box{{Interval{-r, r}, Interval{-r, r}, Interval{-r, r}}}));
    while (true) {
        const Item& top = heap.top();
        if (top.upper <= out.sampled * (1 + options.tolerance)) {
            out.converged = true;
            break;
        }
        if (out.boxes + 2 > options.max_boxes) break;                // a split evaluates two halves
        if (!std::isfinite(top.upper) && top.size < 1e-9 * r) break; // splitting won't help
        const Item it = top;
        heap.pop();
        int axis = 0;
        for (int i = 1; i < 3; ++i)
            if (it.box.axis[i].hi - it.box.axis[i].lo > it.box.axis[axis].hi - it.box.axis[axis].lo)
                axis = i;
        const double m = mid(it.box.axis[axis]);
        Box halves[2] = {it.box, it.box};
        halves[0].axis[axis].hi = m;
        halves[1].axis[axis].lo = m;
        for (const Box& h : halves)
            if (distance2_to_origin(h) <= r2) heap.push(evaluate(h));
    }

    const Item& worst = heap.top();
    out.bound = worst.upper;
    if (!std::isfinite(out.bound)) {
        const scene::ExprNode& n = e.nodes[worst.culprit];
        char where[160];
        std::snprintf(where, sizeof where,
                      ", in the box of half-width %.3g around (%.4g, %.4g, %.4g); no finite "
                      "bound after %d boxes",
                      0.5 * worst.size, mid(worst.box.axis[0]), mid(worst.box.axis[1]),
                      mid(worst.box.axis[2]), out.boxes);
        out.refusal =
            LipschitzRefusal{worst.culprit, n.token_column,
                             "column " + std::to_string(n.token_column) +
                                 ": no Lipschitz bound: " + what(n, worst.trouble) + where};
    }
    return out;
}

std::string describe(const LipschitzCertificate& c) {
    if (c.refusal) return c.refusal->message;
    char line[200];
    std::snprintf(line, sizeof line,
                  "certified |grad f| <= %.6g over the ball (sampled maximum %.6g, %d boxes%s)",
                  c.bound, c.sampled, c.boxes,
                  c.converged ? ""
                              : ", budget spent before the "
                                "tolerance was met");
    return line;
}

} // namespace marcher
