// The syntax tree of an SDF expression over the local point x, y, z (the `sdf` of a future
// `function` surface; the language is in scenes/README.md, "Expression language"), and the
// table of its functions.
//
// Representation: a flat array of nodes in postfix order. Every node's operands come before it
// and the root is the last node, so the tree's consumers need no recursion and no pointers:
// the compiler to the marcher's postfix Program emits instructions in array order, interval or
// derivative evaluation keeps one value per node in a parallel array filled front to back, and
// to_string builds each node's text from its operands' (texts moved, not copied: each node has
// one parent). Nodes refer to their operands by index, so an Expression is plain values that
// copy, compare and print without ownership questions. scenes/expression_parser.h builds it.
//
// Parentheses are not nodes. A negative literal is Negate of a Number: numbers are never < 0.
//
// min and max take exactly two arguments (nest them for more): each then becomes one binary
// opcode, and the interval and derivative rules stay binary. No function takes more than
// three arguments, so a node's operands fit a fixed array.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace scene {

// One row of function_table() each, in this order.
enum class Function : std::uint8_t {
    Sqrt,
    Abs,
    Min,
    Max,
    Clamp,
    Mix,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Exp,
    Log,
    Pow,
    Floor,
    Fract,
    Mod,
    Sign,
    Step,
    Smoothstep,
    Length,
    Noise,
};

// The most arguments any function takes.
inline constexpr int kMaxArgs = 3;

struct FunctionInfo {
    Function function;
    std::string_view name; // as written in expressions (lower case)
    int min_args;
    int max_args; // equal to min_args except for length (2 or 3)
};

// Every function, indexed by Function. Names, argument counts and meanings are in
// scenes/README.md; what each does at the edge of its domain (sqrt of a negative number) is
// the compiler's to define.
std::span<const FunctionInfo> function_table();
const FunctionInfo& function_info(Function f);
// The function called `name`, or nullptr.
const FunctionInfo* find_function(std::string_view name);

enum class ExprKind : std::uint8_t {
    Number,
    X,
    Y,
    Z,
    Negate, // unary minus
    Add,
    Subtract,
    Multiply,
    Divide,
    Power, // a ^ b
    Call,
};

struct ExprNode {
    ExprKind kind = ExprKind::Number;
    Function function = Function::Sqrt; // Call only
    std::uint8_t arity = 0;             // operands used in `args`: 0, 1 (Negate), 2 or a call's
    float number = 0;                   // Number only: finite, >= 0
    std::array<int, kMaxArgs> args{-1, -1, -1}; // operands: indices of earlier nodes, or -1
    // 1-based byte columns in the expression text, for messages: `column` is where the node's
    // text starts (for a binary node, its left operand's, an opening parenthesis included);
    // `token_column` is its own token (the operator of a binary node, else equal to column),
    // where a message about the operation itself ("division by zero") should point.
    int column = 0;
    int token_column = 0;
};

struct Expression {
    std::vector<ExprNode> nodes; // postfix: operands before their node, root last
    int root() const { return int(nodes.size()) - 1; }
};

// Whether a and b are the same tree, ignoring columns (numbers compared bit for bit): a tree
// printed by to_string and parsed again is the same tree at other columns.
bool same_tree(const Expression& a, const Expression& b);

// The canonical text: every operator node in parentheses, "((1-2)-3)", "(-(x^2))",
// "max(x, 1)"; numbers in the shortest form that reads back as the same float. Parsing it
// gives the same tree (same_tree). The root of an empty Expression prints as "".
std::string to_string(const Expression& e);

} // namespace scene
