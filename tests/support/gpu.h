// The GPU tests' common start. CTest runs them everywhere; where no GPU is usable they exit
// with CTest's skip code (SKIP_RETURN_CODE 77 in tests/CMakeLists.txt) and say why.
#pragma once

#include "cuda/render_cuda.h"

#include <cstdio>
#include <cstdlib>

namespace test {

inline constexpr int kSkipExitCode = 77;

// Prints the device, or prints the reason there is none and exits with the skip code.
inline void gpu_or_skip() {
    const cuda_backend::Device d = cuda_backend::probe();
    if (!d.available) {
        std::printf("SKIP: %s\n", d.description.c_str());
        std::exit(kSkipExitCode);
    }
    std::printf("device: %s\n", d.description.c_str());
}

} // namespace test
