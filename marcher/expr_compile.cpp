#include "marcher/expr_compile.h"

#include "marcher/expr_eval.h"
#include "marcher/program.h"

#include <cstdint>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace marcher {
namespace {

[[noreturn]] void refuse(const scene::ExprNode& n, const std::string& message) {
    throw std::invalid_argument("column " + std::to_string(n.column) + ": " + message);
}

ExprOp call_op(const scene::ExprNode& n) {
    using F = scene::Function;
    switch (n.function) {
    case F::Sqrt:
        return ExprOp::Sqrt;
    case F::Abs:
        return ExprOp::Abs;
    case F::Min:
        return ExprOp::Min;
    case F::Max:
        return ExprOp::Max;
    case F::Clamp:
        return ExprOp::Clamp;
    case F::Mix:
        return ExprOp::Mix;
    case F::Sin:
        return ExprOp::Sin;
    case F::Cos:
        return ExprOp::Cos;
    case F::Tan:
        return ExprOp::Tan;
    case F::Asin:
        return ExprOp::Asin;
    case F::Acos:
        return ExprOp::Acos;
    case F::Atan:
        return ExprOp::Atan;
    case F::Atan2:
        return ExprOp::Atan2;
    case F::Exp:
        return ExprOp::Exp;
    case F::Log:
        return ExprOp::Log;
    case F::Pow:
        return ExprOp::Pow;
    case F::Floor:
        return ExprOp::Floor;
    case F::Fract:
        return ExprOp::Fract;
    case F::Mod:
        return ExprOp::Mod;
    case F::Sign:
        return ExprOp::Sign;
    case F::Step:
        return ExprOp::Step;
    case F::Smoothstep:
        return ExprOp::Smoothstep;
    case F::Length:
        return n.arity == 3 ? ExprOp::Length3 : ExprOp::Length2;
    case F::Noise:
        return ExprOp::Noise;
    }
    refuse(n, "unknown function");
}

ExprOp node_op(const scene::ExprNode& n) {
    using K = scene::ExprKind;
    switch (n.kind) {
    case K::Number:
        return ExprOp::Const;
    case K::X:
        return ExprOp::X;
    case K::Y:
        return ExprOp::Y;
    case K::Z:
        return ExprOp::Z;
    case K::Negate:
        return ExprOp::Neg;
    case K::Add:
        return ExprOp::Add;
    case K::Subtract:
        return ExprOp::Sub;
    case K::Multiply:
        return ExprOp::Mul;
    case K::Divide:
        return ExprOp::Div;
    case K::Power:
        return ExprOp::Pow;
    case K::Call:
        return call_op(n);
    }
    refuse(n, "unknown node kind");
}

} // namespace

scene::Expression fold_constants(const scene::Expression& e) {
    const int count = int(e.nodes.size());
    std::vector<char> constant(count, 0);
    std::vector<float> value(count, 0.0f);
    const PerlinTable no_table{}; // never read: noise is not folded
    for (int i = 0; i < count; ++i) {
        const scene::ExprNode& n = e.nodes[i];
        const ExprOp op = node_op(n);
        const int arity = expr_arity(op);
        if (n.arity != arity) refuse(n, "operand count does not fit the operation");
        float arg[scene::kMaxArgs] = {0.0f, 0.0f, 0.0f};
        bool all_constant = op != ExprOp::Noise;
        for (int k = 0; k < arity; ++k) {
            const int a = n.args[k];
            if (a < 0 || a >= i) refuse(n, "an operand that is not an earlier node");
            all_constant = all_constant && constant[a];
            arg[k] = value[a];
        }
        if (op == ExprOp::Const) {
            constant[i] = 1, value[i] = n.number;
        } else if (arity > 0 && all_constant) {
            constant[i] = 1;
            value[i] = expr_apply<float>(op, arg[0], arg[1], arg[2], no_table);
            if (!std::isfinite(value[i]))
                refuse(n, "this constant part is " +
                              std::string(std::isnan(value[i]) ? "NaN" : "infinite") +
                              " in float (each number and operation rounds to float, as the "
                              "marcher computes it)");
        }
    }
    // Emitted from the root, operands first, so each node keeps one parent and the root is last.
    scene::Expression out;
    if (count == 0) return out;
    const auto emit = [&](const auto& self, int i) -> int {
        const scene::ExprNode& n = e.nodes[i];
        if (constant[i]) {
            scene::ExprNode num;
            num.kind = scene::ExprKind::Number;
            num.number = std::abs(value[i]);
            num.column = n.column, num.token_column = n.token_column;
            out.nodes.push_back(num);
            if (!std::signbit(value[i])) return int(out.nodes.size()) - 1;
            scene::ExprNode neg = num;
            neg.kind = scene::ExprKind::Negate, neg.number = 0.0f, neg.arity = 1;
            neg.args = {int(out.nodes.size()) - 1, -1, -1};
            out.nodes.push_back(neg);
            return int(out.nodes.size()) - 1;
        }
        scene::ExprNode copy = n;
        for (int k = 0; k < n.arity; ++k) copy.args[size_t(k)] = self(self, n.args[size_t(k)]);
        out.nodes.push_back(copy);
        return int(out.nodes.size()) - 1;
    };
    emit(emit, e.root());
    return out;
}

LoweredExpr lower_expression(const scene::Expression& e, bool fold) {
    const int count = int(e.nodes.size());
    std::vector<ExprOp> ops(count);
    std::vector<char> constant(count, 0);
    std::vector<float> value(count, 0.0f);
    const PerlinTable no_table{}; // never read: noise is not folded

    // Ops, operand checks and folded values, operands first (they are earlier nodes).
    for (int i = 0; i < count; ++i) {
        const scene::ExprNode& n = e.nodes[i];
        ops[i] = node_op(n);
        const int arity = expr_arity(ops[i]);
        if (n.arity != arity) refuse(n, "operand count does not fit the operation");
        float arg[scene::kMaxArgs] = {0.0f, 0.0f, 0.0f};
        bool all_constant = ops[i] != ExprOp::Noise;
        for (int k = 0; k < arity; ++k) {
            const int a = n.args[k];
            if (a < 0 || a >= i) refuse(n, "an operand that is not an earlier node");
            all_constant = all_constant && constant[a];
            arg[k] = value[a];
        }
        if (ops[i] == ExprOp::Const) {
            constant[i] = 1;
            value[i] = n.number;
        } else if (arity > 0 && all_constant && fold) {
            constant[i] = 1;
            value[i] = expr_apply<float>(ops[i], arg[0], arg[1], arg[2], no_table);
        }
    }

    // Postfix emission from the root, operands in order; a constant node is one Const.
    LoweredExpr out;
    if (count == 0) return out;
    int sp = 0;
    auto emit = [&](int i, ExprInstr in) {
        const scene::ExprNode& n = e.nodes[i];
        if (int(out.code.size()) == kMaxExprCode)
            refuse(n, "the expression needs more than " + std::to_string(kMaxExprCode) +
                          " instructions");
        sp += 1 - expr_arity(in.op);
        if (sp > kMaxExprStack)
            refuse(n, "the expression needs an evaluation stack deeper than " +
                          std::to_string(kMaxExprStack) +
                          " entries (nest it through first operands instead)");
        out.stack_depth = std::max(out.stack_depth, sp);
        out.code.push_back(in);
    };
    std::vector<std::pair<int, int>> todo{{e.root(), 0}}; // node, operands visited
    while (!todo.empty()) {
        auto& [i, next] = todo.back();
        const int node = i;
        if (constant[node]) {
            todo.pop_back();
            emit(node, {ExprOp::Const, value[node]});
        } else if (next < expr_arity(ops[node])) {
            const int arg = e.nodes[node].args[next++];
            todo.push_back({arg, 0}); // invalidates i and next, read no more
        } else {
            todo.pop_back();
            emit(node, {ops[node], 0.0f});
        }
    }
    return out;
}

ExprCode append_expression(std::vector<ExprInstr>& pool, const LoweredExpr& code) {
    const int n = int(code.code.size());
    if (std::int64_t(pool.size()) + n > kMaxExprPool)
        throw std::invalid_argument("the function surfaces need more than " +
                                    std::to_string(kMaxExprPool) + " expression instructions");
    const ExprCode view{std::int32_t(pool.size()), n, code.stack_depth};
    pool.insert(pool.end(), code.code.begin(), code.code.end());
    return view;
}

} // namespace marcher
