// Reading numbers back out of written POV-Ray SDL, for the exporter's text-level tests.
#pragma once

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

#include <cstdio>
#include <string>

namespace test {

// The vector after the first occurrence of `key` ("right <x, y, z>").
inline glm::dvec3 vector_after(const std::string& text, const std::string& key) {
    const size_t at = text.find(key);
    REQUIRE(at != std::string::npos);
    glm::dvec3 v(0.0);
    REQUIRE(std::sscanf(text.c_str() + at + key.size(), " <%lf, %lf, %lf>", &v.x, &v.y, &v.z) == 3);
    return v;
}

} // namespace test
