#include "reference/povray/sdl_format.h"

#include <cstdio>

namespace reference::povray {

std::string num(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x == 0.0 ? 0.0 : x); // no "-0"
    return buf;
}
std::string vec(glm::dvec3 v) {
    std::string s(1, '<');
    s.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z));
    return s.append(">");
}
std::string rgb(glm::dvec3 c) {
    return "rgb " + vec(c);
}
std::string material_name(int i) {
    return "ML_Material" + std::to_string(i);
}
std::string surface_name(size_t i) {
    return "ML_Surface" + std::to_string(i);
}

} // namespace reference::povray
