// The expression parser: precedence and associativity (read through the canonical printing),
// every function's argument counts, every refusal with its exact column and message, the
// issue's examples round-tripped through to_string, nesting beyond the limit refused without
// a stack overflow, scenes/README.md's functions and examples checked against the parser, and
// random input that either parses into a well-formed tree or throws
// ExpressionError, nothing else.
#include "scenes/expression_parser.h"

#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using Catch::Matchers::Contains;
using scene::ExprKind;

std::string canonical(const std::string& text) {
    return scene::to_string(scene::parse_expression(text));
}

struct Refusal {
    int column = 0;
    std::string message;
};

// The ExpressionError that parsing `text` throws; fails the test if it parses.
Refusal refusal(const std::string& text) {
    try {
        scene::parse_expression(text);
    } catch (const scene::ExpressionError& e) {
        CHECK(std::string(e.what()) == "column " + std::to_string(e.column()) + ": " + e.message());
        return {e.column(), e.message()};
    }
    FAIL("parse_expression accepted " << text);
    return {};
}

// The tree's invariants: operands before their node, arities as the kinds and the function
// table say, numbers finite and >= 0, columns inside the text.
void check_well_formed(const scene::Expression& e, const std::string& text) {
    REQUIRE_FALSE(e.nodes.empty());
    std::vector<int> parents(e.nodes.size(), 0);
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        const scene::ExprNode& n = e.nodes[i];
        int arity = 0;
        switch (n.kind) {
        case ExprKind::Number:
            REQUIRE(std::isfinite(n.number));
            REQUIRE(n.number >= 0);
            break;
        case ExprKind::X:
        case ExprKind::Y:
        case ExprKind::Z:
            break;
        case ExprKind::Negate:
            arity = 1;
            break;
        case ExprKind::Call: {
            const auto& f = scene::function_info(n.function);
            arity = n.arity;
            REQUIRE(arity >= f.min_args);
            REQUIRE(arity <= f.max_args);
            break;
        }
        default:
            arity = 2;
        }
        REQUIRE(n.arity == arity);
        for (int k = 0; k < scene::kMaxArgs; ++k) {
            const int a = n.args[std::size_t(k)];
            if (k >= arity) {
                REQUIRE(a == -1);
                continue;
            }
            REQUIRE(a >= 0);
            REQUIRE(a < int(i));
            ++parents[std::size_t(a)];
        }
        REQUIRE(n.column >= 1);
        REQUIRE(n.column <= n.token_column);
        REQUIRE(n.token_column <= int(text.size()));
    }
    for (std::size_t i = 0; i + 1 < e.nodes.size(); ++i) REQUIRE(parents[i] == 1);
    REQUIRE(parents.back() == 0);
}

// `start` followed by n copies of s.
std::string repeat(const std::string& s, int n, std::string start = "") {
    std::string out = std::move(start);
    for (int i = 0; i < n; ++i) out += s;
    return out;
}

} // namespace

TEST_CASE("parser: precedence and associativity") {
    CHECK(canonical("1-2-3") == "((1-2)-3)");
    CHECK(canonical("8/4/2") == "((8/4)/2)");
    CHECK(canonical("2^3^2") == "(2^(3^2))");
    CHECK(canonical("-x^2") == "(-(x^2))");
    CHECK(canonical("2^-1") == "(2^(-1))");
    CHECK(canonical("-2^-x^2") == "(-(2^(-(x^2))))");
    CHECK(canonical("(-x)^2") == "((-x)^2)");
    CHECK(canonical("1+2*3") == "(1+(2*3))");
    CHECK(canonical("(1+2)*3") == "((1+2)*3)");
    CHECK(canonical("1*2+3*4-5/6") == "(((1*2)+(3*4))-(5/6))");
    CHECK(canonical("-x*y") == "((-x)*y)");
    CHECK(canonical("x*-y") == "(x*(-y))");
    CHECK(canonical("--x") == "(-(-x))");
    CHECK(canonical("x - -y") == "(x-(-y))");
    CHECK(canonical("x^y*z") == "((x^y)*z)");
    CHECK(canonical("x*y^z") == "(x*(y^z))");
    CHECK(canonical("2^(x+1)") == "(2^(x+1))");
    CHECK(canonical("((x))") == "x");
    CHECK(canonical(" \tx\t+ 1 ") == "(x+1)");
    CHECK(canonical("max(x,1)+min(-y , z)") == "(max(x, 1)+min((-y), z))");
    CHECK(canonical("sin(x)^2") == "(sin(x)^2)");
}

TEST_CASE("parser: numbers are decimal, rounded once to float") {
    CHECK(canonical("1") == "1");
    CHECK(canonical("1.5") == "1.5");
    CHECK(canonical(".5") == "0.5");
    CHECK(canonical("1e-3") == "0.001");
    CHECK(canonical("1E3") == "1000");
    CHECK(canonical("2.5e+2") == "250");
    CHECK(canonical("007") == "7");
    CHECK(canonical("0.1") == "0.1");
    CHECK(canonical("3.4028235e38") == "3.4028235e+38");
    CHECK(canonical("1e-50") == "0"); // too small for a float: 0, as in the scene file
    CHECK(canonical("0.000000000000000000000000000000000000000000000000001") == "0");
    CHECK(canonical("1e-99999999999999999999") == "0");
    const auto e = scene::parse_expression("-1");
    REQUIRE(e.nodes.size() == 2);
    CHECK(e.nodes[0].kind == ExprKind::Number);
    CHECK(e.nodes[0].number == 1.0f); // a negative literal is Negate of a Number
    CHECK(e.nodes[1].kind == ExprKind::Negate);
}

TEST_CASE("parser: each node keeps where its text starts and where its own token is") {
    const auto e = scene::parse_expression("(x + y) * 2 - -sin(z)");
    // Postfix: x y + 2 * z sin - -
    REQUIRE(e.nodes.size() == 9);
    const std::vector<ExprKind> kinds = {ExprKind::X,      ExprKind::Y,        ExprKind::Add,
                                         ExprKind::Number, ExprKind::Multiply, ExprKind::Z,
                                         ExprKind::Call,   ExprKind::Negate,   ExprKind::Subtract};
    const std::vector<int> columns = {2, 6, 2, 11, 1, 20, 16, 15, 1};
    const std::vector<int> tokens = {2, 6, 4, 11, 9, 20, 16, 15, 13};
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        CAPTURE(i);
        CHECK(e.nodes[i].kind == kinds[i]);
        CHECK(e.nodes[i].column == columns[i]);
        CHECK(e.nodes[i].token_column == tokens[i]);
    }
    CHECK(e.nodes[6].function == scene::Function::Sin);
    CHECK(e.root() == 8);
}

TEST_CASE("parser: every function accepts its argument counts and refuses the others") {
    for (const scene::FunctionInfo& f : scene::function_table()) {
        for (int count = 0; count <= scene::kMaxArgs + 1; ++count) {
            std::string text = std::string(f.name) + "(";
            for (int k = 0; k < count; ++k) text += (k ? ", " : "") + std::string("x");
            text += ")";
            CAPTURE(text);
            if (count >= f.min_args && count <= f.max_args) {
                const auto e = scene::parse_expression(text);
                REQUIRE(e.nodes.size() == std::size_t(count) + 1);
                CHECK(e.nodes.back().kind == ExprKind::Call);
                CHECK(e.nodes.back().function == f.function);
                CHECK(e.nodes.back().arity == count);
                CHECK(scene::to_string(e) == text);
            } else {
                const Refusal r = refusal(std::string("1 + ").append(text));
                CHECK(r.column == 5);
                CHECK_THAT(r.message, Contains(std::string("'").append(f.name) + "' takes "));
                CHECK_THAT(r.message, Contains(", got " + std::to_string(count)));
            }
        }
    }
    CHECK(refusal("clamp(x, 1)").message == "'clamp' takes 3 arguments, got 2");
    CHECK(refusal("length(x)").message == "'length' takes 2 or 3 arguments, got 1");
    CHECK(refusal("max(x, y, z)").message == "'max' takes 2 arguments, got 3");
    CHECK(refusal("sin()").message == "'sin' takes 1 argument, got 0");
}

TEST_CASE("parser: every refusal names its column and what was expected") {
    struct Case {
        const char* text;
        int column;
        const char* message;
    };
    const char* const operand = "expected a number, x, y, z, a function call, '(' or '-', found ";
    const std::vector<Case> cases = {
        // unexpected characters: printable ones quoted, others by their byte
        {"x + #", 5, "unexpected character '#'"},
        {"x\n", 2, "unexpected byte 0x0A"},
        {"1 + \xc3\xa9", 5, "unexpected byte 0xC3"},
        {"x = 1", 3, "unexpected character '='"},
        // unexpected end
        {"1 +", 4, nullptr},
        {"-", 2, nullptr},
        {"2^", 3, nullptr},
        {"sin(", 5, nullptr},
        // an operand expected, something else found
        {"*x", 1, nullptr},
        {"+x", 1, nullptr},
        {"()", 2, nullptr},
        // missing ')'
        {"(1 + 2", 7, "expected ')' to close the '(' at column 1, found the end of the expression"},
        {"2*((x)", 7, "expected ')' to close the '(' at column 3, found the end of the expression"},
        {"(x y)", 4, "expected ')' to close the '(' at column 1, found 'y'"},
        {"sin(x", 6,
         "expected ',' or ')' after argument 1 of 'sin', found the end of the expression"},
        {"max(x 2)", 7, "expected ',' or ')' after argument 1 of 'max', found the number 2"},
        // unknown names
        {"1 + foo", 5,
         "unknown name 'foo': the variables are x, y and z, and the functions are listed in "
         "scenes/README.md"},
        {"X", 1, nullptr},
        {"pi*x", 1, nullptr},
        // a function name without '('
        {"sin x", 5, "expected '(' after the function name 'sin', found 'x'"},
        {"2*abs", 6, "expected '(' after the function name 'abs', found the end of the expression"},
        // empty arguments
        {"max(1,)", 7, "empty argument 2 of 'max': expected an expression, found ')'"},
        {"max(,1)", 5, "empty argument 1 of 'max': expected an expression, found ','"},
        {"clamp(x,,1)", 9, "empty argument 2 of 'clamp': expected an expression, found ','"},
        // trailing input after a complete expression
        {"1 2", 3,
         "expected an operator (+ - * / ^) or the end of the expression, found the number 2"},
        {"x)", 2, "expected an operator (+ - * / ^) or the end of the expression, found ')'"},
        {"x(1)", 2, "expected an operator (+ - * / ^) or the end of the expression, found '('"},
        {"1,2", 2, "expected an operator (+ - * / ^) or the end of the expression, found ','"},
        {"2x", 2, "expected an operator (+ - * / ^) or the end of the expression, found 'x'"},
        // empty expressions
        {"", 1, "empty expression"},
        {" \t ", 1, "empty expression"},
        // numbers
        {"1e39", 1, "the number 1e39 is beyond the float range (the largest is 3.4028235e38)"},
        {"x*3.4028236e38", 3, nullptr},
        {"1e99999999999999999999", 1, nullptr},
        {"1.", 3,
         "expected a digit after the '.' of the number '1.', found the end of the expression"},
        {".", 2,
         "expected a digit after the '.' of the number '.', found the end of the expression"},
        {"1.e5", 3, "expected a digit after the '.' of the number '1.', found 'e'"},
        {"1e+", 4,
         "expected a digit in the exponent of the number '1e+', found the end of the expression"},
        {"2ex", 3, "expected a digit in the exponent of the number '2e', found 'x'"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const Refusal r = refusal(c.text);
        CHECK(r.column == c.column);
        if (c.message) CHECK(r.message == c.message);
    }
    CHECK(refusal("1 +").message == std::string(operand) + "the end of the expression");
    CHECK(refusal("*x").message == std::string(operand) + "'*'");
    CHECK(refusal("()").message == std::string(operand) + "')'");
    CHECK_THAT(refusal("x*3.4028236e38").message, Contains("3.4028236e38 is beyond the float"));
    CHECK_THAT(refusal("X").message, Contains("unknown name 'X'"));
    // Long names and numbers are cut short in messages.
    const Refusal r = refusal(std::string(100, 'q'));
    CHECK_THAT(r.message, Contains("unknown name '" + std::string(32, 'q') + "...'"));
}

TEST_CASE("parser: nesting deeper than the limits is refused, not a stack overflow") {
    const int depth = scene::kMaxExpressionDepth;     // of the tree: operators and calls
    const int nesting = scene::kMaxExpressionNesting; // of the parser: (, calls, -, ^
    REQUIRE(nesting == 2 * depth);
    const std::string too_deep = "the expression is deeper than 256 levels of operators and calls";
    // The tree: x is one level, each operator and call one more.
    CHECK_NOTHROW(scene::parse_expression(repeat("+x", depth - 1, "x")));
    Refusal r = refusal(repeat("+x", depth, "x"));
    CHECK(r.column == 2 * depth); // the '+' that would be level 257
    CHECK(r.message == too_deep);
    CHECK_NOTHROW(scene::parse_expression(repeat("-", depth - 1) + "x"));
    r = refusal(repeat("-", depth) + "x");
    CHECK(r.column == 1); // found on the way back up: the outermost '-' is level 257
    CHECK(r.message == too_deep);
    CHECK_NOTHROW(scene::parse_expression(repeat(")", depth - 1, repeat("sin(", depth - 1) + "x")));
    CHECK(refusal(repeat(")", depth, repeat("sin(", depth) + "x")).message == too_deep);
    // Parentheses are no level of the tree, but steps of the parser's recursion.
    CHECK(canonical(repeat(")", nesting, repeat("(", nesting) + "x")) == "x");
    r = refusal(repeat(")", nesting + 1, repeat("(", nesting + 1) + "x"));
    CHECK(r.column == nesting + 1);
    CHECK(r.message == "parentheses, calls, '-' and '^' nest deeper than 512 levels");
    // Hostile input is refused on the way down, long before the stack runs out.
    CHECK(refusal(repeat("(", 100000) + "x").column == nesting + 1);
    CHECK(refusal(repeat("-", 100000) + "x").column == nesting + 1);
    CHECK(refusal(repeat("sin(", 100000)).column == 4 * nesting + 1);
    CHECK(refusal(repeat("^x", 100000, "x")).column == 2 * (nesting + 1));
    CHECK(refusal(repeat("-(", 100000)).column == nesting + 1);
    // The canonical form of the deepest trees reads back: to_string adds at most two steps of
    // nesting per level of the tree.
    for (const std::string& text :
         {repeat("+x", depth - 1, "x"), repeat(")", depth - 1, repeat("x+(", depth - 1) + "x"),
          repeat("-", depth - 1) + "x", repeat("^x", depth - 1, "x"),
          repeat("2^-", depth / 2 - 1) + "x"}) {
        const auto e = scene::parse_expression(text);
        CHECK(scene::same_tree(scene::parse_expression(scene::to_string(e)), e));
    }
}

TEST_CASE("parser: the issue's examples round-trip through the canonical form") {
    const std::vector<std::string> examples = {
        // torus in the xz plane: major radius 1, minor 0.25
        "length(length(x, z) - 1, y) - 0.25",
        // box of half extents 0.4, 0.3, 0.2 with its edges rounded by 0.1
        "length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0))"
        " + min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0) - 0.1",
        // gyroid shell, cut to the unit ball
        "max(abs(sin(6*x)*cos(6*y) + sin(6*y)*cos(6*z) + sin(6*z)*cos(6*x))/12 - 0.02,"
        " length(x, y, z) - 1)",
        // capsule from (0, -0.5, 0) to (0, 0.5, 0), radius 0.3
        "length(x, y - clamp(y, -0.5, 0.5), z) - 0.3",
        // the issue's displaced sphere
        "sqrt(x*x + y*y + z*z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)",
        // a Perlin-displaced sphere, with every spelling of a number and ^
        "(x^2 + y^2 + z^2)^.5 - 1.0 + 2.5e-2*noise(4*x, 4*y, 4E0*z)",
    };
    for (const std::string& text : examples) {
        CAPTURE(text);
        const auto e = scene::parse_expression(text);
        check_well_formed(e, text);
        const std::string printed = scene::to_string(e);
        CAPTURE(printed);
        const auto again = scene::parse_expression(printed);
        CHECK(scene::same_tree(again, e));
        CHECK(scene::to_string(again) == printed);
    }
    CHECK(canonical(examples[3]) == "(length(x, (y-clamp(y, (-0.5), 0.5)), z)-0.3)");
}

TEST_CASE("parser: random bytes and token soups parse or throw ExpressionError, nothing else") {
    std::mt19937 rng(16);
    auto pick = [&](std::size_t n) { return std::size_t(rng() % n); };
    int parsed = 0;
    int refused = 0;
    // Anything else thrown (or a crash) fails the case.
    auto attempt = [&](const std::string& text) {
        CAPTURE(text);
        try {
            const auto e = scene::parse_expression(text);
            check_well_formed(e, text);
            REQUIRE(scene::same_tree(scene::parse_expression(scene::to_string(e)), e));
            ++parsed;
        } catch (const scene::ExpressionError& err) {
            REQUIRE(err.column() >= 1);
            REQUIRE(err.column() <= int(text.size()) + 1);
            REQUIRE_FALSE(err.message().empty());
            ++refused;
        }
    };
    const std::string bytes = "xyz0123456789.eE+-*/^(),  \tsinmaxlength_#";
    for (int i = 0; i < 20000; ++i) {
        std::string text(pick(24), ' ');
        for (char& c : text) c = i % 2 ? char(rng()) : bytes[pick(bytes.size())];
        attempt(text);
    }
    const std::vector<std::string> tokens = {
        "x",    "y",      "z",      "1",       ".5",  "1e3", "2.5e-1", "1e40", "+",
        "-",    "*",      "/",      "^",       "(",   ")",   ",",      " ",    "sin(",
        "max(", "clamp(", "noise(", "length(", "abs", "foo", "#",      "mix(", "atan2("};
    for (int i = 0; i < 20000; ++i) {
        std::string text;
        for (std::size_t n = 1 + pick(30); n > 0; --n) text += tokens[pick(tokens.size())];
        attempt(text);
    }
    CAPTURE(parsed, refused);
    CHECK(parsed > 100); // the soups reach the tree, not only the first error
    CHECK(refused > 1000);
}

TEST_CASE("parser: scenes/README.md documents every function, and its examples parse") {
    std::ifstream in(std::string(test::kSourceDir) + "/scenes/README.md");
    REQUIRE(in);
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string readme = buf.str();
    const auto begin = readme.find("## Expression language");
    const auto end = readme.find("\n## ", begin + 1);
    REQUIRE(begin != std::string::npos);
    const std::string section = readme.substr(begin, end - begin);
    for (const scene::FunctionInfo& f : scene::function_table()) {
        const std::string call = std::string(f.name) + "(";
        CHECK_THAT(section,
                   Contains(std::string("| `") + call) || Contains(std::string(", `") + call));
    }
    // Every row of the examples table: "| what | `expression` |".
    const auto examples = section.find("### Examples");
    std::istringstream rows(section.substr(examples, section.find("###", examples + 1) - examples));
    int parsed = 0;
    for (std::string row; std::getline(rows, row);) {
        const auto open = row.find("| `");
        if (open == std::string::npos || row.rfind("` |") == std::string::npos) continue;
        const std::string text = row.substr(open + 3, row.rfind("` |") - open - 3);
        CAPTURE(text);
        CHECK_NOTHROW(scene::parse_expression(text));
        ++parsed;
    }
    CHECK(parsed == 5);
}
