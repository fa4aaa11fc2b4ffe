# 3.22...3.25, not 3.25: CMake 3.25's FindCUDAToolkit marks the nvToolsExt target deprecated
# only for projects whose minimum is 3.25 or later, and CUDA 13 has no nvToolsExt; a build of
# that module without a guard on the target stops there ("set_property could not find TARGET
# CUDA::nvToolsExt", reported on a fresh Debian 12 with CUDA 13). Below 3.25 that branch never
# runs; the range keeps 3.25's policies wherever CMake has them.
cmake_minimum_required(VERSION 3.22...3.25)
project(marchlab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Research testbed for sphere tracing of signed distance functions")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(cmake/build_speed.cmake)

# Every build runs on the machine that built it (README, CI), so tuning for its CPU is safe.
option(MARCHLAB_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(MARCHLAB_TESTS "Build the Catch2 test suite" ON)
option(MARCHLAB_BENCHMARKS "Build the Google Benchmark programs" ON)
# The GPU half of the CUDA issue runs on lent machines that have nvcc and CMake but none of
# marchlab's other Debian packages; experiments/gpu/run.sh builds this on them, with GLM, TBB,
# CLI11 and nlohmann-json carried in (experiments/gpu/fetch_deps.sh).
option(MARCHLAB_MINIMAL "Only the marcher, the CUDA backend, `marchlab speedup` and the GPU \
tests: no OpenImageIO, Embree, Catch2 or Google Benchmark" OFF)
if(MARCHLAB_MINIMAL)
  set(MARCHLAB_BENCHMARKS OFF)
endif()

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>
                    $<$<COMPILE_LANGUAGE:CXX>:-Wpedantic>)
# sqrt and friends need not set errno: lets the batched SDF loops vectorise; no value changes.
# No fused multiply-adds: g++ fuses a*b+c wherever its optimiser likes (C++ modes default to
# -ffp-contract=fast) and nvcc elsewhere, which moves distances by an ulp and, through the
# central-difference normals, colours by up to 5e-3 (measured: this build with and without
# contraction). Unfused on both (cuda/CMakeLists.txt: --fmad=false), CPU and GPU do the same
# IEEE operations in the same order; the CPU's speed is unchanged within noise.
set(MARCHLAB_FP_FLAGS -fno-math-errno -ffp-contract=off)
add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:${MARCHLAB_FP_FLAGS}>")
string(JOIN " " MARCHLAB_FP_FLAGS_TEXT ${MARCHLAB_FP_FLAGS}) # for the build provenance
if(MARCHLAB_NATIVE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

# The sanitizer build that tests/run.sh runs the whole suite under: AddressSanitizer and
# UndefinedBehaviorSanitizer, every report fatal. With clang it also builds the scene fuzzer.
option(MARCHLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MARCHLAB_SANITIZE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=all>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
if(NOT MARCHLAB_MINIMAL)
  find_package(OpenImageIO REQUIRED)
  # Debian's OpenImageIO config lists OpenCV's include directory, which exists only when
  # libopencv-dev happens to be installed; marchlab does not use OpenCV, so drop missing paths.
  foreach(target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
    if(dirs)
      set(kept "")
      foreach(dir IN LISTS dirs)
        if(EXISTS "${dir}" OR dir MATCHES "^\\$<")
          list(APPEND kept "${dir}")
        endif()
      endforeach()
      set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${kept}")
    endif()
  endforeach()
endif()
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# Optional CUDA backend: built when nvcc is found, with or without a GPU present (CI has nvcc
# and no GPU: the kernels compile there, and the GPU tests skip).
option(MARCHLAB_CUDA "Build the CUDA backend when nvcc is found" ON)
# Where CUDA cannot be used (no nvcc, an nvcc that cannot compile a test program with this host
# compiler, no toolkit libraries), the build goes on without the CUDA backend and says why;
# marchlab then says so at run time (cuda/render_cuda.h: kNotBuilt).
if(MARCHLAB_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(NOT CMAKE_CUDA_COMPILER)
    message(STATUS "CUDA backend: off (no working nvcc found; set CMAKE_CUDA_COMPILER to use one)")
  else()
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 80 90) # A100 and H100/H200
    endif()
    enable_language(CUDA)
    # CMake 3.25 has no C++20 dialect flag for nvcc (12+ supports it): name it.
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA_STANDARD 20)
    find_package(CUDAToolkit)
    if(TARGET CUDA::cudart_static)
      set(MARCHLAB_HAVE_CUDA ON)
      message(STATUS "CUDA backend: on (nvcc ${CMAKE_CUDA_COMPILER_VERSION}, "
                     "architectures ${CMAKE_CUDA_ARCHITECTURES})")
    else()
      message(WARNING "CUDA backend: off (nvcc ${CMAKE_CUDA_COMPILER} was found, but not the "
                      "CUDA runtime library of its toolkit)")
    endif()
  endif()
else()
  message(STATUS "CUDA backend: off (MARCHLAB_CUDA=OFF)")
endif()

# Build provenance (commit, compiler, flags) regenerated on every build, recorded in outputs.
set(MARCHLAB_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(marchlab_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DOUT=${MARCHLAB_BUILD_INFO} -DSRC=${CMAKE_SOURCE_DIR}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} ${MARCHLAB_FP_FLAGS_TEXT}"
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DNATIVE=${MARCHLAB_NATIVE}
          -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${MARCHLAB_BUILD_INFO}
  COMMENT "Recording build provenance")

# Where a build tree's program finds the shipped scenes and golden images
# (experiments/common/locations.h): a file, not a compile definition, so no object file holds
# the checkout's path and another clone still hits ccache.
file(WRITE ${CMAKE_BINARY_DIR}/marchlab_source_dir "${CMAKE_SOURCE_DIR}\n")

# The layers, bottom to top (ARCHITECTURE.md); nothing includes upward (tests/layers/).
add_subdirectory(scenes)
add_subdirectory(image)
add_subdirectory(marcher)
add_subdirectory(reference)
if(MARCHLAB_HAVE_CUDA)
  add_subdirectory(cuda)
endif()
if(NOT MARCHLAB_MINIMAL)
  add_subdirectory(render)
endif()
add_subdirectory(experiments)
# cmake --install and cpack -G DEB: the program, its shipped data and docs.
include(cmake/install.cmake)

if(MARCHLAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
