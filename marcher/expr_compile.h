// Lowering an expression's syntax tree (scenes/expression.h) to postfix code for
// marcher/expr_eval.h (host only).
//
// Constant folding. A subtree whose leaves are all numbers becomes one Const, computed by
// expr_apply<float>, the evaluator's own op, so folded code gives the bits unfolded code
// would (on the host; the device's exp, log, pow and inverse trigonometric functions may
// differ from the host's by an ulp, and a constant folded on the host keeps the host's bits).
// Only whole subtrees fold: (x * 2) * 3 stays two multiplications, as reassociating would
// change the rounding. noise() of constants is not folded: its table is the Program's, which
// the lowering does not see.
//
// Refusals are std::invalid_argument, "column N: ..." with the column of the node where the
// limit was passed (the loader will prefix its file and JSON path, as for parse errors):
// more than kMaxExprCode instructions, an evaluation stack deeper than kMaxExprStack, and
// (for trees not made by the parser) operands that are not earlier nodes or an operand count
// that does not fit the function.
#pragma once

#include "marcher/expr_code.h"
#include "scenes/expression.h"

#include <vector>

namespace marcher {

struct LoweredExpr {
    std::vector<ExprInstr> code; // at most kMaxExprCode
    int stack_depth = 0;         // the deepest stack the code needs, <= kMaxExprStack
};

// The tree with every constant subtree replaced by its value in float, as the lowering
// computes it (a Number, or Negate of one for a negative value), so that the Lipschitz
// certifier, the lowering and the exporters all see the function the marcher evaluates:
// folding in the reals could give other constants ((1e8 + 12 - 1e8) / 12 is 16 / 12 in
// float). Refuses (std::invalid_argument, "column N: ...") a constant part that is infinite
// or NaN in float. noise() of constants is not folded.
scene::Expression fold_constants(const scene::Expression& e);

// fold = false keeps every node as its own instruction (for tests of the folding).
LoweredExpr lower_expression(const scene::Expression& e, bool fold = true);

// Appends `code` to a Program's pool and returns its view. Refuses (std::invalid_argument)
// when the pool would pass kMaxExprPool instructions (program.h).
ExprCode append_expression(std::vector<ExprInstr>& pool, const LoweredExpr& code);

} // namespace marcher
