// marcher/expr_eval.h on the device: compiled by nvcc under the render kernel's ptxas rules
// (no double precision, no spills: a build error otherwise), so the build itself checks that
// the float and Dual evaluators are device code. Run on a GPU, every op and the language's
// examples give the host's values: bit for bit where the op is the same float formula on both
// (arithmetic, sqrt, the polynomial sines, noise), within a few ulps where it calls the
// platform's exp, log, pow or inverse trigonometric function; the Dual value is the device's
// float value bit for bit, and the gradients are the host's within float rounding. Exits 77
// (CTest's skip code here) with the reason when no GPU is usable.
#include "marcher/expr_compile.h"
#include "marcher/expr_eval.h"
#include "scenes/expression_parser.h"
#include "tests/support/gpu.h"

#include <cuda_runtime.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

__constant__ marcher::ExprInstr c_pool[marcher::kMaxExprCode];

__global__ void eval_kernel(marcher::ExprCode code, marcher::PerlinTable table,
                            const glm::vec3* points, int n, float* values, marcher::Dual* duals) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n) return;
    values[i] = marcher::expr_eval(c_pool, code, table, points[i]);
    duals[i] = marcher::expr_eval(c_pool, code, table, marcher::dual_variable(points[i]));
}

void check(cudaError_t e) {
    if (e != cudaSuccess) {
        std::printf("FAILED: CUDA: %s\n", cudaGetErrorString(e));
        std::exit(1);
    }
}

// Ops that call the platform's float library, whose host and device results may differ.
bool uses_libm(const std::string& text) {
    for (const char* f : {"exp", "log", "pow", "^", "asin", "acos", "atan"})
        if (text.find(f) != std::string::npos) return true;
    return false;
}

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

int main() {
    test::gpu_or_skip();
    const char* texts[] = {
        "-x",
        "x + y",
        "x - y",
        "x * y",
        "x / y",
        "x ^ y",
        "pow(x, y)",
        "sqrt(x)",
        "abs(x)",
        "min(x, y)",
        "max(x, y)",
        "clamp(x, y, z)",
        "mix(x, y, z)",
        "sin(x)",
        "cos(x)",
        "tan(x)",
        "asin(x)",
        "acos(x)",
        "atan(x)",
        "atan2(y, x)",
        "exp(x)",
        "log(x)",
        "floor(x)",
        "fract(x)",
        "mod(x, y)",
        "sign(x)",
        "step(x, y)",
        "smoothstep(x, y, z)",
        "length(x, y)",
        "length(x, y, z)",
        "noise(4*x, 4*y, 4*z)",
        "length(length(x, z) - 1, y) - 0.25",
        "max(abs(sin(6*x)*cos(6*y) + sin(6*y)*cos(6*z) + sin(6*z)*cos(6*x))/12 - 0.02, "
        "length(x, y, z) - 1)",
        "length(x, y - clamp(y, -0.5, 0.5), z) - 0.3",
        "sqrt(x*x + y*y + z*z) - 1 + 0.05*sin(12*x)*sin(12*y)*sin(12*z)"};
    const marcher::PerlinTable table = marcher::make_perlin_table(0);
    constexpr int n = 4096;
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    std::vector<glm::vec3> points(n);
    for (glm::vec3& p : points) p = glm::vec3(u(rng), u(rng), u(rng));

    glm::vec3* d_points;
    float* d_values;
    marcher::Dual* d_duals;
    check(cudaMalloc(&d_points, n * sizeof(glm::vec3)));
    check(cudaMalloc(&d_values, n * sizeof(float)));
    check(cudaMalloc(&d_duals, n * sizeof(marcher::Dual)));
    check(cudaMemcpy(d_points, points.data(), n * sizeof(glm::vec3), cudaMemcpyHostToDevice));

    int failures = 0;
    std::vector<float> values(n);
    std::vector<marcher::Dual> duals(n);
    for (const char* text : texts) {
        const marcher::LoweredExpr lowered =
            marcher::lower_expression(scene::parse_expression(text));
        std::vector<marcher::ExprInstr> pool;
        const marcher::ExprCode code = marcher::append_expression(pool, lowered);
        check(cudaMemcpyToSymbol(c_pool, pool.data(), pool.size() * sizeof(marcher::ExprInstr)));
        eval_kernel<<<(n + 127) / 128, 128>>>(code, table, d_points, n, d_values, d_duals);
        check(cudaGetLastError());
        check(cudaMemcpy(values.data(), d_values, n * sizeof(float), cudaMemcpyDeviceToHost));
        check(cudaMemcpy(duals.data(), d_duals, n * sizeof(marcher::Dual), cudaMemcpyDeviceToHost));
        const bool libm = uses_libm(text);
        int bad = 0;
        float worst = 0.0f;
        for (int i = 0; i < n; ++i) {
            const float host = marcher::expr_eval(pool.data(), code, table, points[i]);
            const marcher::Dual hd =
                marcher::expr_eval(pool.data(), code, table, marcher::dual_variable(points[i]));
            const float dev = values[i];
            bool ok = same_bits(duals[i].v, dev);
            if (std::isnan(host) || std::isinf(host) || !libm) {
                ok = ok && (same_bits(host, dev) || (std::isnan(host) && std::isnan(dev)));
            } else {
                const float err = std::abs(host - dev) / std::max(std::abs(host), FLT_MIN);
                worst = std::max(worst, err);
                ok = ok && err <= 4 * FLT_EPSILON;
            }
            const glm::vec3 gd = duals[i].g - hd.g;
            const float gscale = std::max(1.0f, glm::length(hd.g));
            if (std::isfinite(gscale)) ok = ok && glm::length(gd) <= 1e-5f * gscale;
            if (!ok && bad++ < 3)
                std::printf("  %s at (%.9g, %.9g, %.9g): host %.9g, device %.9g, dual %.9g\n", text,
                            points[i].x, points[i].y, points[i].z, host, dev, duals[i].v);
        }
        std::printf("%s: %s (%s, worst relative difference %.3g)\n", bad ? "FAILED" : "ok", text,
                    libm ? "within 4 ulps" : "bit for bit", worst);
        failures += bad ? 1 : 0;
    }
    cudaFree(d_points);
    cudaFree(d_values);
    cudaFree(d_duals);
    std::printf("%d of %zu expressions differ\n", failures, std::size(texts));
    return failures == 0 ? 0 : 1;
}
