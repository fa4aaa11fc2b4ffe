#include "reference/common/similarity.h"

#include <cmath>

namespace reference {

glm::dmat3 rotation_deg(glm::dvec3 deg) {
    auto rad = [](double a) { return a * M_PI / 180.0; };
    const double cx = std::cos(rad(deg.x)), sx = std::sin(rad(deg.x));
    const double cy = std::cos(rad(deg.y)), sy = std::sin(rad(deg.y));
    const double cz = std::cos(rad(deg.z)), sz = std::sin(rad(deg.z));
    // Column-major (GLM): Rx, Ry, Rz about the axes, right-handed; applied x first.
    const glm::dmat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
    const glm::dmat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
    const glm::dmat3 rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
    return rz * ry * rx;
}

SimilarityD SimilarityD::then(const scene::Transform& child) const {
    SimilarityD x;
    x.translate = translate + scale * (rotate * glm::dvec3(child.translate));
    x.rotate = rotate * rotation_deg(glm::dvec3(child.rotate_deg));
    x.scale = scale * double(child.scale);
    return x;
}

} // namespace reference
