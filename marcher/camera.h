// Ray Tracing in One Weekend's positionable camera (lookfrom, lookat, vup, vertical fov),
// as plain data that generates rays on host and device.
//
// Image coordinates: x to the right in [0, width), y downward in [0, height); the pixel (i, j)
// covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5). The image plane sits at
// distance 1 along -w and spans tan(vfov/2) * (aspect, 1) from its centre.
#pragma once

#include "marcher/hd.h"

namespace marcher {

struct Ray {
    glm::vec3 origin;
    glm::vec3 dir; // unit length
};

// Where the camera stands and looks, whatever the image size: compiled into the Program.
struct CameraPose {
    glm::vec3 origin{0.0f};
    glm::vec3 u{1.0f, 0.0f, 0.0f}, v{0.0f, 1.0f, 0.0f}, w{0.0f, 0.0f, 1.0f}; // right, up, back
    float half_height = 1.0f;                                                // tan(vfov/2)
};

// The pose for one image size: the rays of a render (frame.h).
struct Camera {
    CameraPose pose;
    float half_width = 1.0f; // tan(vfov/2) * aspect
    int width = 1, height = 1;

    MARCH_HD Ray ray(float x, float y) const {
        const float sx = (2.0f * x / float(width) - 1.0f) * half_width;
        const float sy = (1.0f - 2.0f * y / float(height)) * pose.half_height;
        return {pose.origin, glm::normalize(sx * pose.u + sy * pose.v - pose.w)};
    }

    // The angle one pixel subtends at the image centre (radians; the image plane is at 1).
    MARCH_HD float pixel_angle() const { return 2.0f * pose.half_height / float(height); }
};

// Host: the pose for the given view; the camera for that pose and an image size.
CameraPose make_camera_pose(glm::vec3 lookfrom, glm::vec3 lookat, glm::vec3 vup, float vfov_deg);
Camera make_camera(const CameraPose& pose, int width, int height);

} // namespace marcher
