#include "reference/povray/expression_writer.h"

#include "reference/povray/sdl_format.h"
#include "reference/povray/unsupported.h"

#include <cfloat>
#include <utility>
#include <vector>

namespace reference::povray {
namespace {

const char* const kHelpers =
    R"(// Helpers of the function surfaces' expressions (expression_writer.h).
#declare ML_XFract = function(a) { a - floor(a) }
#declare ML_XMod = function(a, b) { a - b * floor(a / b) }
#declare ML_XSign = function(a) { select(a, -1, 0) + select(-a, 1, 0) }
#declare ML_XMix = function(a, b, w) { a + (b - a) * w }
#declare ML_XHermite = function(h) { h * h * (3 - 2 * h) }
#declare ML_XSmoothstep = function(e0, e1, a) { ML_XHermite(-max(-max((a - e0) / (e1 - e0), 0), -1)) }
#declare ML_XLength2 = function(a, b) { sqrt(a * a + b * b) }
#declare ML_XLength3 = function(a, b, c) { sqrt(a * a + b * b + c * c) }
)";

// glm::min(a, b), NaN operands included (expression_writer.h), in parentheses.
std::string min_of(const std::string& a, const std::string& b) {
    return "(-max(-" + a + ", -" + b + "))";
}
// glm::clamp(v, lo, hi) = min(max(v, lo), hi).
std::string clamp_of(const std::string& v, const std::string& lo, const std::string& hi) {
    return min_of("max(" + v + ", " + lo + ")", hi);
}

std::string call(const scene::ExprNode& n, std::string* a, const std::string& path) {
    using F = scene::Function;
    switch (n.function) {
    case F::Sqrt:
        return "sqrt(max(" + a[0] + ", 0))";
    case F::Abs:
        return "abs(" + a[0] + ")";
    case F::Min:
        return min_of(a[0], a[1]);
    case F::Max:
        return "max(" + a[0] + ", " + a[1] + ")";
    case F::Clamp:
        return clamp_of(a[0], a[1], a[2]);
    case F::Mix:
        return "ML_XMix(" + a[0] + ", " + a[1] + ", " + a[2] + ")";
    case F::Sin:
        return "sin(" + a[0] + ")";
    case F::Cos:
        return "cos(" + a[0] + ")";
    case F::Tan:
        return "tan(" + a[0] + ")";
    case F::Asin:
        return "asin(" + clamp_of(a[0], "-1", "1") + ")";
    case F::Acos:
        return "acos(" + clamp_of(a[0], "-1", "1") + ")";
    case F::Atan:
        return "atan(" + a[0] + ")";
    case F::Atan2:
        return "atan2(" + a[0] + ", " + a[1] + ")";
    case F::Exp:
        return "exp(" + a[0] + ")";
    case F::Log:
        return "ln(max(" + a[0] + ", " + num(double(FLT_MIN)) + "))";
    case F::Pow:
        return "pow(" + a[0] + ", " + a[1] + ")";
    case F::Floor:
        return "floor(" + a[0] + ")";
    case F::Fract:
        return "ML_XFract(" + a[0] + ")";
    case F::Mod:
        return "ML_XMod(" + a[0] + ", " + a[1] + ")";
    case F::Sign:
        return "ML_XSign(" + a[0] + ")";
    case F::Step: // step(edge, x): x - edge < 0 exactly where x < edge
        return "select(" + a[1] + " - " + a[0] + ", 0, 1)";
    case F::Smoothstep:
        return "ML_XSmoothstep(" + a[0] + ", " + a[1] + ", " + a[2] + ")";
    case F::Length:
        return n.arity == 2 ? "ML_XLength2(" + a[0] + ", " + a[1] + ")"
                            : "ML_XLength3(" + a[0] + ", " + a[1] + ", " + a[2] + ")";
    case F::Noise:
        break;
    }
    throw Unsupported(path + ": sdf column " + std::to_string(n.column) + ": " +
                      std::string(scene::function_info(n.function).name) +
                      "(x, y, z) has no POV-Ray counterpart (it is the scene's Perlin noise; "
                      "POV-Ray's f_noise3d is a different noise)");
}

// One node's text from its operands' texts a.
std::string node(const scene::ExprNode& n, std::string* a, const std::string& path) {
    const auto binary = [&](const char* op) { return "(" + a[0] + op + a[1] + ")"; };
    switch (n.kind) {
    case scene::ExprKind::Number:
        return num(double(n.number));
    case scene::ExprKind::X:
        return "x";
    case scene::ExprKind::Y:
        return "y";
    case scene::ExprKind::Z:
        return "z";
    case scene::ExprKind::Negate:
        return "(-" + a[0] + ")";
    case scene::ExprKind::Add:
        return binary(" + ");
    case scene::ExprKind::Subtract:
        return binary(" - ");
    case scene::ExprKind::Multiply:
        return binary(" * ");
    case scene::ExprKind::Divide:
        return binary(" / ");
    case scene::ExprKind::Power:
        return "pow(" + a[0] + ", " + a[1] + ")";
    case scene::ExprKind::Call:
        break;
    }
    return call(n, a, path);
}

} // namespace

std::string_view expression_helpers() {
    return kHelpers;
}

std::string expression_body(const scene::Expression& e, const std::string& path) {
    if (e.nodes.empty()) throw Unsupported(path + ": the sdf is empty");
    std::vector<std::string> text(e.nodes.size()); // each node's, moved into its one parent
    for (size_t i = 0; i < e.nodes.size(); ++i) {
        const scene::ExprNode& n = e.nodes[i];
        std::string a[scene::kMaxArgs];
        for (int j = 0; j < n.arity; ++j) a[j] = std::move(text[size_t(n.args[size_t(j)])]);
        text[i] = node(n, a, path);
    }
    return std::move(text.back());
}

} // namespace reference::povray
