// The world frame of a scene node: the composition of the transforms from the root down to
// it, world = t + R * s * local. Similarities compose exactly, so each leaf carries one.
#pragma once

#include "scenes/scene_desc.h"

#include <glm/gtc/matrix_transform.hpp>

namespace marcher {

struct Xf {
    glm::mat3 r{1.0f};
    glm::vec3 t{0.0f};
    float s = 1.0f;

    glm::vec3 to_world(glm::vec3 local) const { return t + s * (r * local); }
};

// Rotation from the scene format's Euler angles in degrees: x first, then y, then z.
inline glm::mat3 rotation(glm::vec3 deg) {
    glm::mat4 m(1.0f);
    m = glm::rotate(m, glm::radians(deg.z), glm::vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(deg.y), glm::vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(deg.x), glm::vec3(1, 0, 0));
    return glm::mat3(m);
}

inline Xf compose(const Xf& parent, const scene::Transform& child) {
    Xf x;
    const bool rotates = child.rotate_deg != glm::vec3(0.0f);
    const glm::mat3 rc = rotates ? rotation(child.rotate_deg) : glm::mat3(1.0f);
    x.t = parent.to_world(child.translate);
    x.r = parent.r * rc;
    x.s = parent.s * child.scale;
    return x;
}

} // namespace marcher
