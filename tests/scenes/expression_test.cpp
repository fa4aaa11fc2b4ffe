// The expression tree's function table and its canonical printing: the table is complete and
// consistent, and every finite float a Number can hold prints as text that parses back to the
// same bits (the printer is how trees are compared, reported and later written as SDL).
#include "scenes/expression.h"
#include "scenes/expression_parser.h"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>

namespace {

scene::Expression number(float v) {
    scene::ExprNode n;
    n.number = v;
    n.column = n.token_column = 1;
    return {{n}};
}

} // namespace

TEST_CASE("function table: every function once, in enum order, found by its name") {
    const auto table = scene::function_table();
    REQUIRE(table.size() == 24);
    std::set<std::string> names;
    for (std::size_t i = 0; i < table.size(); ++i) {
        const scene::FunctionInfo& f = table[i];
        CAPTURE(f.name);
        CHECK(f.function == scene::Function(i));
        CHECK(&scene::function_info(f.function) == &f);
        CHECK(scene::find_function(f.name) == &f);
        CHECK(f.min_args >= 1);
        CHECK(f.min_args <= f.max_args);
        CHECK(f.max_args <= scene::kMaxArgs);
        CHECK(names.insert(std::string(f.name)).second);
    }
    // The list, nothing missing.
    for (const char* name :
         {"sqrt",  "abs",   "min",  "max",  "clamp", "mix",        "sin",    "cos",
          "tan",   "asin",  "acos", "atan", "atan2", "exp",        "log",    "pow",
          "floor", "fract", "mod",  "sign", "step",  "smoothstep", "length", "noise"})
        CHECK(names.count(name) == 1);
    CHECK(scene::find_function("x") == nullptr);
    CHECK(scene::find_function("Sin") == nullptr);
    CHECK(scene::function_info(scene::Function::Length).min_args == 2);
    CHECK(scene::function_info(scene::Function::Length).max_args == 3);
    CHECK(scene::function_info(scene::Function::Min).max_args == 2);
}

TEST_CASE("to_string: a negated base of ^ keeps its parentheses") {
    // (-x)^2 built by hand: printed without parentheses around -x it would read back -(x^2).
    scene::Expression e;
    e.nodes.resize(4);
    e.nodes[0].kind = scene::ExprKind::X;
    e.nodes[1].kind = scene::ExprKind::Negate;
    e.nodes[1].arity = 1;
    e.nodes[1].args[0] = 0;
    e.nodes[2].number = 2;
    e.nodes[3].kind = scene::ExprKind::Power;
    e.nodes[3].arity = 2;
    e.nodes[3].args = {1, 2, -1};
    CHECK(scene::to_string(e) == "((-x)^2)");
    CHECK(scene::same_tree(scene::parse_expression(scene::to_string(e)), e));
    CHECK(scene::to_string(scene::Expression{}).empty());
}

TEST_CASE("to_string: numbers print in the shortest form that reads back as the same float") {
    CHECK(scene::to_string(number(1)) == "1");
    CHECK(scene::to_string(number(0.5f)) == "0.5");
    CHECK(scene::to_string(number(0.1f)) == "0.1");
    CHECK(scene::to_string(number(0)) == "0");
    std::mt19937 rng(16);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        const float v = std::bit_cast<float>(std::uint32_t(rng()) & 0x7fffffffu);
        if (!std::isfinite(v)) continue;
        const std::string text = scene::to_string(number(v));
        CAPTURE(text);
        CHECK(scene::same_tree(scene::parse_expression(text), number(v)));
        ++checked;
    }
    CHECK(checked > 19000);
    for (float v : {std::numeric_limits<float>::max(), std::numeric_limits<float>::min(),
                    std::numeric_limits<float>::denorm_min()})
        CHECK(scene::same_tree(scene::parse_expression(scene::to_string(number(v))), number(v)));
}

TEST_CASE("same_tree: compares kinds, operands, functions and number bits, not columns") {
    const auto a = scene::parse_expression("max(x, 1) + 2");
    CHECK(scene::same_tree(a, scene::parse_expression("  max( x,1 )+2")));
    CHECK_FALSE(scene::same_tree(a, scene::parse_expression("min(x, 1) + 2")));
    CHECK_FALSE(scene::same_tree(a, scene::parse_expression("max(y, 1) + 2")));
    CHECK_FALSE(scene::same_tree(a, scene::parse_expression("max(x, 1) - 2")));
    CHECK_FALSE(scene::same_tree(a, scene::parse_expression("max(x, 1) + 2.0000002")));
    CHECK_FALSE(scene::same_tree(a, scene::parse_expression("max(x, 1)")));
}
