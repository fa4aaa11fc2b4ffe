#include "experiments/sdfcheck/double_expression.h"

#include <array>
#include <cfloat>
#include <cmath>
#include <utility>
#include <vector>

namespace sdfcheck {
namespace {

using scene::ExprKind;
using scene::Function;

double min_of(double a, double b) {
    return b < a ? b : a;
}
double max_of(double a, double b) {
    return a < b ? b : a;
}
double clamp_of(double v, double lo, double hi) {
    return min_of(max_of(v, lo), hi);
}

double call(Function fn, int arity, const double* a, const marcher::PerlinTable& noise) {
    switch (fn) {
    case Function::Sqrt:
        return std::sqrt(max_of(a[0], 0.0));
    case Function::Abs:
        return std::abs(a[0]);
    case Function::Min:
        return min_of(a[0], a[1]);
    case Function::Max:
        return max_of(a[0], a[1]);
    case Function::Clamp:
        return clamp_of(a[0], a[1], a[2]);
    case Function::Mix:
        return a[0] + (a[1] - a[0]) * a[2];
    case Function::Sin:
        return std::sin(a[0]);
    case Function::Cos:
        return std::cos(a[0]);
    case Function::Tan:
        return std::sin(a[0]) / std::cos(a[0]);
    case Function::Asin:
        return std::asin(clamp_of(a[0], -1.0, 1.0));
    case Function::Acos:
        return std::acos(clamp_of(a[0], -1.0, 1.0));
    case Function::Atan:
        return std::atan(a[0]);
    case Function::Atan2:
        return std::atan2(a[0], a[1]);
    case Function::Exp:
        return std::exp(a[0]);
    case Function::Log:
        return std::log(max_of(a[0], double(FLT_MIN)));
    case Function::Pow:
        return std::pow(a[0], a[1]);
    case Function::Floor:
        return std::floor(a[0]);
    case Function::Fract:
        return a[0] - std::floor(a[0]);
    case Function::Mod:
        return a[0] - a[1] * std::floor(a[0] / a[1]);
    case Function::Sign:
        return a[0] > 0.0 ? 1.0 : (a[0] < 0.0 ? -1.0 : 0.0);
    case Function::Step:
        return a[1] < a[0] ? 0.0 : 1.0;
    case Function::Smoothstep: {
        const double t = clamp_of((a[2] - a[0]) / (a[1] - a[0]), 0.0, 1.0);
        return t * t * (3.0 - 2.0 * t);
    }
    case Function::Length:
        return std::sqrt(a[0] * a[0] + a[1] * a[1] + (arity > 2 ? a[2] * a[2] : 0.0));
    case Function::Noise:
        for (int k = 0; k < 3; ++k)
            if (!(std::abs(a[k]) < 0x1p31)) return std::nan("");
        return double(marcher::perlin(noise, glm::vec3(float(a[0]), float(a[1]), float(a[2]))));
    }
    return std::nan("");
}

} // namespace

float to_float(double v) {
    if (std::abs(v) > double(FLT_MAX)) return v > 0.0 ? INFINITY : -INFINITY;
    return float(v);
}

DoubleExpression::DoubleExpression(scene::Expression e, std::uint32_t noise_seed)
    : e_(std::move(e)), noise_(marcher::make_perlin_table(noise_seed)) {}

double DoubleExpression::operator()(glm::dvec3 p) const {
    const size_t n = e_.nodes.size();
    if (n == 0) return 0.0;
    // One value per node; the examples have at most ~60 nodes, so the heap is rarely needed.
    std::array<double, 256> small;
    std::vector<double> large;
    double* v = small.data();
    if (n > small.size()) large.resize(n), v = large.data();
    for (size_t i = 0; i < n; ++i) {
        const scene::ExprNode& node = e_.nodes[i];
        double a[scene::kMaxArgs] = {0.0, 0.0, 0.0};
        for (int k = 0; k < node.arity && k < scene::kMaxArgs; ++k) a[k] = v[node.args[k]];
        switch (node.kind) {
        case ExprKind::Number:
            v[i] = double(node.number);
            break;
        case ExprKind::X:
            v[i] = p.x;
            break;
        case ExprKind::Y:
            v[i] = p.y;
            break;
        case ExprKind::Z:
            v[i] = p.z;
            break;
        case ExprKind::Negate:
            v[i] = -a[0];
            break;
        case ExprKind::Add:
            v[i] = a[0] + a[1];
            break;
        case ExprKind::Subtract:
            v[i] = a[0] - a[1];
            break;
        case ExprKind::Multiply:
            v[i] = a[0] * a[1];
            break;
        case ExprKind::Divide:
            v[i] = a[0] / a[1];
            break;
        case ExprKind::Power:
            v[i] = std::pow(a[0], a[1]);
            break;
        case ExprKind::Call:
            v[i] = call(node.function, node.arity, a, noise_);
            break;
        }
    }
    return v[n - 1];
}

} // namespace sdfcheck
