// Tests of reference/blender/scene_export.h without Blender: the tessellation bounds against
// shapes whose answer is known in closed form, the leaves' world matrices against the scene's
// transform order worked by hand, the polyhedra against their definitions, the slab that stands
// for a plane, and the refusals. render_blender_test.cpp checks what Blender makes of the file.
#include "reference/blender/scene_export.h"
#include "scenes/loader.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>

namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using nlohmann::json;
using reference::blender::export_scene;
using reference::blender::Unsupported;

scene::Scene scene_with(const std::string& surfaces) {
    return scene::parse_scene(R"({
      "camera": {"lookfrom": [0, 1, 5], "lookat": [0, 0, 0], "vfov": 40},
      "image": {"width": 32, "height": 16},
      "materials": {
        "flat": {"type": "flat", "color": [1, 0.5, 0.25]},
        "phong": {"type": "diffuse", "ka": 0.5, "kd": [0.5, 0.25, 0.25], "ks": 0.25, "la": 0.5,
                  "shininess": 8},
        "cloud": {"type": "perlin_cloud_2d"}
      },
      "ambient": [1, 0.5, 1],
      "surfaces": )" + surfaces + "}",
                              "export_test.json");
}

size_t material_index(const scene::Scene& s, const std::string& name) {
    for (size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials[i].name == name) return i;
    FAIL("no material " << name);
    return 0;
}

glm::dvec3 at(const json& v) {
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

// The leaf's row-major world matrix applied to a local point.
glm::dvec3 to_world(const json& leaf, glm::dvec3 p) {
    const auto& m = leaf["matrix"];
    glm::dvec3 w;
    for (int r = 0; r < 3; ++r)
        w[r] = m[4 * r].get<double>() * p.x + m[4 * r + 1].get<double>() * p.y +
               m[4 * r + 2].get<double>() * p.z + m[4 * r + 3].get<double>();
    return w;
}

// Every face of an exported polyhedron is planar, winds counter-clockwise seen from outside
// (Newell's normal points away from the centroid) and leaves every vertex on its inner side.
void check_convex_outward(const json& mesh) {
    std::vector<glm::dvec3> v;
    for (const auto& p : mesh["vertices"]) v.push_back(at(p));
    glm::dvec3 centre(0.0);
    for (const auto& p : v) centre += p / double(v.size());
    for (const auto& face : mesh["faces"]) {
        glm::dvec3 n(0.0);
        for (size_t i = 0; i < face.size(); ++i)
            n += glm::cross(v[face[i].get<size_t>()], v[face[(i + 1) % face.size()].get<size_t>()]);
        n = glm::normalize(n);
        const double offset = glm::dot(n, v[face[0].get<size_t>()]);
        CHECK(offset > glm::dot(n, centre));
        for (const auto& i : face)
            CHECK_THAT(glm::dot(n, v[i.get<size_t>()]), WithinAbs(offset, 1e-9));
        for (const auto& p : v) CHECK(glm::dot(n, p) <= offset + 1e-9);
    }
}

} // namespace

TEST_CASE("tessellation bounds match shapes known in closed form", "[blender]") {
    using reference::blender::polygon_deviation;
    using reference::blender::uv_sphere_deviation;
    // A square in the unit circle: its sides are at cos 45 deg from the centre.
    CHECK_THAT(polygon_deviation(4), WithinAbs(1.0 - std::sqrt(0.5), 1e-12));
    CHECK_THAT(polygon_deviation(6), WithinAbs(1.0 - std::sqrt(3.0) / 2.0, 1e-12));
    // 4 segments and 2 rings make the octahedron, whose faces are 1/sqrt(3) from the centre.
    CHECK_THAT(uv_sphere_deviation(4, 2), WithinAbs(1.0 - 1.0 / std::sqrt(3.0), 1e-12));
    // Finer meshes: the bound falls as the square of the face size (about theta^2 / 2 for the
    // largest face's angular radius theta), and the default mesh is within 2e-4 of the sphere.
    const double coarse = uv_sphere_deviation(64, 32), fine = uv_sphere_deviation(128, 64);
    CHECK_THAT(coarse / fine, WithinAbs(4.0, 0.05));
    CHECK(uv_sphere_deviation(256, 128) < 2e-4);
    CHECK(uv_sphere_deviation(256, 128) > 1e-4);
}

TEST_CASE("export: leaves carry the scene's world transform, materials resolved", "[blender]") {
    const scene::Scene s = scene_with(R"([
      {"type": "union", "material": "phong", "transform": {"translate": [1, 2, 3], "scale": 2},
       "children": [
         {"type": "sphere", "radius": 0.5,
          "transform": {"translate": [0.5, 0, 0], "rotate": [0, 0, 90]}},
         {"type": "box", "half_extents": [0.5, 1, 1.5], "material": "flat"}]}])");
    const auto ex = export_scene(s);
    const json& u = ex.scene["surfaces"][0];
    REQUIRE(u["op"] == "union");
    const json& sphere = u["children"][0];
    // world = T(1,2,3) S(2) [T(0.5,0,0) Rz(90)] local: local x goes to world +y, scaled by 2.
    const glm::dvec3 o = to_world(sphere, {0, 0, 0}), x = to_world(sphere, {1, 0, 0});
    CHECK_THAT(o.x, WithinAbs(2.0, 1e-12));
    CHECK_THAT(o.y, WithinAbs(2.0, 1e-12));
    CHECK_THAT(o.z, WithinAbs(3.0, 1e-12));
    CHECK_THAT((x - o).x, WithinAbs(0.0, 1e-12));
    CHECK_THAT((x - o).y, WithinAbs(2.0, 1e-12));
    CHECK(sphere["material"] == material_index(s, "phong")); // inherited from the union
    CHECK(u["children"][1]["material"] == material_index(s, "flat"));
    check_convex_outward(u["children"][1]["mesh"]);
    // The sphere's bound is the unit bound times radius times scale.
    CHECK_THAT(ex.deviation.at(0),
               WithinAbs(0.5 * 2.0 * reference::blender::uv_sphere_deviation(256, 128), 1e-15));

    const json& phong = ex.scene["materials"][material_index(s, "phong")];
    CHECK(phong["type"] == "phong");
    CHECK_THAT(phong["ambient"][1].get<double>(), WithinAbs(0.5 * 0.5 * 0.5, 1e-7)); // ka la A
    CHECK(ex.scene["materials"][material_index(s, "cloud")].is_null()); // used by no leaf
    // The camera frame: w points back at the eye, u right, v up.
    const glm::dvec3 w = at(ex.scene["camera"]["w"]), v = at(ex.scene["camera"]["v"]);
    CHECK_THAT(glm::dot(w, glm::normalize(glm::dvec3(0, 1, 5))), WithinAbs(1.0, 1e-12));
    CHECK(v.y > 0.9);
}

TEST_CASE("export: prism and pyramid are the scene's solids as outward polyhedra", "[blender]") {
    const auto ex = export_scene(scene_with(R"([
      {"type": "triangular_prism", "height": 0.9, "length": 0.6, "material": "flat"},
      {"type": "pyramid", "base": 0.8, "height": 0.5, "material": "flat"}])"));
    const json& prism = ex.scene["surfaces"][0]["mesh"];
    const json& pyramid = ex.scene["surfaces"][1]["mesh"];
    check_convex_outward(prism);
    check_convex_outward(pyramid);
    // Prism: apex at 2h/3, base at -h/3 (centroid at the origin), side 2h/sqrt(3), z +-l/2.
    double top = -1e9, bottom = 1e9, width = 0, zmax = 0;
    for (const auto& p : prism["vertices"]) {
        top = std::max(top, p[1].get<double>()), bottom = std::min(bottom, p[1].get<double>());
        width = std::max(width, 2 * p[0].get<double>()), zmax = std::max(zmax, p[2].get<double>());
    }
    CHECK_THAT(top, WithinAbs(0.6, 1e-6));
    CHECK_THAT(bottom, WithinAbs(-0.3, 1e-6));
    CHECK_THAT(width, WithinAbs(1.8 / std::sqrt(3.0), 1e-6));
    CHECK_THAT(zmax, WithinAbs(0.3, 1e-6));
    // Pyramid: base corners at (+-b/2, 0, +-b/2), apex (0, H, 0).
    CHECK(pyramid["vertices"].size() == 5);
    CHECK_THAT(at(pyramid["vertices"][4]).y, WithinAbs(0.5, 1e-7));
    CHECK_THAT(std::abs(at(pyramid["vertices"][0]).x), WithinAbs(0.4, 1e-7));
    CHECK(ex.deviation == std::vector<double>{0.0, 0.0});
}

TEST_CASE("export: a plane is a slab around the camera's foot, reaching `far`", "[blender]") {
    const auto ex = export_scene(
        scene_with(R"([{"type": "plane", "normal": [0, 1, 0], "offset": -1, "material": "flat"}])"),
        {.tessellation = {.plane_cells = 3}, .far = 50.0});
    const json& mesh = ex.scene["surfaces"][0]["mesh"];
    check_convex_outward(mesh);
    // A closed solid: 3x3 grid squares on top, the bottom, and four sides sharing the grid's
    // border (each of its 12 border edges once), so every edge is used by exactly two faces.
    CHECK(mesh["faces"].size() == 9 + 1 + 4);
    std::map<std::pair<int, int>, int> uses;
    for (const auto& f : mesh["faces"])
        for (size_t i = 0; i < f.size(); ++i) {
            const int p = f[i].get<int>(), q = f[(i + 1) % f.size()].get<int>();
            ++uses[{std::min(p, q), std::max(p, q)}];
        }
    for (const auto& [edge, count] : uses) CHECK(count == 2);
    glm::dvec3 lo(1e9), hi(-1e9);
    for (const auto& p : mesh["vertices"]) lo = glm::min(lo, at(p)), hi = glm::max(hi, at(p));
    CHECK_THAT(hi.y, WithinAbs(-1.0, 1e-12)); // the top face is the plane itself
    CHECK_THAT(lo.y, WithinAbs(-51.0, 1e-12));
    CHECK_THAT(lo.x, WithinAbs(-50.0, 1e-12)); // centred below the eye at (0, 1, 5)
    CHECK_THAT(hi.z, WithinAbs(55.0, 1e-12));
}

TEST_CASE("export: what Blender's Booleans and meshes cannot express is refused by name",
          "[blender]") {
    CHECK_THROWS_MATCHES(
        export_scene(scene_with(R"([{"type": "smooth_union", "k": 0.2, "material": "flat",
             "children": [{"type": "sphere", "radius": 1}, {"type": "sphere", "radius": 1}]}])")),
        Unsupported,
        Catch::Matchers::Message("surfaces[0]: smooth_union with k > 0 has no "
                                 "Boolean-modifier form"));
    CHECK_THROWS_WITH(
        export_scene(scene_with(
            R"([{"type": "perturbed_sphere", "radius": 1, "amplitude": 0.1, "frequency": 2,
                              "phase": 0, "material": "flat"}])")),
        Contains("surfaces[0]") && Contains("perturbed_sphere"));
    CHECK_THROWS_WITH(
        export_scene(scene_with(R"([{"type": "sphere", "radius": 1, "material": "cloud"}])")),
        Contains("surfaces[0]") && Contains("\"cloud\""));
    // A smooth blend with k = 0 is the hard operation, and exports.
    CHECK_NOTHROW(export_scene(scene_with(R"([{"type": "smooth_union", "k": 0, "material": "flat",
             "children": [{"type": "sphere", "radius": 1},
                          {"type": "box", "half_extents": [1, 1, 1]}]}])")));
}
