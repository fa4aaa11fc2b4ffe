#include "scenes/expression.h"

#include <bit>
#include <charconv>
#include <cstddef>
#include <utility>

namespace scene {

namespace {

constexpr std::array<FunctionInfo, 24> kFunctions{{
    {Function::Sqrt, "sqrt", 1, 1},     {Function::Abs, "abs", 1, 1},
    {Function::Min, "min", 2, 2},       {Function::Max, "max", 2, 2},
    {Function::Clamp, "clamp", 3, 3},   {Function::Mix, "mix", 3, 3},
    {Function::Sin, "sin", 1, 1},       {Function::Cos, "cos", 1, 1},
    {Function::Tan, "tan", 1, 1},       {Function::Asin, "asin", 1, 1},
    {Function::Acos, "acos", 1, 1},     {Function::Atan, "atan", 1, 1},
    {Function::Atan2, "atan2", 2, 2},   {Function::Exp, "exp", 1, 1},
    {Function::Log, "log", 1, 1},       {Function::Pow, "pow", 2, 2},
    {Function::Floor, "floor", 1, 1},   {Function::Fract, "fract", 1, 1},
    {Function::Mod, "mod", 2, 2},       {Function::Sign, "sign", 1, 1},
    {Function::Step, "step", 2, 2},     {Function::Smoothstep, "smoothstep", 3, 3},
    {Function::Length, "length", 2, 3}, {Function::Noise, "noise", 3, 3},
}};

// function_info indexes the table by the enum: the rows must follow its order.
constexpr bool table_in_enum_order() {
    for (std::size_t i = 0; i < kFunctions.size(); ++i)
        if (kFunctions[i].function != Function(i) || kFunctions[i].max_args > kMaxArgs)
            return false;
    return kFunctions.back().function == Function::Noise;
}
static_assert(table_in_enum_order());

const char* binary_symbol(ExprKind kind) {
    switch (kind) {
    case ExprKind::Add:
        return "+";
    case ExprKind::Subtract:
        return "-";
    case ExprKind::Multiply:
        return "*";
    case ExprKind::Divide:
        return "/";
    case ExprKind::Power:
        return "^";
    default:
        return nullptr;
    }
}

std::string number_text(float v) {
    char buf[32];
    auto end = std::to_chars(buf, buf + sizeof buf, v).ptr; // shortest round-trip form
    return std::string(buf, end);
}

} // namespace

std::span<const FunctionInfo> function_table() {
    return kFunctions;
}

const FunctionInfo& function_info(Function f) {
    return kFunctions[std::size_t(f)];
}

const FunctionInfo* find_function(std::string_view name) {
    for (const FunctionInfo& info : kFunctions)
        if (info.name == name) return &info;
    return nullptr;
}

bool same_tree(const Expression& a, const Expression& b) {
    if (a.nodes.size() != b.nodes.size()) return false;
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
        const ExprNode& m = a.nodes[i];
        const ExprNode& n = b.nodes[i];
        if (m.kind != n.kind || m.arity != n.arity || m.args != n.args) return false;
        if (m.kind == ExprKind::Call && m.function != n.function) return false;
        if (m.kind == ExprKind::Number &&
            std::bit_cast<std::uint32_t>(m.number) != std::bit_cast<std::uint32_t>(n.number))
            return false;
    }
    return true;
}

std::string to_string(const Expression& e) {
    // One text per node, front to back; each operand's text is appended to its only parent's
    // and then freed. (Appends rather than "(" + a + ")": GCC 12 warns falsely about those.)
    std::vector<std::string> text(e.nodes.size());
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        const ExprNode& n = e.nodes[i];
        std::string& s = text[i];
        auto operand = [&](int k) {
            std::string& child = text[std::size_t(n.args[std::size_t(k)])];
            s += child;
            std::string().swap(child);
        };
        switch (n.kind) {
        case ExprKind::Number:
            s = number_text(n.number);
            break;
        case ExprKind::X:
            s += 'x';
            break;
        case ExprKind::Y:
            s += 'y';
            break;
        case ExprKind::Z:
            s += 'z';
            break;
        case ExprKind::Negate:
            s += "(-";
            operand(0);
            s += ')';
            break;
        case ExprKind::Call:
            s += function_info(n.function).name;
            s += '(';
            for (int k = 0; k < n.arity; ++k) {
                if (k) s += ", ";
                operand(k);
            }
            s += ')';
            break;
        default:
            s += '(';
            operand(0);
            s += binary_symbol(n.kind);
            operand(1);
            s += ')';
            break;
        }
    }
    return text.empty() ? std::string() : std::move(text.back());
}

} // namespace scene
