// Test helpers: scenes written inline as JSON text, compiled the way the CLI does it.
#pragma once

#include "marcher/compile.h"
#include "scenes/loader.h"

#include <memory>
#include <string>

namespace test {

// A scene file around the given "surfaces" array: camera at the origin looking down -z
// (vfov 90), a constant black background, materials "white" (flat), "n" (normals) and
// "phong" (diffuse), one light toward (0, 0, 1).
inline std::string scene_json(const std::string& surfaces, int width = 32, int height = 32,
                              int spp = 1) {
    return R"({
      "camera": {"lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90},
      "image": {"width": )" +
           std::to_string(width) + R"(, "height": )" + std::to_string(height) + R"(, "spp": )" +
           std::to_string(spp) + R"(},
      "background": {"type": "constant", "color": [0, 0, 0]},
      "lights": [{"type": "directional", "direction": [0, 0, 1], "intensity": 1}],
      "materials": {
        "white": {"type": "flat", "color": [1, 1, 1]},
        "n": {"type": "normals"},
        "phong": {"type": "diffuse", "ka": 0.5, "kd": 0.6, "ks": 0.3, "la": 0.2, "shininess": 8}
      },
      "surfaces": )" +
           surfaces + "}";
}

inline std::unique_ptr<marcher::CompiledProgram> compile_text(const std::string& text) {
    return marcher::compile(scene::parse_scene(text, "test.json"));
}

// The scene text's own render settings (its "image" object), for renders of compile_text's
// program.
inline scene::ImageSettings image_of(const std::string& text) {
    return scene::parse_scene(text, "test.json").image;
}

inline std::unique_ptr<marcher::CompiledProgram>
compile_surfaces(const std::string& surfaces, int width = 32, int height = 32, int spp = 1) {
    return compile_text(scene_json(surfaces, width, height, spp));
}

} // namespace test
