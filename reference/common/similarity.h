// The similarity transform of a scene node in double precision, composed down the tree as the
// scene format defines it (scenes/scene_desc.h: world = T * Rz * Ry * Rx * S * local). Every
// reference renderer places its leaves with this.
#pragma once

#include "scenes/scene_desc.h"

#include <glm/glm.hpp>

namespace reference {

// world = translate + rotate * scale * local
struct SimilarityD {
    glm::dmat3 rotate{1.0};
    glm::dvec3 translate{0.0};
    double scale = 1.0;

    glm::dvec3 to_world(glm::dvec3 p) const { return translate + rotate * (scale * p); }
    glm::dvec3 to_local(glm::dvec3 p) const {
        return glm::transpose(rotate) * (p - translate) / scale;
    }
    glm::dvec3 dir_to_local(glm::dvec3 d) const { return glm::transpose(rotate) * d / scale; }
    SimilarityD then(const scene::Transform& child) const; // this o child
};

// The scene's rotation, R = Rz Ry Rx (about x first, then y, then z), from Euler angles in
// degrees; each right-handed (counter-clockwise looking down the axis at the origin: Rz(90)
// maps x to y), as POV-Ray's `rotate <x, y, z>` too. Column-major, as GLM. The one rotation of
// every reference renderer and exporter (the marcher has its own, in float).
glm::dmat3 rotation_deg(glm::dvec3 deg);

} // namespace reference
