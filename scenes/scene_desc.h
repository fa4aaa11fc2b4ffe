// The neutral scene description: what a scene file says, as analytic parameters and no code.
//
// Both the marcher (marcher/compile.h) and the reference renderers (reference/) read this, so
// it holds only what the file states, in the file's own conventions (right-handed, y up,
// degrees, full sizes spelled out in field names). Host-only; no renderer logic lives here.
#pragma once

#include "scenes/expression.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace scene {

// Ray Tracing in One Weekend's positionable camera.
struct Camera {
    glm::vec3 lookfrom{0.0f, 0.0f, 0.0f};
    glm::vec3 lookat{0.0f, 0.0f, -1.0f};
    glm::vec3 vup{0.0f, 1.0f, 0.0f};
    float vfov_deg = 90.0f; // vertical field of view, degrees
};

struct ImageSettings {
    int width = 512;
    int height = 512;
    int spp = 1;            // samples per pixel; 1 means exactly the pixel centre
    std::uint32_t seed = 0; // keys the counter-based jitter together with pixel and sample
};

struct ConstantBackground {
    glm::vec3 color{0.0f};
};
// The paper's sky: lerp(horizon, zenith, 0.5 * (dir.y + 1)) for the unit ray direction.
struct SkyBackground {
    glm::vec3 horizon{1.0f, 1.0f, 1.0f};
    glm::vec3 zenith{0.5f, 0.7f, 1.0f};
};
using Background = std::variant<ConstantBackground, SkyBackground>;

// A directional light. `direction` points from the surface toward the light.
struct DirectionalLight {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
};

struct FlatMaterial {
    glm::vec3 color{1.0f};
};
// Shows the unit normal N as (N + 1) / 2.
struct NormalsMaterial {};
// The paper's Phong model (see marcher/material.h for the formula).
struct DiffuseMaterial {
    glm::vec3 ka{0.8f}, kd{0.8f}, ks{0.8f};
    float la = 0.2f;         // ambient light intensity, scaled by the scene's ambient colour
    float shininess = 16.0f; // specular exponent s
};
// The paper's cloud materials (section 4.3): a noise texture value T in [0, 1] blends the
// cloud colour over the background, lerp(background, color, T). Surface-mapped ("2d")
// materials take T at the hit point; depth-marched ("3d") ones march `steps` steps of
// depth/steps into the surface along the ray, skip samples below `cutoff`, and take
// T = sum of the remaining samples * step / depth.
struct CloudMarch {
    bool marched = false; // false: surface-mapped
    float depth = 0.5f;   // how far into the surface to march (world units)
    int steps = 16;
    float cutoff = 0.35f;
};
struct PerlinCloud {
    glm::vec3 color{1.0f};
    float scale = 4.0f; // noise frequency: T = (fbm(scale * p) + 1) / 2
    int octaves = 4;
    CloudMarch march;
};
// Gardner's texture function (marcher/noise.h documents the phases and normalisation).
struct GardnerCloud {
    glm::vec3 color{1.0f};
    float scale = 4.0f;         // applied to p before the texture
    int terms = 6;              // n, 3 < n < 8
    float fx = 1.0f, fy = 1.0f; // base frequencies
    float c = 1.0f;             // first coefficient C_1
    float t0 = 0.5f;            // contrast
    CloudMarch march;
};
struct Material {
    std::string name;
    std::variant<FlatMaterial, NormalsMaterial, DiffuseMaterial, PerlinCloud, GardnerCloud> model;
};

// Similarity transform, applied to the shape as scale, then rotate (about x, then y, then z),
// then translate: world = T * Rz * Ry * Rx * S * local.
struct Transform {
    glm::vec3 translate{0.0f};
    glm::vec3 rotate_deg{0.0f};
    float scale = 1.0f;
};

// Primitives, each in its local frame: centred at the origin, y up.
struct Sphere {
    float radius = 1.0f;
};
struct Box {
    glm::vec3 half_extents{0.5f};
};
// Equilateral triangle in the xy plane (centroid at the origin, apex toward +y) extruded
// along z.
struct TriangularPrism {
    float height = 1.0f; // the triangle's altitude, apex to base
    float length = 1.0f; // extent along z
};
// Axis along y, from y = -height/2 to +height/2.
struct CappedCylinder {
    float radius = 0.5f;
    float height = 1.0f;
};
// Square base of side `base` in the plane y = 0, centred on the y axis; apex at (0, height, 0).
struct Pyramid {
    float base = 1.0f;
    float height = 1.0f;
};
// Axis along y.
struct InfiniteCylinder {
    float radius = 0.5f;
};
// The half-space dot(p, normal) <= offset; `normal` is unit length.
struct Plane {
    glm::vec3 normal{0.0f, 1.0f, 0.0f};
    float offset = 0.0f;
};

// Sphere displaced by the paper's sine product (section 5.1), covering both its form and its
// authors' code: d = |p| - radius + amplitude * sin(phase + f x) sin(phase + f y) sin(phase + f z).
struct PerturbedSphere {
    float radius = 1.0f;
    float amplitude = 0.1f;
    float frequency = 1.0f;
    float phase = 0.0f; // radians
};
// Sphere displaced by Perlin noise: d = |p| - radius + amplitude * fbm(frequency * p).
struct PerlinSphere {
    float radius = 1.0f;
    float amplitude = 0.1f;
    float frequency = 4.0f;
    int octaves = 1;
};
// The Mandelbulb of power n, by its distance estimator (centred at the origin, radius ~1.2).
struct Mandelbulb {
    float power = 8.0f;
    int iterations = 10;
    float bailout = 2.0f;
};

// A surface written in the scene file: the zero set of an SDF expression over the local point
// (scenes/README.md, "Expression language"). The marcher divides its value by `lipschitz`, a
// bound on |grad f| over the ball of `bound_radius` at the origin, which must contain the
// surface: outside that ball the distance to the ball is used instead (marcher/eval.h), so
// neither the value nor the bound is trusted where the author made no claim.
struct FunctionSurface {
    std::string sdf;                // the text, as written (for messages and the exporters)
    Expression expression;          // its syntax tree
    std::optional<float> lipschitz; // > 0; absent: "auto", certified by the compiler
    float bound_radius = 1.0f;      // > 0
};

enum class CsgOp { Union, Intersection, Difference };
struct Node;
// Union, intersection or difference (first child minus all the others) of >= 1 children.
// k > 0 blends with the paper's polynomial smooth min/max of radius k; k = 0 is the hard op.
struct Csg {
    CsgOp op = CsgOp::Union;
    bool smooth = false;
    float k = 0.0f;
    std::vector<Node> children;
};

using Shape = std::variant<Sphere, Box, TriangularPrism, CappedCylinder, Pyramid, InfiniteCylinder,
                           Plane, PerturbedSphere, PerlinSphere, Mandelbulb, FunctionSurface, Csg>;

struct Node {
    Shape shape;
    Transform transform;
    std::optional<int> material; // index into Scene::materials; absent: inherit from parent
    std::string path;            // JSON path in the file, e.g. "surfaces[2].children[0]"
};

struct Scene {
    std::string source; // the file it came from
    Camera camera;
    ImageSettings image;
    Background background = SkyBackground{};
    glm::vec3 ambient{1.0f};      // colour of the ambient light; materials scale it by their la
    std::uint32_t noise_seed = 0; // reorders the Perlin permutation (marcher/noise.h)
    std::vector<DirectionalLight> lights;
    std::vector<Material> materials;
    std::vector<Node> surfaces; // surface id = index here
};

// Name of a shape's type in files ("sphere", ...), by the table in scenes/surface_reader.cpp.
std::string shape_type_name(const Shape& shape);

} // namespace scene
