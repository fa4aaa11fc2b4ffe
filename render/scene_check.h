// What a scene holds and what is probably wrong with it, without rendering it: the front end's
// diagnostics, for `marchlab check` and for any command about to render.
//
// check_scene compiles the scene (marcher::compile), asks each reference whether it would take
// the scene (a dry run of its own export: Embree's tracer, POV-Ray's SDL writer, Blender's
// scene export, whose refusals name the node), and shoots a small probe of pixel-centre rays
// through the marcher (marcher::march, the march the CPU renderer takes). Nothing is rendered
// or written.
//
// Each surface's distance function is classed as the marcher's sources document it and as
// `marchlab sdfcheck` measures it (marcher/sdf.h, csg.h, sdf_procedural.h; results/sdfcheck.md):
//
//   exact     the analytic primitives (sphere, box, triangular prism, capped and infinite
//             cylinder, pyramid, plane), under any transform: transforms are similarities
//             (uniform scale), and the compiler multiplies the local distance by the scale
//   bound     a lower bound of the distance, 1-Lipschitz: every CSG node (min and max of exact
//             SDFs are exact outside a hard union only; smooth blends stay below the true
//             distance), and the displaced spheres, divided by their Lipschitz constant L
//   estimate  the Mandelbulb's distance estimator, which no proof makes a bound
//
// The warnings (scene_warnings) are each decided soundly, by bounds rather than by sampling,
// except the probe's "nothing hit", which says it is a probe:
//
//   camera-inside      the scene's SDF at lookfrom is below eps: the marcher hits at t = 0 on
//                      every ray (so does Embree: both Z planes are 0)
//   tiny-fov           vfov under 3.2 degrees: any angle up to pi typed in radians (1.5708
//                      for 90 degrees) reads so, and real fields of view that narrow are rare
//   up-near-view       vup within 1 degree of the view direction (the loader refuses only
//                      exactly parallel ones): the image's roll hangs on that small angle
//   no-surfaces        the surfaces array is empty
//   out-of-view        a surface's bounding ball (grown by eps) lies wholly outside the view
//                      frustum, behind the camera included; a plane whose half-space no ray
//                      of the image heads into. Infinite cylinders and unbounded CSG are not
//                      tested.
//   beyond-t-max       a surface's bounding ball is farther than t_max (a plane: no ray of the
//                      image reaches it before t_max): the march stops short of it
//   sub-pixel          a surface's bounding ball projects to under one pixel across
//   empty-intersection an intersection whose children's bounding balls do not overlap
//   no-lights          diffuse surfaces and no lights: only their ambient term shows
//   ball-cuts-surface  a function surface's f is <= 0 (or NaN) somewhere on the sphere of its
//                      bounding ball, of 2562 points sampled there: the surface reaches past the
//                      ball, which clips it (a sample, not a proof; `marchlab sdfcheck --scene`
//                      searches more closely)
//   nothing-hit        none of the probe's rays hit: a grid of the image's pixel centres, and
//                      for each bounded surface in view the pixel centre nearest its centre's
//                      image (not given when the camera is inside a surface)
#pragma once

#include "marcher/bounds.h"
#include "marcher/preset.h"
#include "render/backend.h"
#include "scenes/scene_desc.h"

#include <optional>
#include <string>
#include <vector>

namespace render {

enum class DistanceClass { Exact, Bound, Estimate };
const char* to_string(DistanceClass d); // "exact", "bound", "estimate"

enum class WarningCode {
    CameraInside,
    TinyFov,
    UpNearView,
    NoSurfaces,
    OutOfView,
    BeyondTMax,
    SubPixel,
    EmptyIntersection,
    NoLights,
    NothingHit,
    BallCutsSurface,
};
const char* to_string(WarningCode c); // "camera-inside", "tiny-fov", ... as listed above

struct SceneWarning {
    WarningCode code;
    // One line, "<file>: <json path>: <what is wrong>: <what it does to the image>", e.g.
    // "scenes/x.json: camera.lookfrom: the camera is inside surfaces[1] (sphere): ...".
    std::string message;
};

struct CheckOptions {
    // The compile options and march parameters of the render being judged: eps decides
    // camera-inside and grows the bounds, t_max decides beyond-t-max, and the probe marches
    // with both.
    marcher::Preset preset = marcher::precise_preset();
    // The probe: up to this many columns and rows of the image's own pixel centres, spread
    // evenly (all of them for a smaller image).
    int probe_columns = 32, probe_rows = 24;
};

struct LeafInfo {
    std::string path; // "surfaces[0].children[1]"
    std::string type; // "sphere"
    DistanceClass distance = DistanceClass::Exact;
    std::string why; // e.g. "d / L, L = 1 + |amplitude| frequency = 1.8"; empty for exact
};

struct SurfaceInfo {
    std::string path;                   // "surfaces[2]"
    std::string type;                   // "smooth_union"
    std::optional<float> k;             // smooth CSG: its k as written
    std::vector<std::string> materials; // the leaves' materials, by name, each once
    std::vector<LeafInfo> leaves;       // the surface itself when it is a leaf
    DistanceClass distance = DistanceClass::Exact;
    std::string why; // what makes it a bound or an estimate; empty for exact
    // World bounding ball (marcher::bounding_ball); none where the surface is unbounded (a
    // plane or infinite cylinder that no intersection or difference confines).
    std::optional<marcher::Ball> bounds;
    int probe_hits = 0; // probe rays whose first hit is this surface
};

struct ReferenceSupport {
    Backend backend = Backend::Embree; // Embree, Povray or Blender
    bool renders = false;              // the reference's dry run took the scene
    std::string refusal;               // when not: its own message, naming the node
    // POV-Ray: the surfaces it writes as isosurfaces (no exact form), by index.
    std::vector<int> isosurfaces;
    bool installed = true; // POV-Ray and Blender: the program is on PATH
};

struct SceneReport {
    std::string source;
    scene::ImageSettings image; // the settings checked against
    std::vector<SurfaceInfo> surfaces;
    int leaves = 0;
    // The bounded surfaces' balls: the smallest enclosing ball of them all, and their box.
    std::optional<marcher::Ball> bounds;
    glm::vec3 box_lo{0.0f}, box_hi{0.0f}; // meaningful with `bounds`
    std::vector<int> unbounded;           // surfaces without a ball

    int instructions = 0, stack_depth = 0; // the compiled Program's
    marcher::CompileOptions compiled;      // what it applied (Program::options)

    std::vector<ReferenceSupport> references; // Embree, POV-Ray, Blender, in that order

    // The probe: a grid of probe_columns x probe_rows of the image's pixel centres, and
    // probe_aimed more, each the pixel centre nearest where a bounded surface's ball centre
    // projects (so that a small surface between the grid's rays is still tried).
    int probe_columns = 0, probe_rows = 0, probe_aimed = 0;
    int probe_rays = 0, probe_hits = 0;
    float camera_distance = 0.0f; // the scene's SDF at lookfrom (the marcher's)

    std::vector<SceneWarning> warnings;
};

// Everything above, at the render settings `image` (the scene file's, or a command line's).
// Throws Unsupported where the marcher cannot compile the scene (its capacities; the
// message names the node), std::invalid_argument for a size below 1.
SceneReport check_scene(const scene::Scene& s, const scene::ImageSettings& image,
                        const CheckOptions& opt = {});

// The warnings alone (the same as check_scene's, without the references' dry runs), for a
// command about to render. None where the marcher cannot compile the scene: a render on the
// marcher then fails with that error itself, and a reference may still render it.
std::vector<SceneWarning> scene_warnings(const scene::Scene& s, const scene::ImageSettings& image,
                                         const CheckOptions& opt = {});

// The options that judge a render of `req`: its compile options and march parameters; for a
// reference backend (which marches nothing) t_max is its max_distance instead, so that only
// what the reference cannot reach is reported beyond it.
CheckOptions check_options(const Request& req);

// Whether each reference takes s, asked of its own translation with nothing rendered (the dry
// runs check_scene reports as SceneReport::references): Embree, POV-Ray, Blender, in that order.
// The one list of what the references refuse, for `marchlab check` and `marchlab validate`.
std::vector<ReferenceSupport> reference_support(const scene::Scene& s);

} // namespace render
