// libFuzzer target: arbitrary bytes through the scene loader, the compiler and a tiny render.
// Any input may be refused with SceneError or CompileError; anything else (a crash, a
// sanitizer report, another exception, a hang past libFuzzer's -timeout) is a bug. Built by
// the sanitizer build (tests/run.sh) with clang; see tests/fuzz/README.md.
#include "marcher/compile.h"
#include "marcher/preset.h"
#include "marcher/render_cpu.h"
#include "scenes/loader.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    scene::Scene s;
    try {
        s = scene::parse_scene(text, "fuzz.json");
    } catch (const scene::SceneError&) {
        return 0;
    }
    std::unique_ptr<marcher::CompiledProgram> prog;
    try {
        prog = marcher::compile(s);
    } catch (const marcher::CompileError&) {
        return 0;
    }
    // A 4x3 render at 1 spp with a short march: exercises evaluation, clipping, bounds,
    // normals and shading at bounded cost, and must give finite colours.
    marcher::MarchParams mp = marcher::precise_preset().march;
    mp.max_steps = 64;
    std::vector<float> rgb(4 * 3 * 3);
    image::View view;
    view.width = 4, view.height = 3, view.rgb = rgb.data();
    marcher::CpuOptions opt;
    opt.threads = 1;
    marcher::render_cpu(*prog, mp, {4, 3, 1, s.image.seed}, view, opt);
    for (float v : rgb)
        if (!std::isfinite(v)) std::abort(); // a NaN or Inf colour: a bug to report
    return 0;
}
