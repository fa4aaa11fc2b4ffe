#include "scenes/loader.h"

#include "scenes/json_reader.h"
#include "scenes/strict_json.h"
#include "scenes/surface_reader.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace scene {
using namespace detail;

namespace {

// Limits on sizes that a file may ask for; far beyond any research render, small enough that
// buffers for them can be allocated (hardening checks memory in detail later).
constexpr int kMaxImageSide = 32768;
constexpr int kMaxSpp = 1 << 16;

Camera read_camera(ObjectReader r) {
    r.keys({"lookfrom", "lookat", "vup", "vfov"});
    Camera c;
    c.lookfrom = r.vec3("lookfrom", Sign::Any);
    c.lookat = r.vec3("lookat", Sign::Any);
    c.vup = r.vec3("vup", Sign::Any, c.vup);
    c.vfov_deg = r.number("vfov", Sign::Positive);
    if (!(c.vfov_deg < 180.0f))
        r.ctx().fail(r.at("vfov"),
                     "expected a field of view below 180 degrees, got " + show(*r.find("vfov")));
    const glm::vec3 view = c.lookat - c.lookfrom;
    if (!std::isfinite(glm::length(view)))
        r.ctx().fail(r.at("lookat"),
                     "expected lookat - lookfrom to fit a float (the points are too far apart)");
    if (!(glm::length(view) > 1e-6f))
        r.ctx().fail(r.at("lookat"), "expected a point different from lookfrom");
    if (!(glm::length(c.vup) > 1e-12f)) r.ctx().fail(r.at("vup"), "expected a non-zero vector");
    const float sine = glm::length(glm::cross(glm::normalize(view), glm::normalize(c.vup)));
    if (!(sine > 1e-4f))
        r.ctx().fail(r.at("vup"), "expected a vector not parallel to the view direction "
                                  "(lookat - lookfrom)");
    return c;
}

ImageSettings read_image(ObjectReader r) {
    r.keys({"width", "height", "spp", "seed"});
    ImageSettings s;
    s.width = r.ctx().integer(r.require("width", "an integer"), r.at("width"), 1, kMaxImageSide);
    s.height = r.ctx().integer(r.require("height", "an integer"), r.at("height"), 1, kMaxImageSide);
    if (const json* v = r.find("spp")) s.spp = r.ctx().integer(*v, r.at("spp"), 1, kMaxSpp);
    if (const json* v = r.find("seed")) {
        if (!v->is_number_unsigned() || v->get<std::uint64_t>() > 0xffffffffull)
            r.ctx().fail(r.at("seed"), "expected an integer from 0 to 4294967295, got " + show(*v));
        s.seed = static_cast<std::uint32_t>(v->get<std::uint64_t>());
    }
    return s;
}

Background read_background(ObjectReader r) {
    const std::string type = r.string("type");
    Background b;
    if (type == "sky") {
        r.keys({"type", "horizon", "zenith"});
        SkyBackground sky;
        sky.horizon = r.color("horizon", sky.horizon);
        sky.zenith = r.color("zenith", sky.zenith);
        b = sky;
    } else if (type == "constant") {
        r.keys({"type", "color"});
        ConstantBackground c;
        c.color = r.ctx().color(r.require("color", "a colour"), r.at("color"));
        b = c;
    } else {
        r.ctx().fail(r.at("type"), "expected \"sky\" or \"constant\", got " + quote(type));
    }
    return b;
}

DirectionalLight read_light(ObjectReader r) {
    r.keys({"type", "direction", "color", "intensity"});
    const std::string type = r.string("type");
    if (type != "directional")
        r.ctx().fail(r.at("type"), "expected \"directional\", got " + quote(type));
    DirectionalLight l;
    l.direction =
        r.ctx().direction(r.require("direction", "an array of 3 numbers"), r.at("direction"));
    l.color = r.color("color", l.color);
    l.intensity = r.number("intensity", Sign::NonNegative, l.intensity);
    return l;
}

// The depth-march settings of a "3d" cloud material.
CloudMarch read_cloud_march(ObjectReader& r, bool marched) {
    CloudMarch m;
    m.marched = marched;
    if (!marched) return m;
    m.depth = r.number("depth", Sign::Positive, m.depth);
    m.steps = r.integer("steps", 1, 4096, m.steps);
    m.cutoff = r.number("cutoff", Sign::NonNegative, m.cutoff);
    if (m.cutoff > 1.0f)
        r.ctx().fail(r.at("cutoff"), "expected a number from 0 to 1 (a texture value), got " +
                                         show(*r.find("cutoff")));
    return m;
}

Material read_material(ObjectReader r, const std::string& name) {
    const std::string type = r.string("type");
    Material m{name, FlatMaterial{}};
    if (type == "flat") {
        r.keys({"type", "color"});
        FlatMaterial f;
        f.color = r.ctx().color(r.require("color", "a colour"), r.at("color"));
        m.model = f;
    } else if (type == "normals") {
        r.keys({"type"});
        m.model = NormalsMaterial{};
    } else if (type == "diffuse") {
        r.keys({"type", "ka", "kd", "ks", "la", "shininess"});
        DiffuseMaterial d;
        d.ka = r.color("ka", d.ka);
        d.kd = r.color("kd", d.kd);
        d.ks = r.color("ks", d.ks);
        d.la = r.number("la", Sign::NonNegative, d.la);
        d.shininess = r.number("shininess", Sign::Positive, d.shininess);
        m.model = d;
    } else if (type == "perlin_cloud_2d" || type == "perlin_cloud_3d") {
        const bool marched = type == "perlin_cloud_3d";
        std::vector<std::string> keys = {"type", "color", "scale", "octaves"};
        if (marched) keys.insert(keys.end(), {"depth", "steps", "cutoff"});
        r.keys(keys);
        PerlinCloud c;
        c.color = r.color("color", c.color);
        c.scale = r.number("scale", Sign::Positive, c.scale);
        c.octaves = r.integer("octaves", 1, 12, c.octaves);
        c.march = read_cloud_march(r, marched);
        m.model = c;
    } else if (type == "gardner_cloud_2d" || type == "gardner_cloud_3d") {
        const bool marched = type == "gardner_cloud_3d";
        std::vector<std::string> keys = {"type", "color", "scale", "terms", "fx", "fy", "c", "t0"};
        if (marched) keys.insert(keys.end(), {"depth", "steps", "cutoff"});
        r.keys(keys);
        GardnerCloud g;
        g.color = r.color("color", g.color);
        g.scale = r.number("scale", Sign::Positive, g.scale);
        g.terms = r.integer("terms", 4, 7, g.terms);
        g.fx = r.number("fx", Sign::Positive, g.fx);
        g.fy = r.number("fy", Sign::Positive, g.fy);
        g.c = r.number("c", Sign::Positive, g.c);
        g.t0 = r.number("t0", Sign::NonNegative, g.t0);
        g.march = read_cloud_march(r, marched);
        m.model = g;
    } else {
        r.ctx().fail(r.at("type"),
                     "expected \"flat\", \"normals\", \"diffuse\", \"perlin_cloud_2d\", "
                     "\"perlin_cloud_3d\", \"gardner_cloud_2d\" or \"gardner_cloud_3d\", got " +
                         quote(type));
    }
    return m;
}

} // namespace

Scene parse_scene(const std::string& text, const std::string& source) {
    const json root = parse_strict_json(text, source);

    const Context ctx(source);
    ObjectReader top(ctx, root, "", "a scene");
    top.keys(
        {"camera", "image", "background", "ambient", "noise", "lights", "materials", "surfaces"});
    Scene s;
    s.source = source;
    s.camera =
        read_camera(ObjectReader(ctx, top.require("camera", "an object"), "camera", "the camera"));
    s.image = read_image(
        ObjectReader(ctx, top.require("image", "an object"), "image", "the image settings"));
    if (const json* b = top.find("background"))
        s.background = read_background(ObjectReader(ctx, *b, "background", "a background"));
    s.ambient = top.color("ambient", s.ambient);
    if (const json* n = top.find("noise")) {
        ObjectReader nr(ctx, *n, "noise", "the noise settings");
        nr.keys({"seed"});
        if (const json* v = nr.find("seed")) {
            if (!v->is_number_unsigned() || v->get<std::uint64_t>() > 0xffffffffull)
                ctx.fail("noise.seed", "expected an integer from 0 to 4294967295, got " + show(*v));
            s.noise_seed = static_cast<std::uint32_t>(v->get<std::uint64_t>());
        }
    }

    if (const json* lights = top.find("lights")) {
        if (!lights->is_array())
            ctx.fail("lights", "expected an array of lights, got " + show(*lights));
        for (size_t i = 0; i < lights->size(); ++i) {
            const std::string path = index_path("lights", i);
            s.lights.push_back(read_light(ObjectReader(ctx, (*lights)[i], path, "a light")));
        }
    }

    std::map<std::string, int> material_index;
    const json& mats = top.require("materials", "an object mapping names to materials");
    if (!mats.is_object())
        ctx.fail("materials", "expected an object mapping names to materials, got " + show(mats));
    for (const auto& [name, value] : mats.items()) {
        const std::string path = join_path("materials", name);
        if (name.empty()) ctx.fail(path, "expected a non-empty material name");
        material_index[name] = static_cast<int>(s.materials.size());
        s.materials.push_back(read_material(ObjectReader(ctx, value, path, "a material"), name));
    }

    const json& surfaces = top.require("surfaces", "an array of surfaces");
    if (!surfaces.is_array())
        ctx.fail("surfaces", "expected an array of surfaces, got " + show(surfaces));
    for (size_t i = 0; i < surfaces.size(); ++i)
        s.surfaces.push_back(
            read_surface(ctx, material_index, surfaces[i], index_path("surfaces", i)));

    return s;
}

Scene load_scene(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(path + ": cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw SceneError(path + ": cannot read the scene file");
    return parse_scene(text.str(), path);
}

} // namespace scene