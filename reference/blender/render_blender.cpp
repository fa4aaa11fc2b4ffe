#include "reference/blender/render_blender.h"

#include "image/image_file.h"
#include "reference/blender/build_scene_py.h" // generated from build_scene.py
#include "reference/common/view.h"
#include "reference/common/work_dir.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace reference::blender {
namespace {

constexpr float kMissDepth = 1e10f; // as the marcher writes it

} // namespace

const char* build_scene_script() {
    return kBuildScenePy;
}

BlenderRenderStats render_blender(const scene::Scene& s, image::AovImage& out,
                                  const BlenderOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    const int w = s.image.width, h = s.image.height;
    const Export ex = export_scene(
        s, {.tessellation = opt.tessellation, .far = std::min(opt.max_distance, 1000.0)});

    const WorkDir dir("blender", opt.keep_dir);
    dir.write("scene.json", ex.scene.dump(1) + "\n");
    dir.write("build_scene.py", kBuildScenePy);
    BlenderRenderStats st;
    st.deviation = ex.deviation;
    st.log = run_blender({.workdir = dir.path().string(),
                          .script = "build_scene.py",
                          .scene_file = "scene.json",
                          .image_file = "image.exr"},
                         opt.runner);

    // Blender's multilayer EXR: the colour, and the passes that make the AOVs when asked for.
    const std::string file = (dir.path() / "image.exr").string();
    const std::string layer = "ViewLayer.";
    std::vector<std::string> names = {layer + "Combined.R", layer + "Combined.G",
                                      layer + "Combined.B"};
    if (out.has_aovs())
        for (const char* pass : {"Depth.Z", "IndexOB.X", "Normal.X", "Normal.Y", "Normal.Z"})
            names.push_back(layer + pass);
    image::Channels read;
    try {
        read = image::read_channels(file, names);
    } catch (const image::ImageError& e) {
        throw ToolError(std::string("blender: its image cannot be read: ") + e.what());
    }
    if (read.width != w || read.height != h)
        throw ToolError("blender: its image is " + std::to_string(read.width) + "x" +
                        std::to_string(read.height) + ", expected " + std::to_string(w) + "x" +
                        std::to_string(h));
    const std::vector<float>&r = read.planes[0], &g = read.planes[1], &b = read.planes[2];
    out.width = w, out.height = h;
    out.rgb.resize(3 * out.pixels());
    for (size_t i = 0; i < out.pixels(); ++i)
        out.rgb[3 * i] = r[i], out.rgb[3 * i + 1] = g[i], out.rgb[3 * i + 2] = b[i];

    if (out.has_aovs()) {
        const std::vector<float>&depth = read.planes[3], &index = read.planes[4],
              &nx = read.planes[5], &ny = read.planes[6], &nz = read.planes[7];
        const View view(s);
        const double pixel_angle =
            2.0 * std::tan(0.5 * double(s.camera.vfov_deg) * M_PI / 180.0) / h;
        st.depth_bound.assign(out.pixels(), 0.0f);
        st.tessellation_bound.assign(out.pixels(), 0.0f);
        for (size_t i = 0; i < out.pixels(); ++i) {
            const RayD ray = view.ray(double(i % size_t(w)) + 0.5, double(i / size_t(w)) + 0.5);
            const int id = int(std::lround(index[i])) - 1;
            // Blender's depth is along the view axis -w; marchlab's along the ray.
            const double t = double(depth[i]) / glm::dot(ray.dir, -view.w());
            const bool hit = id >= 0 && id < int(s.surfaces.size()) && t < opt.max_distance;
            if (!hit && id >= 0 && s.image.spp == 1) { // Blender saw the far hit; the others do not
                const glm::dvec3 bg = view.background(ray.dir);
                out.rgb[3 * i] = float(bg.x), out.rgb[3 * i + 1] = float(bg.y),
                            out.rgb[3 * i + 2] = float(bg.z);
            }
            // Blender (x, y, z) is marchlab (x, z, -y); a hit without a normal faces the eye.
            const glm::dvec3 nb(nx[i], nz[i], -ny[i]);
            const glm::dvec3 n = !hit                    ? glm::dvec3(0.0)
                                 : glm::length(nb) > 0.0 ? glm::normalize(nb)
                                                         : -ray.dir;
            out.z[i] = hit ? float(t) : kMissDepth;
            out.normal[3 * i] = float(n.x), out.normal[3 * i + 1] = float(n.y),
                           out.normal[3 * i + 2] = float(n.z);
            out.mask[i] = hit ? 1.0f : 0.0f;
            out.steps[i] = 0.0f;
            out.id[i] = hit ? float(id) : -1.0f;
            if (!hit) continue;
            const double cosine = std::max(std::abs(glm::dot(n, ray.dir)), 1e-6);
            st.tessellation_bound[i] = float(st.deviation[size_t(id)] / cosine);
            st.depth_bound[i] =
                float((st.deviation[size_t(id)] + 0.005 * t * pixel_angle) / cosine + 1e-6 * t);
        }
    }
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    st.rays = (long long)w * h * s.image.spp;
    return st;
}

} // namespace reference::blender
