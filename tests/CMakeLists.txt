# Catch2 (v2, Debian's) tests through CTest; files mirror the sources they test.

# GPU against CPU images, and the render kernel's resources: each skips (exit 77) with the
# reason where no GPU is usable, as in CI.
if(MARCHLAB_HAVE_CUDA)
  add_executable(cuda_gpu_agreement cuda/gpu_agreement_test.cpp)
  target_link_libraries(cuda_gpu_agreement PRIVATE marchlab_cuda marchlab_marcher)
  target_compile_definitions(cuda_gpu_agreement PRIVATE MARCHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME cuda_gpu_agrees_with_cpu COMMAND cuda_gpu_agreement)
  set_tests_properties(cuda_gpu_agrees_with_cpu PROPERTIES SKIP_RETURN_CODE 77)
  add_executable(cuda_kernel_resources cuda/kernel_resources_test.cpp)
  target_link_libraries(cuda_kernel_resources PRIVATE marchlab_cuda marchlab_marcher)
  target_compile_definitions(cuda_kernel_resources PRIVATE
                             MARCHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME cuda_kernel_resources COMMAND cuda_kernel_resources)
  set_tests_properties(cuda_kernel_resources PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The minimal build (CMakeLists.txt, for GPU machines) has those alone: they need no Catch2.
if(MARCHLAB_MINIMAL)
  return()
endif()

find_package(Catch2 REQUIRED)
include(Catch)

add_library(marchlab_test_main STATIC test_main.cpp)
target_link_libraries(marchlab_test_main PUBLIC Catch2::Catch2)

# One executable per source area; each Catch2 test case becomes one CTest test.
function(marchlab_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE marchlab_test_main marchlab_marcher marchlab_image
                        marchlab_run_info marchlab_reference marchlab_validate)
  target_compile_definitions(${name} PRIVATE
    MARCHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MARCHLAB_BINARY="$<TARGET_FILE:marchlab>")
  add_dependencies(${name} marchlab)
  # A case whose external renderer is missing says so (tests/support/external_program.h) and
  # is reported skipped, not passed.
  catch_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES
                       SKIP_REGULAR_EXPRESSION "is not installed \\(apt-get install")
endfunction()

marchlab_test(marcher_tests
  marcher/sdf_test.cpp
  marcher/csg_test.cpp
  marcher/march_test.cpp
  marcher/acceleration_test.cpp
  marcher/camera_test.cpp
  marcher/compile_test.cpp
  marcher/render_cpu_test.cpp
  marcher/noise_test.cpp
  marcher/sdf_procedural_test.cpp
  marcher/cloud_test.cpp
  marcher/bounds_test.cpp)
marchlab_test(scenes_tests
  scenes/loader_test.cpp
  scenes/bad_scenes_test.cpp)
marchlab_test(experiments_tests
  experiments/aov_image_test.cpp
  experiments/compare_test.cpp
  experiments/render_command_test.cpp
  experiments/validate_command_test.cpp
  experiments/sdfcheck_test.cpp
  experiments/speedup_test.cpp
  experiments/regress_test.cpp
  experiments/hardening_test.cpp
  experiments/convention_test.cpp
  support/render_agreement_test.cpp)
target_link_libraries(experiments_tests PRIVATE marchlab_sdfcheck marchlab_backends marchlab_speedup marchlab_regress)
marchlab_test(reference_tests
  reference/interval_test.cpp
  reference/tracer_test.cpp
  reference/run_program_test.cpp
  reference/sdl_writer_test.cpp
  reference/povray_isosurface_test.cpp
  reference/render_povray_test.cpp
  reference/scene_export_test.cpp
  reference/render_blender_test.cpp)

# The scene fuzzer's bounded run (clang sanitizer build only).
if(MARCHLAB_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(fuzz)
endif()

# Every scene against its golden image (results/golden/, made by marchlab regress --update).
# Not in the sanitizer build: another compiler rounds differently, and the Mandelbulb's
# estimator is chaotic enough to turn that into whole pixels.
if(NOT MARCHLAB_SANITIZE)
  add_test(NAME regress_golden_images
           COMMAND marchlab regress --out ${CMAKE_CURRENT_BINARY_DIR}/regress
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

# The marcher's accuracy against the exact Embree reference on every canonical analytic
# scene (issue: mask <= 0.1 %, p99 |dZ| <= 1e-4 of the extent, p99 normal error <= 0.5 deg).
add_test(NAME validate_canonical_scenes_precise
         COMMAND marchlab validate scenes/spheres.json scenes/primitives.json scenes/csg.json
                 scenes/boxes.json --width 512 --height 512 --preset precise
                 --out ${CMAKE_CURRENT_BINARY_DIR}/validation-precise
                 --max-mask-percent 0.1 --max-dz-p99 1e-4 --max-normal-p99 0.5
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Every pair of the four renderers on the canonical analytic scenes (issue: POV-Ray and Embree
# depths to p99 <= 1e-4 of the extent, Blender within its tessellation bound, mask agreement
# >= 99.5 % for every pair). Small images: Blender's start-up and Booleans dominate.
add_test(NAME validate_four_renderers
         COMMAND marchlab validate scenes/spheres.json scenes/primitives.json scenes/csg.json
                 scenes/boxes.json --width 128 --height 128 --preset precise
                 --references embree,povray,blender
                 --out ${CMAKE_CURRENT_BINARY_DIR}/validation-four-way
                 --max-mask-percent 0.5 --max-dz-p99 1e-4 --min-within-bound 99.5
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The minimal build that experiments/gpu/run.sh makes on GPU machines still builds and runs
# (not in the sanitizer build: it is a build check, not a check of code).
if(NOT MARCHLAB_SANITIZE)
  add_test(NAME minimal_build_runs_speedup
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/minimal_build_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/minimal)
  set_tests_properties(minimal_build_runs_speedup PROPERTIES TIMEOUT 600)
endif()

# Style: every C++ source is clang-formatted (.clang-format at the top).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSRC=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
endif()
