#include "scenes/expression_parser.h"

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace scene {

ExpressionError::ExpressionError(int column, const std::string& message)
    : std::runtime_error("column " + std::to_string(column) + ": " + message), column_(column),
      message_(message) {}

namespace {

bool is_digit(char c) {
    return c >= '0' && c <= '9';
}
bool is_name_start(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool is_name_char(char c) {
    return is_name_start(c) || is_digit(c);
}

// s in single quotes. (Not "'" + s + "'": GCC 12 warns falsely about that, -Wrestrict.)
std::string quote(std::string_view s) {
    std::string q(1, '\'');
    q.append(s);
    return q += '\'';
}

// A byte of the text for a message: printable ASCII quoted, anything else by its code.
std::string show_byte(char c) {
    if (c > ' ' && c < 0x7f) return quote(std::string_view(&c, 1));
    char buf[16];
    std::snprintf(buf, sizeof buf, "byte 0x%02X", unsigned(static_cast<unsigned char>(c)));
    return buf;
}

// Token text for a message, cut short so that the message stays one line (tokens are ASCII).
std::string clip(std::string_view s) {
    return s.size() <= 32 ? std::string(s) : std::string(s.substr(0, 32)) + "...";
}

// For a literal that from_chars found out of float range: whether it is >= 1 (an overflow)
// rather than < 1 (an underflow, which rounds to 0). Its first significant digit has decimal
// position m (123 has m = 3, 0.001 has m = -2): the value is >= 1 when m + exponent >= 1.
bool at_least_one(std::string_view s) {
    std::size_t k = 0;
    long m = 0;
    bool significant = false;
    for (; k < s.size() && is_digit(s[k]); ++k) {
        if (s[k] != '0') significant = true;
        if (significant) ++m;
    }
    if (k < s.size() && s[k] == '.') {
        for (++k; k < s.size() && is_digit(s[k]); ++k) {
            if (!significant && s[k] == '0') --m;
            if (s[k] != '0') significant = true;
        }
    }
    long exponent = 0;
    bool negative = false;
    if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
        ++k;
        if (k < s.size() && (s[k] == '+' || s[k] == '-')) negative = s[k++] == '-';
        for (; k < s.size(); ++k) exponent = std::min(exponent * 10 + (s[k] - '0'), 1000000L);
    }
    return significant && m + (negative ? -exponent : exponent) >= 1;
}

enum class Tok { Number, Name, Plus, Minus, Star, Slash, Caret, Open, Close, Comma, End };

struct Token {
    Tok kind = Tok::End;
    std::size_t begin = 0; // byte offsets in the text
    std::size_t end = 0;
};

// A parsed operand: its node, where its text starts (an opening parenthesis included) and its
// depth in the tree (expression_parser.h).
struct Operand {
    int node;
    int start;
    int depth;
};

const char* const kOperand = "a number, x, y, z, a function call, '(' or '-'";

// Lexes on demand, one token ahead, so that the leftmost fault is the one reported.
class Parser {
public:
    explicit Parser(const std::string& text) : text_(text) { next(); }

    Expression run() {
        if (tok_.kind == Tok::End) fail(1, "empty expression");
        sum();
        if (tok_.kind != Tok::End)
            fail(column(),
                 "expected an operator (+ - * / ^) or the end of the expression, found " + found());
        return std::move(expr_);
    }

private:
    // One step of the parser's recursion, refused beyond kMaxExpressionNesting.
    class Level {
    public:
        Level(Parser& p, int column) : p_(p) {
            if (++p_.level_ > kMaxExpressionNesting)
                p_.fail(column, "parentheses, calls, '-' and '^' nest deeper than " +
                                    std::to_string(kMaxExpressionNesting) + " levels");
        }
        ~Level() { --p_.level_; }
        Level(const Level&) = delete;
        Level& operator=(const Level&) = delete;

    private:
        Parser& p_;
    };

    [[noreturn]] void fail(int column, const std::string& message) const {
        throw ExpressionError(column, message);
    }

    int column() const { return int(tok_.begin) + 1; }
    std::string_view token_text() const {
        return std::string_view(text_).substr(tok_.begin, tok_.end - tok_.begin);
    }
    // The current token, for "found ..." in messages.
    std::string found() const {
        switch (tok_.kind) {
        case Tok::End:
            return "the end of the expression";
        case Tok::Number:
            return "the number " + clip(token_text());
        default:
            return quote(clip(token_text()));
        }
    }
    std::string found_byte(std::size_t i) const {
        return i < text_.size() ? show_byte(text_[i]) : "the end of the expression";
    }

    void next() {
        std::size_t i = tok_.end;
        while (i < text_.size() && (text_[i] == ' ' || text_[i] == '\t')) ++i;
        tok_ = {Tok::End, i, i};
        if (i == text_.size()) return;
        const char c = text_[i];
        if (is_digit(c) || c == '.') {
            tok_ = {Tok::Number, i, scan_number(i)};
            return;
        }
        if (is_name_start(c)) {
            std::size_t j = i + 1;
            while (j < text_.size() && is_name_char(text_[j])) ++j;
            tok_ = {Tok::Name, i, j};
            return;
        }
        static constexpr std::pair<char, Tok> kSingle[] = {
            {'+', Tok::Plus},  {'-', Tok::Minus}, {'*', Tok::Star},  {'/', Tok::Slash},
            {'^', Tok::Caret}, {'(', Tok::Open},  {')', Tok::Close}, {',', Tok::Comma}};
        for (auto [symbol, kind] : kSingle)
            if (c == symbol) {
                tok_ = {kind, i, i + 1};
                return;
            }
        fail(int(i) + 1,
             "unexpected " + std::string(c > ' ' && c < 0x7f ? "character " : "") + show_byte(c));
    }

    // The end of the number starting at i: digits ["." digits] [e [+-] digits], or "." digits.
    std::size_t scan_number(std::size_t i) const {
        std::size_t j = i;
        auto digits = [&] {
            while (j < text_.size() && is_digit(text_[j])) ++j;
        };
        auto require_digit = [&](const char* what) {
            if (j < text_.size() && is_digit(text_[j])) return;
            fail(int(j) + 1, std::string("expected a digit ") + what + " the number '" +
                                 clip(std::string_view(text_).substr(i, j - i)) + "', found " +
                                 found_byte(j));
        };
        digits();
        if (j < text_.size() && text_[j] == '.') {
            ++j;
            require_digit("after the '.' of");
            digits();
        }
        if (j < text_.size() && (text_[j] == 'e' || text_[j] == 'E')) {
            ++j;
            if (j < text_.size() && (text_[j] == '+' || text_[j] == '-')) ++j;
            require_digit("in the exponent of");
            digits();
        }
        return j;
    }

    // The current Number token's value, rounded once to float.
    float number_value() const {
        const std::string_view s = token_text();
        float value = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (ec == std::errc::result_out_of_range) {
            if (at_least_one(s))
                fail(column(), "the number " + clip(s) +
                                   " is beyond the float range (the largest is 3.4028235e38)");
            return 0; // too small for a float, as 1e-50 in a scene file
        }
        if (ec != std::errc() || end != s.data() + s.size())
            fail(column(), "unreadable number " + clip(s)); // scan_number's syntax is from_chars'
        return value;
    }

    Operand make(ExprNode n, int depth) {
        if (depth > kMaxExpressionDepth)
            fail(n.token_column, "the expression is deeper than " +
                                     std::to_string(kMaxExpressionDepth) +
                                     " levels of operators and calls");
        expr_.nodes.push_back(n);
        return {expr_.root(), n.column, depth};
    }
    Operand leaf(ExprKind kind, float number = 0) {
        ExprNode n;
        n.kind = kind;
        n.number = number;
        n.column = n.token_column = column();
        next();
        return make(n, 1);
    }
    Operand binary(ExprKind kind, Operand left, Operand right, int op_column) {
        ExprNode n;
        n.kind = kind;
        n.arity = 2;
        n.args = {left.node, right.node, -1};
        n.column = left.start;
        n.token_column = op_column;
        return make(n, std::max(left.depth, right.depth) + 1);
    }

    Operand sum() {
        Operand left = product();
        while (tok_.kind == Tok::Plus || tok_.kind == Tok::Minus) {
            const ExprKind kind = tok_.kind == Tok::Plus ? ExprKind::Add : ExprKind::Subtract;
            const int at = column();
            next();
            left = binary(kind, left, product(), at);
        }
        return left;
    }

    Operand product() {
        Operand left = unary();
        while (tok_.kind == Tok::Star || tok_.kind == Tok::Slash) {
            const ExprKind kind = tok_.kind == Tok::Star ? ExprKind::Multiply : ExprKind::Divide;
            const int at = column();
            next();
            left = binary(kind, left, unary(), at);
        }
        return left;
    }

    Operand unary() {
        if (tok_.kind != Tok::Minus) return power();
        const int at = column();
        Level level(*this, at);
        next();
        const Operand operand = unary();
        ExprNode n;
        n.kind = ExprKind::Negate;
        n.arity = 1;
        n.args[0] = operand.node;
        n.column = n.token_column = at;
        return make(n, operand.depth + 1);
    }

    Operand power() {
        const Operand base = atom();
        if (tok_.kind != Tok::Caret) return base;
        const int at = column();
        Level level(*this, at);
        next();
        return binary(ExprKind::Power, base, unary(), at);
    }

    Operand atom() {
        switch (tok_.kind) {
        case Tok::Number:
            return leaf(ExprKind::Number, number_value());
        case Tok::Name:
            return name();
        case Tok::Open: {
            const int at = column();
            Level level(*this, at);
            next();
            const Operand inner = sum();
            if (tok_.kind != Tok::Close)
                fail(column(), "expected ')' to close the '(' at column " + std::to_string(at) +
                                   ", found " + found());
            next();
            return {inner.node, at, inner.depth};
        }
        default:
            fail(column(), std::string("expected ") + kOperand + ", found " + found());
        }
    }

    // A variable or a call.
    Operand name() {
        const std::string_view word = token_text();
        if (word == "x") return leaf(ExprKind::X);
        if (word == "y") return leaf(ExprKind::Y);
        if (word == "z") return leaf(ExprKind::Z);
        const int at = column();
        const FunctionInfo* f = find_function(word);
        if (!f)
            fail(at, "unknown name " + quote(clip(word)) +
                         ": the variables are x, y and z, and the functions are listed in "
                         "scenes/README.md");
        const std::string quoted = quote(f->name);
        next();
        if (tok_.kind != Tok::Open)
            fail(column(), "expected '(' after the function name " + quoted + ", found " + found());
        Level level(*this, at);
        next();
        std::vector<Operand> args;
        if (tok_.kind != Tok::Close) { // "f()" has no argument
            for (;;) {
                const std::string nth =
                    "argument " + std::to_string(args.size() + 1) + " of " + quoted;
                if (tok_.kind == Tok::Comma || tok_.kind == Tok::Close)
                    fail(column(), "empty " + nth + ": expected an expression, found " + found());
                args.push_back(sum());
                if (tok_.kind == Tok::Close) break;
                if (tok_.kind != Tok::Comma)
                    fail(column(), "expected ',' or ')' after " + nth + ", found " + found());
                next();
            }
        }
        next(); // ')'
        const int count = int(args.size());
        if (count < f->min_args || count > f->max_args)
            fail(at, quoted + " takes " + allowed_counts(*f) + ", got " + std::to_string(count));
        ExprNode n;
        n.kind = ExprKind::Call;
        n.function = f->function;
        n.arity = std::uint8_t(count);
        int depth = 0;
        for (int k = 0; k < count; ++k) {
            n.args[std::size_t(k)] = args[std::size_t(k)].node;
            depth = std::max(depth, args[std::size_t(k)].depth);
        }
        n.column = n.token_column = at;
        return make(n, depth + 1);
    }

    static std::string allowed_counts(const FunctionInfo& f) {
        std::string s = std::to_string(f.min_args);
        for (int k = f.min_args + 1; k <= f.max_args; ++k)
            s += (k == f.max_args ? " or " : ", ") + std::to_string(k);
        return s + (f.max_args == 1 ? " argument" : " arguments");
    }

    const std::string& text_;
    Token tok_;
    int level_ = 0;
    Expression expr_;
};

} // namespace

Expression parse_expression(const std::string& text) {
    return Parser(text).run();
}

} // namespace scene
