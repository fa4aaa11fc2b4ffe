// The scene loader: every field of valid text lands in the right place of scene::Scene, the
// canonical scenes in scenes/ load, and every file of the bad-input corpus
// (tests/data/bad_scenes/, one fault each, its expected message on the first line) is refused
// with a SceneError that names the file and says what was expected.
#include "scenes/loader.h"

#include "tests/support/scene_files.h"
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace Catch {
template <>
struct StringMaker<glm::vec3> {
    static std::string convert(const glm::vec3& v) {
        std::ostringstream s;
        s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
        return s.str();
    }
};
} // namespace Catch

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

bool near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-6f) {
    return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol && std::abs(a.z - b.z) <= tol;
}

// The index of the material called `name`, or -1.
int material_index(const scene::Scene& s, const std::string& name) {
    for (size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials[i].name == name) return int(i);
    return -1;
}

// The message of the SceneError that parsing `text` throws; fails the test if none is thrown.
std::string parse_error(const std::string& text, const std::string& source = "test.json") {
    try {
        scene::parse_scene(text, source);
    } catch (const scene::SceneError& e) {
        return e.what();
    }
    FAIL("parse_scene accepted the text");
    return {};
}

// A complete valid scene around `surfaces` (the inside of the surfaces array), with one flat
// material called "m".
std::string with_surfaces(const std::string& surfaces) {
    return R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90 },
  "image": { "width": 8, "height": 8 },
  "materials": { "m": { "type": "flat", "color": 1 } },
  "surfaces": [ )json" +
           surfaces + R"json( ]
})json";
}

// Every leaf below `n` has a material of its own or from an enclosing node, and every
// material index is in range.
void check_materials(const scene::Scene& s, const scene::Node& n, bool inherited) {
    CAPTURE(n.path);
    if (n.material) {
        CHECK(*n.material >= 0);
        CHECK(*n.material < int(s.materials.size()));
    }
    const bool has = inherited || n.material.has_value();
    if (const auto* c = std::get_if<scene::Csg>(&n.shape)) {
        CHECK_FALSE(c->children.empty());
        for (const auto& child : c->children) check_materials(s, child, has);
    } else {
        CHECK(has);
    }
}

const fs::path kSourceDir = test::kSourceDir;

const char* const kFullScene = R"json(// A scene that sets every field the format has.
{
  /* The camera: a block comment
     over two lines. */
  "camera": { "lookfrom": [1, 2, 3], "lookat": [1, 2, -7], "vup": [0, 1, 0.5], "vfov": 45.5 },
  "image": { "width": 640, "height": 480, "spp": 16, "seed": 4294967295 }, // largest seed
  "background": { "type": "sky", "horizon": [0.9, 0.8, 0.7], "zenith": 0.25 },
  "ambient": [0.1, 0.2, 0.3],
  "lights": [
    { "type": "directional", "direction": [0, 3, 4], "color": [1, 0.5, 0.25], "intensity": 2.5 },
    { "type": "directional", "direction": [0, 0, -2] }
  ],
  "materials": {
    "red": { "type": "flat", "color": [1, 0, 0] },
    "grey": { "type": "flat", "color": 0.5 },
    "normals": { "type": "normals" },
    "phong": { "type": "diffuse", "ka": [0.1, 0.2, 0.3], "kd": 0.4, "ks": [0.5, 0.6, 0.7],
               "la": 0.3, "shininess": 32 },
    "plain": { "type": "diffuse" }
  },
  "surfaces": [
    { "type": "sphere", "radius": 1.5, "material": "phong",
      "transform": { "translate": [1, 2, 3], "rotate": [10, 20, 30], "scale": 2 } },
    { "type": "box", "half_extents": [0.1, 0.2, 0.3], "material": "normals" },
    { "type": "triangular_prism", "height": 0.7, "length": 1.9, "material": "red",
      "transform": { "translate": [0, -1, 0] } },
    { "type": "capped_cylinder", "radius": 0.3, "height": 1.2, "material": "grey",
      "transform": { "rotate": [90, 0, 0] } },
    { "type": "pyramid", "base": 2, "height": 3, "material": "plain",
      "transform": { "scale": 0.5 } },
    { "type": "pyramid", "height": 3, "material": "plain" },
    { "type": "infinite_cylinder", "radius": 0.25, "material": "red" },
    { "type": "plane", "normal": [0, 0, -5], "offset": -1.5, "material": "red" },
    { "type": "plane", "material": "red" },
    { "type": "smooth_union", "k": 0.2, "material": "grey",
      "transform": { "translate": [0, 0, -4] },
      "children": [
        { "type": "sphere", "radius": 0.5 },
        { "type": "difference", "children": [
            { "type": "box", "half_extents": [0.5, 0.5, 0.5], "material": "red" },
            { "type": "sphere", "radius": 0.6 }
        ] }
      ] },
    { "type": "union", "children": [ { "type": "sphere", "radius": 1, "material": "red" } ] },
    { "type": "intersection", "material": "red", "children": [
        { "type": "sphere", "radius": 1 }, { "type": "box", "half_extents": [1, 1, 1] } ] },
    { "type": "smooth_intersection", "k": 0, "material": "red", "children": [
        { "type": "sphere", "radius": 1 } ] },
    { "type": "smooth_difference", "k": 0.05, "material": "red", "children": [
        { "type": "sphere", "radius": 1 }, { "type": "sphere", "radius": 0.5 } ] }
  ]
}
)json";

} // namespace

TEST_CASE("loader: camera and image settings", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kFullScene, "full.json");
    CHECK(s.source == "full.json");
    CHECK(s.camera.lookfrom == glm::vec3(1, 2, 3));
    CHECK(s.camera.lookat == glm::vec3(1, 2, -7));
    CHECK(s.camera.vup == glm::vec3(0, 1, 0.5f)); // as written, not normalised
    CHECK(s.camera.vfov_deg == 45.5f);
    CHECK(s.image.width == 640);
    CHECK(s.image.height == 480);
    CHECK(s.image.spp == 16);
    CHECK(s.image.seed == 4294967295u);
}

TEST_CASE("loader: sky background, ambient and lights", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kFullScene, "full.json");
    const auto* sky = std::get_if<scene::SkyBackground>(&s.background);
    REQUIRE(sky);
    CHECK(sky->horizon == glm::vec3(0.9f, 0.8f, 0.7f));
    CHECK(sky->zenith == glm::vec3(0.25f)); // one number is grey
    CHECK(s.ambient == glm::vec3(0.1f, 0.2f, 0.3f));

    REQUIRE(s.lights.size() == 2);
    CHECK(near(s.lights[0].direction, glm::vec3(0, 0.6f, 0.8f))); // normalised
    CHECK(s.lights[0].color == glm::vec3(1, 0.5f, 0.25f));
    CHECK(s.lights[0].intensity == 2.5f);
    CHECK(near(s.lights[1].direction, glm::vec3(0, 0, -1)));
    CHECK(s.lights[1].color == glm::vec3(1)); // defaults
    CHECK(s.lights[1].intensity == 1.0f);
}

TEST_CASE("loader: constant background", "[scenes][loader]") {
    const std::string head = R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90 },
  "image": { "width": 8, "height": 8 },
  "materials": {}, "surfaces": [],
  "background": { "type": "constant", "color": )json";
    {
        const scene::Scene s = scene::parse_scene(head + "[0.1, 0.2, 0.3] } }", "c.json");
        const auto* c = std::get_if<scene::ConstantBackground>(&s.background);
        REQUIRE(c);
        CHECK(c->color == glm::vec3(0.1f, 0.2f, 0.3f));
    }
    {
        const scene::Scene s = scene::parse_scene(head + "0.75 } }", "c.json");
        const auto* c = std::get_if<scene::ConstantBackground>(&s.background);
        REQUIRE(c);
        CHECK(c->color == glm::vec3(0.75f));
    }
    CHECK_THAT(parse_error(head + "[0, 0, 0], \"zenith\": 1 } }"),
               Contains("background.zenith: unknown key in a background"));
}

TEST_CASE("loader: defaults of optional fields", "[scenes][loader]") {
    const char* text = R"json({
  "camera": { "lookfrom": [0, 0, 1], "lookat": [0, 0, 0], "vfov": 30 },
  "image": { "width": 3, "height": 2 },
  "materials": { "m": { "type": "flat", "color": [0, 1, 0] } },
  "surfaces": [ { "type": "sphere", "radius": 1, "material": "m" } ]
})json";
    const scene::Scene s = scene::parse_scene(text, "min.json");
    CHECK(s.camera.vup == glm::vec3(0, 1, 0));
    CHECK(s.image.spp == 1);
    CHECK(s.image.seed == 0u);
    const auto* sky = std::get_if<scene::SkyBackground>(&s.background);
    REQUIRE(sky);
    CHECK(sky->horizon == glm::vec3(1, 1, 1));
    CHECK(sky->zenith == glm::vec3(0.5f, 0.7f, 1.0f));
    CHECK(s.ambient == glm::vec3(1));
    CHECK(s.lights.empty());
    REQUIRE(s.surfaces.size() == 1);
    const scene::Transform& t = s.surfaces[0].transform;
    CHECK(t.translate == glm::vec3(0));
    CHECK(t.rotate_deg == glm::vec3(0));
    CHECK(t.scale == 1.0f);
}

TEST_CASE("loader: every material type, with its defaults", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kFullScene, "full.json");
    REQUIRE(s.materials.size() == 5);

    const int red = material_index(s, "red");
    REQUIRE(red >= 0);
    const auto* f = std::get_if<scene::FlatMaterial>(&s.materials[red].model);
    REQUIRE(f);
    CHECK(f->color == glm::vec3(1, 0, 0));

    const int grey = material_index(s, "grey");
    REQUIRE(grey >= 0);
    const auto* g = std::get_if<scene::FlatMaterial>(&s.materials[grey].model);
    REQUIRE(g);
    CHECK(g->color == glm::vec3(0.5f));

    const int normals = material_index(s, "normals");
    REQUIRE(normals >= 0);
    CHECK(std::holds_alternative<scene::NormalsMaterial>(s.materials[normals].model));

    const int phong = material_index(s, "phong");
    REQUIRE(phong >= 0);
    const auto* d = std::get_if<scene::DiffuseMaterial>(&s.materials[phong].model);
    REQUIRE(d);
    CHECK(d->ka == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(d->kd == glm::vec3(0.4f));
    CHECK(d->ks == glm::vec3(0.5f, 0.6f, 0.7f));
    CHECK(d->la == 0.3f);
    CHECK(d->shininess == 32.0f);

    const int plain = material_index(s, "plain");
    REQUIRE(plain >= 0);
    const auto* p = std::get_if<scene::DiffuseMaterial>(&s.materials[plain].model);
    REQUIRE(p);
    CHECK(p->ka == glm::vec3(0.8f));
    CHECK(p->kd == glm::vec3(0.8f));
    CHECK(p->ks == glm::vec3(0.8f));
    CHECK(p->la == 0.2f);
    CHECK(p->shininess == 16.0f);
}

TEST_CASE("loader: every primitive with its parameters and transform", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kFullScene, "full.json");
    REQUIRE(s.surfaces.size() == 14);
    for (size_t i = 0; i < s.surfaces.size(); ++i)
        CHECK(s.surfaces[i].path == "surfaces[" + std::to_string(i) + "]");

    {
        const scene::Node& n = s.surfaces[0];
        const auto* sph = std::get_if<scene::Sphere>(&n.shape);
        REQUIRE(sph);
        CHECK(sph->radius == 1.5f);
        CHECK(n.material == material_index(s, "phong"));
        CHECK(n.transform.translate == glm::vec3(1, 2, 3));
        CHECK(n.transform.rotate_deg == glm::vec3(10, 20, 30));
        CHECK(n.transform.scale == 2.0f);
    }
    {
        const scene::Node& n = s.surfaces[1];
        const auto* box = std::get_if<scene::Box>(&n.shape);
        REQUIRE(box);
        CHECK(box->half_extents == glm::vec3(0.1f, 0.2f, 0.3f));
        CHECK(n.material == material_index(s, "normals"));
        CHECK(n.transform.translate == glm::vec3(0));
        CHECK(n.transform.rotate_deg == glm::vec3(0));
        CHECK(n.transform.scale == 1.0f);
    }
    {
        const scene::Node& n = s.surfaces[2];
        const auto* tp = std::get_if<scene::TriangularPrism>(&n.shape);
        REQUIRE(tp);
        CHECK(tp->height == 0.7f);
        CHECK(tp->length == 1.9f);
        CHECK(n.transform.translate == glm::vec3(0, -1, 0));
        CHECK(n.transform.scale == 1.0f);
    }
    {
        const scene::Node& n = s.surfaces[3];
        const auto* cc = std::get_if<scene::CappedCylinder>(&n.shape);
        REQUIRE(cc);
        CHECK(cc->radius == 0.3f);
        CHECK(cc->height == 1.2f);
        CHECK(n.material == material_index(s, "grey"));
        CHECK(n.transform.rotate_deg == glm::vec3(90, 0, 0));
        CHECK(n.transform.translate == glm::vec3(0));
    }
    {
        const scene::Node& n = s.surfaces[4];
        const auto* py = std::get_if<scene::Pyramid>(&n.shape);
        REQUIRE(py);
        CHECK(py->base == 2.0f);
        CHECK(py->height == 3.0f);
        CHECK(n.transform.scale == 0.5f);
    }
    {
        const auto* py = std::get_if<scene::Pyramid>(&s.surfaces[5].shape);
        REQUIRE(py);
        CHECK(py->base == 1.0f); // default
        CHECK(py->height == 3.0f);
    }
    {
        const auto* ic = std::get_if<scene::InfiniteCylinder>(&s.surfaces[6].shape);
        REQUIRE(ic);
        CHECK(ic->radius == 0.25f);
    }
    {
        const auto* pl = std::get_if<scene::Plane>(&s.surfaces[7].shape);
        REQUIRE(pl);
        CHECK(near(pl->normal, glm::vec3(0, 0, -1))); // normalised
        CHECK(pl->offset == -1.5f);
    }
    {
        const auto* pl = std::get_if<scene::Plane>(&s.surfaces[8].shape);
        REQUIRE(pl);
        CHECK(pl->normal == glm::vec3(0, 1, 0)); // defaults
        CHECK(pl->offset == 0.0f);
    }
    const char* names[] = {"sphere",
                           "box",
                           "triangular_prism",
                           "capped_cylinder",
                           "pyramid",
                           "pyramid",
                           "infinite_cylinder",
                           "plane",
                           "plane",
                           "smooth_union",
                           "union",
                           "intersection",
                           "smooth_intersection",
                           "smooth_difference"};
    for (size_t i = 0; i < s.surfaces.size(); ++i) {
        CAPTURE(i);
        CHECK(scene::shape_type_name(s.surfaces[i].shape) == names[i]);
    }
}

TEST_CASE("loader: CSG nesting, smooth k and material inheritance", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kFullScene, "full.json");
    REQUIRE(s.surfaces.size() == 14);
    const int red = material_index(s, "red");
    const int grey = material_index(s, "grey");

    const scene::Node& top = s.surfaces[9];
    const auto* su = std::get_if<scene::Csg>(&top.shape);
    REQUIRE(su);
    CHECK(su->op == scene::CsgOp::Union);
    CHECK(su->smooth);
    CHECK(su->k == 0.2f);
    CHECK(top.material == grey);
    CHECK(top.transform.translate == glm::vec3(0, 0, -4));
    REQUIRE(su->children.size() == 2);

    // A leaf without a material of its own inherits: its material stays absent.
    const scene::Node& ball = su->children[0];
    CHECK(ball.path == "surfaces[9].children[0]");
    REQUIRE(std::holds_alternative<scene::Sphere>(ball.shape));
    CHECK_FALSE(ball.material.has_value());

    const scene::Node& diff = su->children[1];
    CHECK(diff.path == "surfaces[9].children[1]");
    const auto* d = std::get_if<scene::Csg>(&diff.shape);
    REQUIRE(d);
    CHECK(d->op == scene::CsgOp::Difference);
    CHECK_FALSE(d->smooth);
    CHECK(d->k == 0.0f);
    CHECK_FALSE(diff.material.has_value());
    REQUIRE(d->children.size() == 2);
    CHECK(d->children[0].path == "surfaces[9].children[1].children[0]");
    CHECK(d->children[0].material == red); // its own overrides the inherited one
    CHECK(std::holds_alternative<scene::Box>(d->children[0].shape));
    CHECK(d->children[1].path == "surfaces[9].children[1].children[1]");
    CHECK_FALSE(d->children[1].material.has_value()); // two levels below "grey"

    // A CSG node without a material is fine when each of its leaves has one.
    const auto* u = std::get_if<scene::Csg>(&s.surfaces[10].shape);
    REQUIRE(u);
    CHECK(u->op == scene::CsgOp::Union);
    CHECK_FALSE(u->smooth);
    CHECK_FALSE(s.surfaces[10].material.has_value());
    REQUIRE(u->children.size() == 1);
    CHECK(u->children[0].material == red);

    const auto* in = std::get_if<scene::Csg>(&s.surfaces[11].shape);
    REQUIRE(in);
    CHECK(in->op == scene::CsgOp::Intersection);
    CHECK_FALSE(in->smooth);
    CHECK(in->children.size() == 2);

    const auto* si = std::get_if<scene::Csg>(&s.surfaces[12].shape);
    REQUIRE(si);
    CHECK(si->op == scene::CsgOp::Intersection);
    CHECK(si->smooth);
    CHECK(si->k == 0.0f); // k = 0 is allowed: the hard operation
    CHECK(si->children.size() == 1);

    const auto* sd = std::get_if<scene::Csg>(&s.surfaces[13].shape);
    REQUIRE(sd);
    CHECK(sd->op == scene::CsgOp::Difference);
    CHECK(sd->smooth);
    CHECK(sd->k == 0.05f);
    CHECK(sd->children.size() == 2);

    for (const auto& n : s.surfaces) check_materials(s, n, false);
}

TEST_CASE("loader: comments anywhere between tokens", "[scenes][loader]") {
    const char* text = R"json(// leading line comment
/* leading block comment */
{ // after a brace
  "camera": /* before a value */ { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 90 },
  "image": { "width": 4 /* inside */, "height": 4 },
  "materials": { "m": { "type": "normals" } }, // after a comma
  "surfaces": [ { "type": "sphere", "radius": 1, "material": "m" } ]
} // trailing
)json";
    const scene::Scene s = scene::parse_scene(text, "comments.json");
    CHECK(s.image.width == 4);
    REQUIRE(s.surfaces.size() == 1);
    CHECK(s.surfaces[0].material == 0);
}

TEST_CASE("loader: errors name the source and the path", "[scenes][loader]") {
    CHECK_THAT(
        parse_error(with_surfaces(R"json({ "type": "sphere", "radius": -1, "material": "m" })json"),
                    "mem.json"),
        StartsWith("mem.json: surfaces[0].radius: expected a positive number, got -1"));
    CHECK_THAT(parse_error(with_surfaces(R"json({ "type": "union", "material": "m", "children": [
        { "type": "sphere", "radius": 1 },
        { "type": "box", "half_extents": [1, 1, 1], "transform": { "scale": -2 } } ] })json")),
               Contains("test.json: surfaces[0].children[1].transform.scale: expected a positive "
                        "number, got -2"));
    CHECK_THAT(parse_error(""), StartsWith("test.json:1:1: invalid JSON"));
    CHECK_THAT(parse_error("{\n  \"camera\": {},\n}"), StartsWith("test.json:3:1: invalid JSON"));
}

TEST_CASE("loader: a missing file", "[scenes][loader]") {
    const std::string path = (kSourceDir / "tests/data/no_such_scene.json").string();
    REQUIRE_THROWS_AS(scene::load_scene(path), scene::SceneError);
    REQUIRE_THROWS_WITH(scene::load_scene(path),
                        StartsWith(path) && Contains("cannot open the scene file"));
}

TEST_CASE("loader: every canonical scene loads", "[scenes][loader]") {
    const std::vector<fs::path> files = test::json_files_in(kSourceDir / "scenes");
    REQUIRE_FALSE(files.empty());
    for (const fs::path& file : files) {
        DYNAMIC_SECTION("scenes/" << file.filename().string()) {
            scene::Scene s;
            REQUIRE_NOTHROW(s = scene::load_scene(file.string()));
            CHECK(s.source == file.string());
            CHECK(s.image.width >= 1);
            CHECK(s.image.height >= 1);
            CHECK(s.image.spp >= 1);
            for (const auto& n : s.surfaces) check_materials(s, n, false);
        }
    }
}

TEST_CASE("loader: every bad scene is refused with its expected message", "[scenes][loader]") {
    const std::vector<fs::path> files = test::json_files_in(kSourceDir / "tests/data/bad_scenes");
    REQUIRE(files.size() >= 30);
    for (const fs::path& file : files) {
        const std::string path = file.string();
        CAPTURE(path);
        const std::string expect = test::expected_message(file);
        CAPTURE(expect);
        CHECK_FALSE(expect.empty()); // the first line must be "// expect: <message part>"
        std::string message;
        bool refused = false;
        try {
            scene::load_scene(path);
        } catch (const scene::SceneError& e) {
            refused = true;
            message = e.what();
        } catch (const std::exception& e) {
            FAIL_CHECK("threw something other than SceneError: " << e.what());
            continue;
        }
        CAPTURE(message);
        CHECK(refused);
        CHECK_THAT(message, StartsWith(path));
        CHECK_THAT(message, Contains(expect));
        CHECK(message.find('\n') == std::string::npos);
    }
}

namespace {

// Every cloud material with every field set (no value equal to its default), the three
// procedural surfaces with every field, and the top-level noise seed.
const char* const kProceduralScene = R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60 },
  "image": { "width": 8, "height": 8 },
  "noise": { "seed": 123456789 },
  "materials": {
    "p2": { "type": "perlin_cloud_2d", "color": [0.9, 0.8, 0.7], "scale": 2.5, "octaves": 7 },
    "p3": { "type": "perlin_cloud_3d", "color": 0.6, "scale": 1.25, "octaves": 3,
            "depth": 0.75, "steps": 40, "cutoff": 0.2 },
    "g2": { "type": "gardner_cloud_2d", "color": [0.1, 0.2, 0.3], "scale": 3.5, "terms": 5,
            "fx": 1.5, "fy": 2.25, "c": 0.8, "t0": 0.3 },
    "g3": { "type": "gardner_cloud_3d", "color": [1, 0.5, 0.25], "scale": 0.5, "terms": 7,
            "fx": 0.75, "fy": 3, "c": 1.75, "t0": 0, "depth": 1.5, "steps": 100, "cutoff": 0.6 }
  },
  "surfaces": [
    { "type": "perturbed_sphere", "radius": 0.8, "amplitude": -0.05, "frequency": 12,
      "phase": 0.3, "material": "p2" },
    { "type": "perlin_sphere", "radius": 1.1, "amplitude": 0.07, "frequency": 6, "octaves": 5,
      "material": "p3", "transform": { "translate": [0, 0, -3] } },
    { "type": "mandelbulb", "power": 6, "iterations": 20, "bailout": 3.5, "material": "g2",
      "transform": { "scale": 0.5 } },
    { "type": "perturbed_sphere", "radius": 0.4, "material": "g3" },
    { "type": "perlin_sphere", "radius": 0.3, "material": "g3" },
    { "type": "mandelbulb", "material": "g3" }
  ]
})json";

const scene::Material& material_named(const scene::Scene& s, const std::string& name) {
    const int i = material_index(s, name);
    REQUIRE(i >= 0);
    return s.materials[i];
}

} // namespace

TEST_CASE("loader: cloud materials, every field", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kProceduralScene, "procedural.json");
    REQUIRE(s.materials.size() == 4);

    const auto* p2 = std::get_if<scene::PerlinCloud>(&material_named(s, "p2").model);
    REQUIRE(p2);
    CHECK(p2->color == glm::vec3(0.9f, 0.8f, 0.7f));
    CHECK(p2->scale == 2.5f);
    CHECK(p2->octaves == 7);
    CHECK_FALSE(p2->march.marched); // "_2d": surface-mapped

    const auto* p3 = std::get_if<scene::PerlinCloud>(&material_named(s, "p3").model);
    REQUIRE(p3);
    CHECK(p3->color == glm::vec3(0.6f)); // one number is grey
    CHECK(p3->scale == 1.25f);
    CHECK(p3->octaves == 3);
    CHECK(p3->march.marched); // "_3d": depth-marched
    CHECK(p3->march.depth == 0.75f);
    CHECK(p3->march.steps == 40);
    CHECK(p3->march.cutoff == 0.2f);

    const auto* g2 = std::get_if<scene::GardnerCloud>(&material_named(s, "g2").model);
    REQUIRE(g2);
    CHECK(g2->color == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(g2->scale == 3.5f);
    CHECK(g2->terms == 5);
    CHECK(g2->fx == 1.5f);
    CHECK(g2->fy == 2.25f);
    CHECK(g2->c == 0.8f);
    CHECK(g2->t0 == 0.3f);
    CHECK_FALSE(g2->march.marched);

    const auto* g3 = std::get_if<scene::GardnerCloud>(&material_named(s, "g3").model);
    REQUIRE(g3);
    CHECK(g3->color == glm::vec3(1.0f, 0.5f, 0.25f));
    CHECK(g3->scale == 0.5f);
    CHECK(g3->terms == 7);
    CHECK(g3->fx == 0.75f);
    CHECK(g3->fy == 3.0f);
    CHECK(g3->c == 1.75f);
    CHECK(g3->t0 == 0.0f); // t0 >= 0: zero is allowed
    CHECK(g3->march.marched);
    CHECK(g3->march.depth == 1.5f);
    CHECK(g3->march.steps == 100);
    CHECK(g3->march.cutoff == 0.6f);
}

TEST_CASE("loader: cloud materials' defaults are those of scenes/README.md", "[scenes][loader]") {
    // README, "Clouds": color 1, scale 4, octaves 4, terms 6, fx = fy = 1, c 1, t0 0.5,
    // depth 0.5, steps 16, cutoff 0.35.
    const scene::Scene s = scene::parse_scene(R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60 },
  "image": { "width": 8, "height": 8 },
  "materials": { "p2": { "type": "perlin_cloud_2d" }, "p3": { "type": "perlin_cloud_3d" },
                 "g2": { "type": "gardner_cloud_2d" }, "g3": { "type": "gardner_cloud_3d" } },
  "surfaces": []
})json",
                                              "defaults.json");
    CHECK(s.noise_seed == 0u); // README, "Top level": noise defaults to {"seed": 0}
    for (const char* name : {"p2", "p3"}) {
        CAPTURE(name);
        const auto* p = std::get_if<scene::PerlinCloud>(&material_named(s, name).model);
        REQUIRE(p);
        CHECK(p->color == glm::vec3(1.0f));
        CHECK(p->scale == 4.0f);
        CHECK(p->octaves == 4);
        CHECK(p->march.marched == (std::string(name) == "p3"));
        CHECK(p->march.depth == 0.5f);
        CHECK(p->march.steps == 16);
        CHECK(p->march.cutoff == 0.35f);
    }
    for (const char* name : {"g2", "g3"}) {
        CAPTURE(name);
        const auto* g = std::get_if<scene::GardnerCloud>(&material_named(s, name).model);
        REQUIRE(g);
        CHECK(g->color == glm::vec3(1.0f));
        CHECK(g->scale == 4.0f);
        CHECK(g->terms == 6);
        CHECK(g->fx == 1.0f);
        CHECK(g->fy == 1.0f);
        CHECK(g->c == 1.0f);
        CHECK(g->t0 == 0.5f);
        CHECK(g->march.marched == (std::string(name) == "g3"));
        CHECK(g->march.depth == 0.5f);
        CHECK(g->march.steps == 16);
        CHECK(g->march.cutoff == 0.35f);
    }
}

TEST_CASE("loader: procedural surfaces and the noise seed", "[scenes][loader]") {
    const scene::Scene s = scene::parse_scene(kProceduralScene, "procedural.json");
    CHECK(s.noise_seed == 123456789u);
    REQUIRE(s.surfaces.size() == 6);
    {
        const scene::Node& n = s.surfaces[0];
        const auto* p = std::get_if<scene::PerturbedSphere>(&n.shape);
        REQUIRE(p);
        CHECK(p->radius == 0.8f);
        CHECK(p->amplitude == -0.05f); // any sign
        CHECK(p->frequency == 12.0f);
        CHECK(p->phase == 0.3f);
        CHECK(n.material == material_index(s, "p2"));
        CHECK(scene::shape_type_name(n.shape) == "perturbed_sphere");
    }
    {
        const scene::Node& n = s.surfaces[1];
        const auto* p = std::get_if<scene::PerlinSphere>(&n.shape);
        REQUIRE(p);
        CHECK(p->radius == 1.1f);
        CHECK(p->amplitude == 0.07f);
        CHECK(p->frequency == 6.0f);
        CHECK(p->octaves == 5);
        CHECK(n.material == material_index(s, "p3"));
        CHECK(n.transform.translate == glm::vec3(0, 0, -3));
        CHECK(scene::shape_type_name(n.shape) == "perlin_sphere");
    }
    {
        const scene::Node& n = s.surfaces[2];
        const auto* m = std::get_if<scene::Mandelbulb>(&n.shape);
        REQUIRE(m);
        CHECK(m->power == 6.0f);
        CHECK(m->iterations == 20);
        CHECK(m->bailout == 3.5f);
        CHECK(n.material == material_index(s, "g2"));
        CHECK(n.transform.scale == 0.5f);
        CHECK(scene::shape_type_name(n.shape) == "mandelbulb");
    }
    // The optional fields' defaults (scenes/README.md, "Procedural surfaces").
    {
        const auto* p = std::get_if<scene::PerturbedSphere>(&s.surfaces[3].shape);
        REQUIRE(p);
        CHECK(p->radius == 0.4f);
        CHECK(p->amplitude == 0.1f);
        CHECK(p->frequency == 1.0f);
        CHECK(p->phase == 0.0f);
    }
    {
        const auto* p = std::get_if<scene::PerlinSphere>(&s.surfaces[4].shape);
        REQUIRE(p);
        CHECK(p->radius == 0.3f);
        CHECK(p->amplitude == 0.1f);
        CHECK(p->frequency == 4.0f);
        CHECK(p->octaves == 1);
    }
    {
        const auto* m = std::get_if<scene::Mandelbulb>(&s.surfaces[5].shape);
        REQUIRE(m);
        CHECK(m->power == 8.0f);
        CHECK(m->iterations == 10);
        CHECK(m->bailout == 2.0f);
    }
    for (const auto& n : s.surfaces) check_materials(s, n, false);
}

TEST_CASE("loader: the range limits of clouds and procedural surfaces are inclusive",
          "[scenes][loader]") {
    // The ends of each range in scenes/README.md load; one step beyond each is refused (the
    // bad_scenes corpus has a file per limit; here the accepted side).
    const auto material = [](const std::string& fields) {
        return R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60 },
  "image": { "width": 8, "height": 8 },
  "materials": { "c": { )json" +
               fields + R"json( } },
  "surfaces": [ { "type": "sphere", "radius": 1, "material": "c" } ]
})json";
    };
    const auto cloud = [&](const std::string& fields) {
        return scene::parse_scene(material(fields), "limits.json").materials.at(0).model;
    };
    for (int octaves : {1, 12}) {
        CAPTURE(octaves);
        const auto m = cloud(R"("type": "perlin_cloud_2d", "octaves": )" + std::to_string(octaves));
        CHECK(std::get<scene::PerlinCloud>(m).octaves == octaves);
    }
    for (int terms : {4, 7}) {
        CAPTURE(terms);
        const auto m = cloud(R"("type": "gardner_cloud_2d", "terms": )" + std::to_string(terms));
        CHECK(std::get<scene::GardnerCloud>(m).terms == terms);
    }
    for (int steps : {1, 4096}) {
        CAPTURE(steps);
        const auto m = cloud(R"("type": "perlin_cloud_3d", "steps": )" + std::to_string(steps));
        CHECK(std::get<scene::PerlinCloud>(m).march.steps == steps);
    }
    for (const char* cutoff : {"0", "1"}) {
        CAPTURE(cutoff);
        const auto m = cloud(std::string(R"("type": "gardner_cloud_3d", "cutoff": )") + cutoff);
        CHECK(std::get<scene::GardnerCloud>(m).march.cutoff == std::stof(cutoff));
    }

    const auto surface = [](const std::string& node) {
        return scene::parse_scene(with_surfaces(node), "limits.json").surfaces.at(0).shape;
    };
    for (int octaves : {1, 12}) {
        CAPTURE(octaves);
        const auto sh = surface(R"({"type": "perlin_sphere", "radius": 1, "material": "m", )"
                                R"("octaves": )" +
                                std::to_string(octaves) + "}");
        CHECK(std::get<scene::PerlinSphere>(sh).octaves == octaves);
    }
    for (int power : {2, 16}) {
        CAPTURE(power);
        const auto sh = surface(R"({"type": "mandelbulb", "material": "m", "power": )" +
                                std::to_string(power) + "}");
        CHECK(std::get<scene::Mandelbulb>(sh).power == float(power));
    }
    for (int iterations : {1, 64}) {
        CAPTURE(iterations);
        const auto sh = surface(R"({"type": "mandelbulb", "material": "m", "iterations": )" +
                                std::to_string(iterations) + "}");
        CHECK(std::get<scene::Mandelbulb>(sh).iterations == iterations);
    }
    {
        const auto sh = surface(R"({"type": "mandelbulb", "material": "m", "bailout": 1.5})");
        CHECK(std::get<scene::Mandelbulb>(sh).bailout == 1.5f);
    }
    {
        const scene::Scene s = scene::parse_scene(R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60 },
  "image": { "width": 8, "height": 8 }, "noise": { "seed": 4294967295 },
  "materials": {}, "surfaces": [] })json",
                                                  "limits.json");
        CHECK(s.noise_seed == 4294967295u);
    }
    {
        const scene::Scene s = scene::parse_scene(R"json({
  "camera": { "lookfrom": [0, 0, 0], "lookat": [0, 0, -1], "vfov": 60 },
  "image": { "width": 8, "height": 8 }, "noise": {},
  "materials": {}, "surfaces": [] })json",
                                                  "limits.json");
        CHECK(s.noise_seed == 0u); // an empty noise object keeps the default
    }
}
