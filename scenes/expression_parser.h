// Parsing the text of an SDF expression (scenes/README.md, "Expression language") into its
// syntax tree (scenes/expression.h). A small recursive-descent parser, one function per
// precedence level, lowest first:
//
//   level        operators          associativity   example
//   sum          + -  (binary)      left            1-2-3   = (1-2)-3
//   product      * /                left            8/4/2   = (8/4)/2
//   unary        -    (prefix)      right           --x     = -(-x)
//   power        ^                  right           2^3^2   = 2^(3^2)
//   atom         number, x y z, name(args), (sum)
//
// ^ binds tighter than unary minus on its left (-x^2 = -(x^2)) and takes a unary operand on
// its right (2^-1 = 2^(-1)). There is no unary plus and no implicit multiplication.
// Whitespace is spaces and tabs, allowed between any two tokens. Names are case-sensitive.
//
// Numbers are decimal: digits with an optional fraction, or a fraction alone, and an optional
// exponent (1, 1.5, .5, 1e-3, 2E+8; not "1." or "1e"). Each is rounded to the nearest float
// once, from its text; one beyond the float range (> 3.4028235e38) is refused, one too small
// for a float becomes 0, as the scene file's numbers do.
//
// Errors. Every refusal is one ExpressionError with the 1-based byte column where the fault is
// and a message that says what was expected and what was found. The loader wraps it into its
// one message form, `<file>: <json path>: column N: <message>` (scenes/json_reader.h,
// Context::fail), from what(), which is "column N: <message>".
//
// Depth. A number or variable is one level of the tree; each operator and call is one level
// above its deepest operand (parentheses add none). A tree deeper than kMaxExpressionDepth
// levels is refused, which keeps every later walk of the tree, recursive or not, cheap and far
// from a stack overflow; the marcher's evaluation stack is much shallower anyway. The parser's
// own recursion (one step per parenthesis, call, unary minus and ^ operand) is limited to
// kMaxExpressionNesting, twice that: enough for the canonical form of every accepted tree
// (to_string adds at most two steps per level), and no stack overflow on "((((((...".
#pragma once

#include "scenes/expression.h"

#include <stdexcept>
#include <string>

namespace scene {

inline constexpr int kMaxExpressionDepth = 256;
inline constexpr int kMaxExpressionNesting = 2 * kMaxExpressionDepth;

class ExpressionError : public std::runtime_error {
public:
    ExpressionError(int column, const std::string& message);
    int column() const { return column_; }
    // The message without its column.
    const std::string& message() const { return message_; }

private:
    int column_;
    std::string message_;
};

// The tree of `text`. Throws ExpressionError, and nothing else but std::bad_alloc.
Expression parse_expression(const std::string& text);

} // namespace scene
