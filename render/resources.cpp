#include "render/resources.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace render {

std::uint64_t estimated_bytes(int width, int height, bool aovs) {
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    const std::uint64_t planes = aovs ? 3 + 1 + 3 + 1 + 1 + 1 : 3; // floats per pixel
    const std::uint64_t file = aovs ? 10 : 3;                      // the writer's copy
    return pixels * (planes + file) * sizeof(float);
}

std::uint64_t available_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
        if (key == "MemAvailable:") return kib * 1024;
    return 0;
}

void check_memory(int width, int height, bool aovs, std::uint64_t available) {
    const std::uint64_t need = estimated_bytes(width, height, aovs);
    if (available == 0 || need <= available / 4 * 3) return;
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "a %dx%d image%s needs about %.1f GiB, more than 3/4 of the %.1f GiB of "
                  "memory available; render it smaller%s",
                  width, height, aovs ? " with AOVs" : "", double(need) / (1 << 30),
                  double(available) / (1 << 30), aovs ? " or without an EXR output" : "");
    throw std::runtime_error(msg);
}

} // namespace render
