#include "reference/povray/material_writer.h"

#include "reference/povray/sdl_format.h"
#include "reference/povray/unsupported.h"

#include <cmath>
#include <string>

namespace reference::povray {
namespace {

// The normals material's colour (N + 1) / 2 from POV-Ray's slope pattern, whose value along a
// direction s is 1 - angle(N, s) / pi (measured): the colour maps ML_SlopeR/G/B turn it into
// (1 - cos(pi v)) / 2 = (N.s + 1) / 2, tripled because the three axes are averaged. Linear
// between 129 entries: within 4e-5 of the cosine.
constexpr int kSlopeSteps = 128;
std::string slope_maps() {
    std::string out;
    for (int axis = 0; axis < 3; ++axis) {
        out += "#declare ML_Slope" + std::string(1, "RGB"[axis]) + " = color_map {";
        for (int i = 0; i <= kSlopeSteps; ++i) {
            const double v = double(i) / kSlopeSteps;
            glm::dvec3 c(0.0);
            c[axis] = 3.0 * 0.5 * (1.0 - std::cos(M_PI * v));
            out += " [" + num(v) + " " + rgb(c) + "]";
        }
        out += " }\n";
    }
    return out;
}

// The texture of a representable material, "" for one that is not (refused at its leaves).
std::string texture(const scene::Scene& s, const scene::Material& m) {
    if (const auto* flat = std::get_if<scene::FlatMaterial>(&m.model))
        return "texture { pigment { " + rgb(glm::dvec3(flat->color)) +
               " } finish { ambient 1 diffuse 0 } }";
    if (std::holds_alternative<scene::NormalsMaterial>(m.model)) {
        // The slope direction is taken in world space, however the object is transformed
        // (measured: rotating a sphere does not change its colours).
        std::string maps;
        for (int axis = 0; axis < 3; ++axis) {
            glm::dvec3 dir(0.0);
            dir[axis] = 1.0;
            maps += " [1 slope { " + vec(dir) + " } color_map { ML_Slope" +
                    std::string(1, "RGB"[axis]) + " }]";
        }
        return "texture { pigment { average pigment_map {" + maps +
               " } } finish { ambient 1 diffuse 0 } }";
    }
    const auto* d = std::get_if<scene::DiffuseMaterial>(&m.model);
    if (!d) return "";
    // POV-Ray scales ambient and diffuse both by the pigment, so the pigment is kd and the
    // ambient is divided by it; a zero kd channel is nudged to keep that division finite.
    const glm::dvec3 kd = glm::max(glm::dvec3(d->kd), glm::dvec3(1e-6));
    const glm::dvec3 ambient = glm::dvec3(d->ka) * double(d->la) * glm::dvec3(s.ambient) / kd;
    const double phong = (double(d->ks.x) + double(d->ks.y) + double(d->ks.z)) / 3.0;
    return "texture { pigment { " + rgb(kd) + " } finish { ambient " + rgb(ambient) +
           " diffuse 1 phong " + num(phong) + " phong_size " + num(double(d->shininess)) + " } }";
}

} // namespace

void write_materials(const scene::Scene& s, std::ostream& out) {
    for (const auto& m : s.materials)
        if (std::holds_alternative<scene::NormalsMaterial>(m.model)) {
            out << slope_maps();
            break;
        }
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const std::string t = texture(s, s.materials[i]);
        if (!t.empty()) out << "#declare " << material_name(int(i)) << " = " << t << "\n";
    }
}

void require_texture(const scene::Scene& s, const scene::Node& leaf, int material) {
    const scene::Material& m = s.materials.at(size_t(material));
    if (texture(s, m).empty())
        throw Unsupported(leaf.path + ": material \"" + m.name +
                          "\" has no POV-Ray equivalent (cloud materials)");
}

} // namespace reference::povray
