// The camera, sample positions, materials and background of a scene, as the reference
// renderers compute them: in double precision, from the scene description alone, following
// the conventions of shared/DESIGN.md (Ray Tracing in One Weekend's camera; the pixel centre
// for one sample per pixel, else the counter-based jitter that the marcher uses too, so that
// images compare pixel for pixel).
#pragma once

#include "scenes/scene_desc.h"

#include <glm/glm.hpp>

#include <cstdint>

namespace reference {

struct RayD {
    glm::dvec3 origin;
    glm::dvec3 dir; // unit
};

class View {
public:
    explicit View(const scene::Scene& s);

    // The ray through image point (x, y): x right in [0, width], y down in [0, height].
    RayD ray(double x, double y) const;
    // Sample `sample` of pixel (px, py) in image coordinates.
    glm::dvec2 sample_position(int px, int py, int sample) const;

    // Colour of a hit with unit outward normal n on the leaf's material; `dir` is the ray's.
    glm::dvec3 shade(const scene::Material& m, glm::dvec3 n, glm::dvec3 dir) const;
    glm::dvec3 background(glm::dvec3 dir) const;

    // The camera frame: eye, u right, v up, w backward (the view direction is -w), unit.
    glm::dvec3 origin() const { return origin_; }
    glm::dvec3 u() const { return u_; }
    glm::dvec3 v() const { return v_; }
    glm::dvec3 w() const { return w_; }

    int width() const { return width_; }
    int height() const { return height_; }
    int spp() const { return spp_; }

private:
    const scene::Scene& scene_;
    glm::dvec3 origin_, u_, v_, w_;
    double half_w_, half_h_;
    int width_, height_, spp_;
    std::uint32_t seed_;
};

} // namespace reference
