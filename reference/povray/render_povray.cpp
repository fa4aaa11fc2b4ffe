#include "reference/povray/render_povray.h"

#include "image/image_file.h"
#include "reference/common/view.h"
#include "reference/common/work_dir.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace reference::povray {
namespace {

constexpr float kMissDepth = 1e10f; // as the marcher writes it

namespace fs = std::filesystem;

struct TraceHit {
    int id = -1;
    double t = 0.0;
    glm::dvec3 normal{0.0};
};

std::vector<TraceHit> read_trace(const fs::path& file, size_t pixels) {
    std::ifstream in(file);
    if (!in) throw PovrayError("povray: it wrote no trace file " + file.string());
    std::vector<TraceHit> hits;
    hits.reserve(pixels);
    for (std::string line; std::getline(in, line);) {
        std::istringstream f(line);
        TraceHit h;
        if (!(f >> h.id) || (h.id >= 0 && !(f >> h.t >> h.normal.x >> h.normal.y >> h.normal.z)))
            throw PovrayError("povray: " + file.string() + ": unreadable line " +
                              std::to_string(hits.size() + 1) + ": \"" + line + "\"");
        hits.push_back(h);
    }
    if (hits.size() != pixels)
        throw PovrayError("povray: " + file.string() + " has " + std::to_string(hits.size()) +
                          " lines, expected one per pixel (" + std::to_string(pixels) + ")");
    return hits;
}

} // namespace

PovrayRenderStats render_povray(const scene::Scene& s, image::AovImage& out,
                                const PovrayOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    const int w = s.image.width, h = s.image.height;
    const std::string sdl =
        to_sdl(s, {.trace_file = out.has_aovs() ? "trace.txt" : "", .geometry = opt.geometry});

    const WorkDir dir("povray", opt.keep_dir);
    dir.write("scene.pov", sdl);
    PovrayRenderStats st;
    st.log = run_povray({.workdir = dir.path().string(),
                         .scene_file = "scene.pov",
                         .image_file = "image.png",
                         .width = w,
                         .height = h,
                         .spp = s.image.spp},
                        opt.runner);

    image::AovImage colour;
    try {
        colour = image::read_image((dir.path() / "image.png").string());
    } catch (const image::ImageError& e) {
        throw PovrayError(std::string("povray: its image cannot be read: ") + e.what());
    }
    if (colour.width != w || colour.height != h)
        throw PovrayError("povray: its image is " + std::to_string(colour.width) + "x" +
                          std::to_string(colour.height) + ", expected " + std::to_string(w) + "x" +
                          std::to_string(h));
    out.width = w, out.height = h;
    out.rgb = std::move(colour.rgb);

    if (out.has_aovs()) {
        const std::vector<TraceHit> hits = read_trace(dir.path() / "trace.txt", out.pixels());
        const View view(s);
        for (size_t i = 0; i < hits.size(); ++i) {
            TraceHit hit = hits[i];
            if (hit.id >= 0 && hit.t >= opt.max_distance) {
                hit = TraceHit{};
                if (s.image.spp == 1) { // POV-Ray saw the far hit; the others stop before it
                    const glm::dvec3 bg = view.background(
                        view.ray(double(i % size_t(w)) + 0.5, double(i / size_t(w)) + 0.5).dir);
                    out.rgb[3 * i] = float(bg.x), out.rgb[3 * i + 1] = float(bg.y),
                                out.rgb[3 * i + 2] = float(bg.z);
                }
            }
            const bool hit_ = hit.id >= 0;
            out.z[i] = hit_ ? float(hit.t) : kMissDepth;
            out.normal[3 * i] = float(hit.normal.x), out.normal[3 * i + 1] = float(hit.normal.y),
                           out.normal[3 * i + 2] = float(hit.normal.z);
            out.mask[i] = hit_ ? 1.0f : 0.0f;
            out.steps[i] = 0.0f;
            out.id[i] = float(hit.id);
        }
    }
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    st.rays = (long long)w * h * s.image.spp;
    return st;
}

} // namespace reference::povray
