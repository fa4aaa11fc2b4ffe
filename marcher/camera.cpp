#include "marcher/camera.h"

#include <cmath>

namespace marcher {

CameraPose make_camera_pose(glm::vec3 lookfrom, glm::vec3 lookat, glm::vec3 vup, float vfov_deg) {
    CameraPose p;
    p.origin = lookfrom;
    p.w = glm::normalize(lookfrom - lookat);
    p.u = glm::normalize(glm::cross(vup, p.w));
    p.v = glm::cross(p.w, p.u);
    p.half_height = std::tan(0.5f * glm::radians(vfov_deg));
    return p;
}

Camera make_camera(const CameraPose& pose, int width, int height) {
    Camera c;
    c.pose = pose;
    c.half_width = pose.half_height * float(width) / float(height);
    c.width = width;
    c.height = height;
    return c;
}

} // namespace marcher
