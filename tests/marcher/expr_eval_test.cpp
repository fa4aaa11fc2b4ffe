// marcher/expr_compile.h and marcher/expr_eval.h: expressions lowered to postfix code and
// evaluated in float and Dual.
//
// The truth is independent of the code under test: a double-precision evaluator of the
// syntax tree written here from the semantics in marcher/expr_code.h (with its own Perlin
// noise, from noise.h's documented formula over the same permutation), its central
// differences for gradients, closed forms of the examples, and the built-in primitives.
#include "marcher/compiled_program.h"
#include "marcher/eval_gradient.h"
#include "marcher/expr_compile.h"
#include "marcher/expr_eval.h"
#include "marcher/sdf.h"
#include "scenes/expression_parser.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using glm::dvec3;
using glm::vec3;
using marcher::Dual;
using marcher::ExprOp;

namespace {

const marcher::PerlinTable kTable = marcher::make_perlin_table(0);

// ---------------------------------------------------------------------------------------------
// The double-precision truth

double fade(double t) {
    return t * t * t * (t * (t * 6 - 15) + 10);
}

// Improved noise as noise.h documents it: trilinear interpolation with quintic weights of
// g_c . (f - c), the gradient picked by the low 4 bits of the corner's hash.
double perlin_ref(dvec3 p) {
    static const int g[16][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0},
                                 {1, 0, 1}, {-1, 0, 1}, {1, 0, -1}, {-1, 0, -1},
                                 {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1},
                                 {1, 1, 0}, {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};
    const dvec3 fl = glm::floor(p), f = p - fl;
    const int cell[3] = {int(fl.x) & 255, int(fl.y) & 255, int(fl.z) & 255};
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
        const int o[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
        const int h =
            kTable
                .perm[kTable.perm[kTable.perm[cell[0] + o[0]] + cell[1] + o[1]] + cell[2] + o[2]] &
            15;
        double w = 1, dotp = 0;
        for (int a = 0; a < 3; ++a) {
            w *= o[a] ? fade(f[a]) : 1 - fade(f[a]);
            dotp += g[h][a] * (f[a] - o[a]);
        }
        sum += w * dotp;
    }
    return sum;
}

double apply_ref(const scene::ExprNode& n, const double* a) {
    using F = scene::Function;
    using K = scene::ExprKind;
    switch (n.kind) {
    case K::Number:
        return n.number;
    case K::Negate:
        return -a[0];
    case K::Add:
        return a[0] + a[1];
    case K::Subtract:
        return a[0] - a[1];
    case K::Multiply:
        return a[0] * a[1];
    case K::Divide:
        return a[0] / a[1];
    case K::Power:
        return std::pow(a[0], a[1]);
    default:
        break;
    }
    switch (n.function) {
    case F::Sqrt:
        return std::sqrt(std::max(a[0], 0.0));
    case F::Abs:
        return std::abs(a[0]);
    case F::Min:
        return std::min(a[0], a[1]);
    case F::Max:
        return std::max(a[0], a[1]);
    case F::Clamp:
        return std::min(std::max(a[0], a[1]), a[2]);
    case F::Mix:
        return a[0] + (a[1] - a[0]) * a[2];
    case F::Sin:
        return std::sin(a[0]);
    case F::Cos:
        return std::cos(a[0]);
    case F::Tan:
        return std::tan(a[0]);
    case F::Asin:
        return std::asin(std::clamp(a[0], -1.0, 1.0));
    case F::Acos:
        return std::acos(std::clamp(a[0], -1.0, 1.0));
    case F::Atan:
        return std::atan(a[0]);
    case F::Atan2:
        return std::atan2(a[0], a[1]);
    case F::Exp:
        return std::exp(a[0]);
    case F::Log:
        return std::log(std::max(a[0], double(FLT_MIN)));
    case F::Pow:
        return std::pow(a[0], a[1]);
    case F::Floor:
        return std::floor(a[0]);
    case F::Fract:
        return a[0] - std::floor(a[0]);
    case F::Mod:
        return a[0] - a[1] * std::floor(a[0] / a[1]);
    case F::Sign:
        return a[0] > 0 ? 1 : (a[0] < 0 ? -1 : 0);
    case F::Step:
        return a[1] < a[0] ? 0 : 1;
    case F::Smoothstep: {
        const double t = std::clamp((a[2] - a[0]) / (a[1] - a[0]), 0.0, 1.0);
        return t * t * (3 - 2 * t);
    }
    case F::Length:
        return std::sqrt(a[0] * a[0] + a[1] * a[1] + (n.arity == 3 ? a[2] * a[2] : 0.0));
    case F::Noise:
        return perlin_ref({a[0], a[1], a[2]});
    }
    return NAN;
}

// The tree's value at p, in double, node by node (operands are earlier nodes).
double eval_ref(const scene::Expression& e, dvec3 p) {
    std::vector<double> v(e.nodes.size());
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        const scene::ExprNode& n = e.nodes[i];
        double a[scene::kMaxArgs] = {0, 0, 0};
        for (int k = 0; k < n.arity; ++k) a[k] = v[n.args[k]];
        v[i] = n.kind == scene::ExprKind::X   ? p.x
               : n.kind == scene::ExprKind::Y ? p.y
               : n.kind == scene::ExprKind::Z ? p.z
                                              : apply_ref(n, a);
    }
    return v.back();
}

dvec3 central_difference(const scene::Expression& e, dvec3 p, double h) {
    dvec3 g;
    for (int a = 0; a < 3; ++a) {
        dvec3 lo = p, hi = p;
        lo[a] -= h;
        hi[a] += h;
        g[a] = (eval_ref(e, hi) - eval_ref(e, lo)) / (2 * h);
    }
    return g;
}

// Whether the function jumps or bends near p (a discontinuity, a kink, a steep wall): the
// value moves too far over a tiny step, or central differences at two steps disagree.
bool near_irregularity(const scene::Expression& e, dvec3 p) {
    const double v = eval_ref(e, p);
    for (int a = 0; a < 3; ++a)
        for (double s : {-1e-6, 1e-6}) {
            dvec3 q = p;
            q[a] += s;
            if (!(std::abs(eval_ref(e, q) - v) < 1e-4)) return true;
        }
    const dvec3 g1 = central_difference(e, p, 1e-4), g2 = central_difference(e, p, 2.5e-5);
    return !(glm::length(g1 - g2) < 1e-6 * std::max(1.0, glm::length(g1)));
}

// ---------------------------------------------------------------------------------------------
// The code under test

struct Compiled {
    scene::Expression tree;
    marcher::LoweredExpr code;
};

Compiled compile(const std::string& text, bool fold = true) {
    scene::Expression tree = scene::parse_expression(text);
    marcher::LoweredExpr code = marcher::lower_expression(tree, fold);
    return {std::move(tree), std::move(code)};
}

marcher::ExprCode view(const marcher::LoweredExpr& c) {
    return {0, int(c.code.size()), c.stack_depth};
}

float eval_float(const marcher::LoweredExpr& c, vec3 p) {
    return marcher::expr_eval(c.code.data(), view(c), kTable, p);
}

Dual eval_dual(const marcher::LoweredExpr& c, vec3 p) {
    return marcher::expr_eval(c.code.data(), view(c), kTable, marcher::dual_variable(p));
}

std::uint32_t bits(float f) {
    return std::bit_cast<std::uint32_t>(f);
}

vec3 random_point(std::mt19937& rng, vec3 lo, vec3 hi) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return lo + vec3(u(rng), u(rng), u(rng)) * (hi - lo);
}

constexpr double kUlp = FLT_EPSILON; // one float ulp at magnitude 1

// How a case's error is measured: relative to the result, to the largest of the result and
// the point's coordinates (ops that cancel: a sum's error is relative to its operands), or to
// max(|result|, 1) (functions of bounded range with an absolute accuracy).
enum class Scale { Result, Operands, Unit };

struct OpCase {
    const char* text;
    vec3 lo, hi; // the box of random points
    double ulps;
    Scale scale;
};

// Each op applied to the coordinates directly, so the only float error is the op's own.
const OpCase kOpCases[] = {
    {"-x", vec3(-3), vec3(3), 0, Scale::Result},
    {"x + y", vec3(-3), vec3(3), 0.5, Scale::Operands},
    {"x - y", vec3(-3), vec3(3), 0.5, Scale::Operands},
    {"x * y", vec3(-3), vec3(3), 0.5, Scale::Result},
    {"x / y", vec3(-3, 0.25f, 0), vec3(3, 3, 0), 0.5, Scale::Result},
    {"x ^ y", vec3(0.1f, -3, 0), vec3(3, 3, 0), 2, Scale::Result},
    {"pow(x, y)", vec3(0.1f, -3, 0), vec3(3, 3, 0), 2, Scale::Result},
    {"sqrt(x)", vec3(-1), vec3(4), 0.5, Scale::Result},
    {"abs(x)", vec3(-3), vec3(3), 0, Scale::Result},
    {"min(x, y)", vec3(-3), vec3(3), 0, Scale::Result},
    {"max(x, y)", vec3(-3), vec3(3), 0, Scale::Result},
    {"clamp(x, y, z)", vec3(-2, -1, 0), vec3(2, 0, 1), 0, Scale::Result},
    {"mix(x, y, z)", vec3(-3, -3, -0.5f), vec3(3, 3, 1.5f), 3, Scale::Operands},
    {"sin(x)", vec3(-10), vec3(10), 3, Scale::Unit},
    {"cos(x)", vec3(-10), vec3(10), 3, Scale::Unit},
    {"tan(x)", vec3(-1.2f), vec3(1.2f), 6, Scale::Result},
    {"asin(x)", vec3(-1.5f), vec3(1.5f), 2, Scale::Result},
    {"acos(x)", vec3(-1.5f), vec3(1.5f), 2, Scale::Result},
    {"atan(x)", vec3(-5), vec3(5), 2, Scale::Result},
    {"atan2(y, x)", vec3(-2), vec3(2), 2, Scale::Result},
    {"exp(x)", vec3(-5), vec3(5), 2, Scale::Result},
    {"log(x)", vec3(-0.5f), vec3(5), 2, Scale::Unit},
    {"floor(x)", vec3(-3), vec3(3), 0, Scale::Result},
    {"fract(x)", vec3(-3), vec3(3), 0.5, Scale::Operands},
    {"mod(x, y)", vec3(-3, 0.3f, 0), vec3(3, 2, 0), 2, Scale::Operands},
    {"mod(x, y)", vec3(-3, -2, 0), vec3(3, -0.3f, 0), 2, Scale::Operands},
    {"sign(x)", vec3(-3), vec3(3), 0, Scale::Result},
    {"step(x, y)", vec3(-1), vec3(1), 0, Scale::Result},
    {"smoothstep(-0.5, 0.75, x)", vec3(-1), vec3(1), 6, Scale::Unit},
    {"smoothstep(x, y, z)", vec3(-1, 0.5f, -1.5f), vec3(-0.5f, 1, 1.5f), 12, Scale::Unit},
    {"length(x, y)", vec3(-3), vec3(3), 1.5, Scale::Result},
    {"length(x, y, z)", vec3(-3), vec3(3), 1.5, Scale::Result},
    // About 50 float operations (fade polynomials, eight corners, seven lerps) accumulate.
    {"noise(x, y, z)", vec3(-3), vec3(3), 16, Scale::Unit},
};

double scale_of(Scale s, double want, vec3 p) {
    const double r = std::abs(want);
    switch (s) {
    case Scale::Result:
        return r;
    case Scale::Operands:
        return std::max({r, double(std::abs(p.x)), double(std::abs(p.y)), double(std::abs(p.z))});
    case Scale::Unit:
        return std::max(r, 1.0);
    }
    return r;
}

} // namespace

TEST_CASE("every op evaluates in float to within a few ulps of the double semantics", "[expr]") {
    std::mt19937 rng(16);
    for (const OpCase& oc : kOpCases) {
        const Compiled c = compile(oc.text);
        for (int k = 0; k < 2000; ++k) {
            const vec3 p = random_point(rng, oc.lo, oc.hi);
            const double want = eval_ref(c.tree, dvec3(p));
            const float got = eval_float(c.code, p);
            // Half an ulp of the result is rounding to float, whatever the op.
            const double tol = (oc.ulps + 0.5) * kUlp * scale_of(oc.scale, want, p);
            CAPTURE(oc.text, p.x, p.y, p.z, got, want, tol);
            if (std::isnan(want)) {
                CHECK(std::isnan(got));
                continue;
            }
            // A jump (floor, step, mod) may be crossed by the float operand's rounding only.
            if (std::abs(got - want) > tol && near_irregularity(c.tree, dvec3(p))) continue;
            REQUIRE(std::abs(got - want) <= tol);
        }
    }
}

TEST_CASE("every op's Dual gradient matches central differences of the double semantics",
          "[expr]") {
    std::mt19937 rng(17);
    for (const OpCase& oc : kOpCases) {
        const Compiled c = compile(oc.text);
        int checked = 0;
        for (int k = 0; k < 500; ++k) {
            const vec3 p = random_point(rng, oc.lo, oc.hi);
            const Dual d = eval_dual(c.code, p);
            CAPTURE(oc.text, p.x, p.y, p.z);
            REQUIRE(bits(d.v) == bits(eval_float(c.code, p)));
            if (near_irregularity(c.tree, dvec3(p))) continue;
            const dvec3 want = central_difference(c.tree, dvec3(p), 1e-4);
            CAPTURE(d.g.x, d.g.y, d.g.z, want.x, want.y, want.z);
            REQUIRE(glm::length(dvec3(d.g) - want) <= 1e-5 * std::max(1.0, glm::length(want)));
            ++checked;
        }
        CAPTURE(oc.text);
        CHECK(checked >= 250); // irregular points are rare
    }
}

TEST_CASE("the op cases cover every ExprOp", "[expr]") {
    std::set<ExprOp> seen;
    for (const OpCase& oc : kOpCases)
        for (const marcher::ExprInstr& in : compile(oc.text).code.code) seen.insert(in.op);
    for (int op = 0; op < int(ExprOp::Count_); ++op) {
        CAPTURE(op);
        CHECK(seen.count(ExprOp(op)) == 1);
    }
}

TEST_CASE("ops at the edges of their domains give the documented values", "[expr]") {
    auto at = [](const char* text, vec3 p) {
        const Compiled c = compile(text);
        const Dual d = eval_dual(c.code, p);
        CAPTURE(text, d.v, d.g.x, d.g.y, d.g.z);
        CHECK(bits(d.v) == bits(eval_float(c.code, p)));
        return d;
    };
    auto finite = [](glm::vec3 g) {
        return std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z);
    };
    Dual d = at("sqrt(x)", vec3(-1, 0, 0));
    CHECK((d.v == 0.0f && d.g == vec3(0.0f)));
    d = at("sqrt(x)", vec3(0.0f));
    CHECK((d.v == 0.0f && d.g == vec3(0.0f)));
    d = at("log(x)", vec3(0.0f));
    CHECK((d.v == std::log(FLT_MIN) && d.g == vec3(0.0f)));
    d = at("log(x)", vec3(-5, 0, 0));
    CHECK(d.v == std::log(FLT_MIN));
    d = at("asin(x)", vec3(2, 0, 0));
    CHECK((d.v == std::asin(1.0f) && d.g == vec3(0.0f)));
    d = at("acos(x)", vec3(-1, 0, 0));
    CHECK((d.v == std::acos(-1.0f) && finite(d.g)));
    d = at("1 / x", vec3(0.0f));
    CHECK(d.v == INFINITY);
    d = at("x / y", vec3(0.0f));
    CHECK(std::isnan(d.v));
    d = at("x ^ y", vec3(-8, 1.0f / 3.0f, 0));
    CHECK(std::isnan(d.v));
    d = at("x ^ 2", vec3(-3, 0, 0));
    CHECK((d.v == 9.0f && d.g == vec3(-6, 0, 0)));
    d = at("pow(x, y)", vec3(0.0f, 2, 0));
    CHECK((d.v == 0.0f && d.g == vec3(0.0f)));
    d = at("sign(x) + step(x, y)", vec3(0.0f));
    CHECK((d.v == 1.0f && d.g == vec3(0.0f)));
    d = at("mod(-1, 3) + fract(-0.25)", vec3(0.0f));
    CHECK(d.v == 2.75f);
    d = at("smoothstep(x, x, x)", vec3(1, 0, 0));
    CHECK(std::isnan(d.v));
    d = at("clamp(x, 1, -1)", vec3(0.0f));
    CHECK(d.v == -1.0f);
    d = at("noise(x, y, z)", vec3(3, -2, 7));
    CHECK(d.v == 0.0f); // zero at every lattice point
    // Beyond perlin()'s int lattice index, and for NaN or infinity: NaN, not undefined.
    CHECK(std::isnan(at("noise(x * 1e30, y, z)", vec3(1, 0, 0)).v));
    CHECK(std::isnan(at("noise(x, y / 0, z)", vec3(0, 0, 0)).v));
    CHECK(std::isnan(at("noise(x, y, z * 2147483648)", vec3(0, 0, -1)).v));
    CHECK_FALSE(std::isnan(at("noise(x, y, z * 2147483520)", vec3(0, 0, -1)).v)); // below 2^31
}

namespace {

struct Example {
    const char* name;
    const char* text;
    double (*truth)(dvec3);
    double tol; // absolute, at values of magnitude <= 2 or so
};

double torus(dvec3 p) {
    return glm::length(glm::dvec2(glm::length(glm::dvec2(p.x, p.z)) - 1, p.y)) - 0.25;
}
double rounded_box(dvec3 p) {
    const dvec3 q = glm::abs(p) - dvec3(0.4, 0.3, 0.2);
    return glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0) - 0.1;
}
double gyroid(dvec3 p) {
    const dvec3 s = glm::sin(6.0 * p), c = glm::cos(6.0 * p);
    return std::max(std::abs(s.x * c.y + s.y * c.z + s.z * c.x) / 12 - 0.02, glm::length(p) - 1);
}
double capsule(dvec3 p) {
    return glm::length(p - dvec3(0, std::clamp(p.y, -0.5, 0.5), 0)) - 0.3;
}
double displaced(dvec3 p) {
    return glm::length(p) - 1 + 0.05 * std::sin(12 * p.x) * std::sin(12 * p.y) * std::sin(12 * p.z);
}

// The expressions of scenes/README.md's examples, as written there. The gyroid's and the
// displacement's sines of 6x and 12x round their arguments (an ulp of 12 is 1e-6), hence
// their looser tolerances.
const Example kExamples[] = {
    {"torus", "length(length(x, z) - 1, y) - 0.25", torus, 4 * kUlp},
    {"rounded box",
     "length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
     "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0) - 0.1",
     rounded_box, 4 * kUlp},
    {"gyroid shell",
     "max(abs(sin(6*x)*cos(6*y) + sin(6*y)*cos(6*z) + sin(6*z)*cos(6*x))/12 - 0.02, "
     "length(x, y, z) - 1)",
     gyroid, 1e-6},
    {"capsule", "length(x, y - clamp(y, -0.5, 0.5), z) - 0.3", capsule, 4 * kUlp},
    {"displaced sphere", "sqrt(x*x + y*y + z*z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)",
     displaced, 2e-6},
};

dvec3 closed_form_gradient(double (*f)(dvec3), dvec3 p, double h) {
    dvec3 g;
    for (int a = 0; a < 3; ++a) {
        dvec3 lo = p, hi = p;
        lo[a] -= h;
        hi[a] += h;
        g[a] = (f(hi) - f(lo)) / (2 * h);
    }
    return g;
}

} // namespace

TEST_CASE("the language's examples match their closed forms in double", "[expr]") {
    std::mt19937 rng(18);
    for (const Example& ex : kExamples) {
        const Compiled c = compile(ex.text);
        int checked = 0;
        for (int k = 0; k < 2000; ++k) {
            const vec3 p = random_point(rng, vec3(-1.5f), vec3(1.5f));
            const double want = ex.truth(dvec3(p));
            const Dual d = eval_dual(c.code, p);
            CAPTURE(ex.name, p.x, p.y, p.z, d.v, want);
            REQUIRE(bits(d.v) == bits(eval_float(c.code, p)));
            REQUIRE(std::abs(d.v - want) <= ex.tol * std::max(1.0, std::abs(want)));
            const dvec3 g1 = closed_form_gradient(ex.truth, dvec3(p), 1e-4);
            const dvec3 g2 = closed_form_gradient(ex.truth, dvec3(p), 2.5e-5);
            if (!(glm::length(g1 - g2) < 1e-6 * std::max(1.0, glm::length(g1)))) continue;
            CAPTURE(d.g.x, d.g.y, d.g.z, g1.x, g1.y, g1.z);
            REQUIRE(glm::length(dvec3(d.g) - g1) <= 1e-5 * std::max(1.0, glm::length(g1)));
            ++checked;
        }
        CAPTURE(ex.name);
        CHECK(checked >= 1000);
    }
}

namespace {

// A program of one leaf at the origin, for evaluate_with_gradient.
std::unique_ptr<marcher::CompiledProgram> one_leaf(marcher::Op op, glm::vec4 param) {
    auto prog = std::make_unique<marcher::CompiledProgram>();
    marcher::Instr& in = prog->arrays().code.emplace_back();
    in.op = op;
    in.param = param;
    in.translate_only = true;
    in.material = 0;
    in.surface = 0;
    prog->bind();
    prog->stack_depth = 1;
    return prog;
}

int ulps_apart(float a, float b) {
    const auto key = [](float f) {
        const std::int32_t i = std::bit_cast<std::int32_t>(f);
        return i < 0 ? std::int64_t(INT32_MIN) - i : std::int64_t(i);
    };
    return int(std::min<std::int64_t>(std::abs(key(a) - key(b)), 1 << 30));
}

} // namespace

TEST_CASE("primitives written as expressions agree with the built-in SDFs", "[expr]") {
    struct Primitive {
        const char* text;
        marcher::Op op;
        glm::vec4 param;
        float (*sdf)(vec3);
    };
    const Primitive primitives[] = {
        {"length(x, y, z) - 0.8", marcher::Op::Sphere, glm::vec4(0.8f, 0, 0, 0),
         [](vec3 p) { return marcher::sdSphere(p, 0.8f); }},
        {"length(max(abs(x) - 0.4, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.2, 0)) + "
         "min(max(abs(x) - 0.4, max(abs(y) - 0.3, abs(z) - 0.2)), 0)",
         marcher::Op::Box, glm::vec4(0.4f, 0.3f, 0.2f, 0),
         [](vec3 p) { return marcher::sdBox(p, vec3(0.4f, 0.3f, 0.2f)); }},
        {"min(max(abs(length(x, z)) - 0.5, abs(y) - 0.6), 0) + "
         "length(max(abs(length(x, z)) - 0.5, 0), max(abs(y) - 0.6, 0))",
         marcher::Op::CappedCylinder, glm::vec4(0.5f, 1.2f, 0, 0),
         [](vec3 p) { return marcher::sdCappedCylinder(p, 0.5f, 1.2f); }},
    };
    std::mt19937 rng(19);
    for (const Primitive& prim : primitives) {
        const Compiled c = compile(prim.text);
        const auto prog = one_leaf(prim.op, prim.param);
        for (int k = 0; k < 2000; ++k) {
            const vec3 p = random_point(rng, vec3(-1.5f), vec3(1.5f));
            const Dual d = eval_dual(c.code, p);
            const marcher::GradSample want = marcher::evaluate_with_gradient(*prog, p);
            CAPTURE(prim.text, p.x, p.y, p.z, d.v, want.d, prim.sdf(p));
            REQUIRE(ulps_apart(d.v, prim.sdf(p)) <= 2);
            REQUIRE(ulps_apart(d.v, want.d) <= 2);
            CAPTURE(d.g.x, d.g.y, d.g.z, want.grad.x, want.grad.y, want.grad.z);
            REQUIRE(glm::length(d.g - want.grad) <= 1e-5f);
        }
    }
}

TEST_CASE("constant folding gives the unfolded code's bits with fewer instructions", "[expr]") {
    const char* text = "sqrt(2)*x + sin(0.5)*cos(1/3) - 2^0.5*y + clamp(3, 1, 2)*z + log(0) - "
                       "exp(-1)*mix(1, 2, 0.25) + mod(-7, 3)*atan2(1, -2) + smoothstep(0, 3, 1)"
                       " + length(3, 4, tan(1)) / (asin(0.3) - acos(0.3)) + floor(-2.5)*x*y";
    const Compiled folded = compile(text, true), unfolded = compile(text, false);
    CHECK(folded.code.code.size() < unfolded.code.code.size());
    CHECK(folded.code.stack_depth <= unfolded.code.stack_depth);
    std::mt19937 rng(20);
    for (int k = 0; k < 1000; ++k) {
        const vec3 p = random_point(rng, vec3(-2), vec3(2));
        CAPTURE(p.x, p.y, p.z);
        REQUIRE(bits(eval_float(folded.code, p)) == bits(eval_float(unfolded.code, p)));
        const Dual a = eval_dual(folded.code, p), b = eval_dual(unfolded.code, p);
        REQUIRE(bits(a.v) == bits(b.v));
        REQUIRE((bits(a.g.x) == bits(b.g.x) && bits(a.g.y) == bits(b.g.y) &&
                 bits(a.g.z) == bits(b.g.z)));
    }

    // A constant expression is one instruction, of the unfolded code's value.
    const char* constant = "1 + 2*3 - sqrt(4)/7 + sin(1)^cos(2) + noise(0.5, 0.5, 0.5) * 0";
    const Compiled all = compile(constant, true);
    CHECK(all.code.code.size() == 8); // the sum; noise unfolded (3 Const, Noise); 0, *, +
    const Compiled pure = compile("1 + 2*3 - sqrt(4)/7 + sin(1)^cos(2)", true);
    REQUIRE(pure.code.code.size() == 1);
    CHECK(pure.code.code[0].op == ExprOp::Const);
    CHECK(bits(pure.code.code[0].value) ==
          bits(eval_float(compile("1 + 2*3 - sqrt(4)/7 + sin(1)^cos(2)", false).code, vec3(0))));
    // Only whole constant subtrees fold: (x * 2) * 3 keeps its rounding.
    CHECK(compile("x * 2 * 3").code.code.size() == 5);
}

TEST_CASE("the lowering refuses code beyond its capacities, naming the column", "[expr]") {
    // 129 terms: 257 instructions, one more than kMaxExprCode.
    std::string sum = "x";
    for (int k = 1; k < 129; ++k) sum += "+x";
    REQUIRE_THROWS_WITH(compile(sum), Contains("column 1:") && Contains("more than 256"));
    std::string fits = "x";
    for (int k = 1; k < 128; ++k) fits += "+x";
    CHECK(compile(fits).code.code.size() == 255);
    CHECK(compile(fits).code.stack_depth == 2);

    // Nesting through right operands: x+(x+(...)) with 33 x needs 33 entries.
    std::string deep = "x";
    for (int k = 1; k < 33; ++k) deep = "x+(" + deep + ")";
    // The 33rd push is the innermost x, at column 3 * 32 + 1.
    REQUIRE_THROWS_WITH(compile(deep), Contains("column 97:") && Contains("deeper than 32"));
    std::string shallow = "x";
    for (int k = 1; k < 32; ++k) shallow = "x+(" + shallow + ")";
    CHECK(compile(shallow).code.stack_depth == 32);

    // Folding happens first: a deep constant subtree costs one entry.
    std::string constant = "1";
    for (int k = 1; k < 40; ++k) constant = "1+(" + constant + ")";
    CHECK(compile("x+(" + constant + ")").code.code.size() == 3);

    // The Program's pool is shared by all function surfaces, each a view into it.
    std::vector<marcher::ExprInstr> pool;
    const marcher::LoweredExpr big = compile(fits).code;
    const marcher::ExprCode first = marcher::append_expression(pool, big);
    CHECK((first.begin == 0 && first.count == 255 && pool.size() == 255));
    const marcher::LoweredExpr one = compile("x").code;
    const marcher::ExprCode second = marcher::append_expression(pool, one);
    CHECK((second.begin == 255 && second.count == 1 && pool.size() == 256));
    CHECK(marcher::expr_eval(pool.data(), second, kTable, vec3(5, 6, 7)) == 5.0f);
    CHECK(marcher::expr_eval(pool.data(), first, kTable, vec3(1, 6, 7)) == 128.0f); // 128 x
}
