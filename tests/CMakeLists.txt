# Catch2 (v2, Debian's) tests through CTest; files mirror the sources they test.

# Where the tests find the checkout and marchlab (tests/support/test_paths.h): generated into
# one source, so that no other test file's compile depends on the checkout's path.
file(READ support/test_paths.cpp.in test_paths_in)
string(CONFIGURE "${test_paths_in}" test_paths_src @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp CONTENT "${test_paths_src}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS support/test_paths.cpp.in)
add_library(marchlab_test_paths STATIC ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp)
target_include_directories(marchlab_test_paths PUBLIC ${PROJECT_SOURCE_DIR})

# GPU against CPU images, and the render kernel's resources: each skips (exit 77) with the
# reason where no GPU is usable, as in CI.
if(MARCHLAB_HAVE_CUDA)
  add_executable(cuda_gpu_agreement cuda/gpu_agreement_test.cpp)
  target_link_libraries(cuda_gpu_agreement PRIVATE marchlab_cuda marchlab_marcher
                        marchlab_test_paths)
  add_test(NAME cuda_gpu_agrees_with_cpu COMMAND cuda_gpu_agreement)
  set_tests_properties(cuda_gpu_agrees_with_cpu PROPERTIES SKIP_RETURN_CODE 77 LABELS cuda)
  add_executable(cuda_kernel_resources cuda/kernel_resources_test.cpp)
  target_link_libraries(cuda_kernel_resources PRIVATE marchlab_cuda marchlab_marcher
                        marchlab_test_paths)
  add_test(NAME cuda_kernel_resources COMMAND cuda_kernel_resources)
  set_tests_properties(cuda_kernel_resources PROPERTIES SKIP_RETURN_CODE 77 LABELS cuda)
  # The expression evaluator as device code, under the render kernel's ptxas rules (no double,
  # no spills), so CI's build checks it without a GPU.
  add_executable(cuda_expr_eval cuda/expr_eval_device_test.cu)
  target_link_libraries(cuda_expr_eval PRIVATE marchlab_cuda marchlab_marcher CUDA::cudart_static)
  target_compile_options(cuda_expr_eval PRIVATE
    --expt-relaxed-constexpr -diag-suppress=20012 --fmad=false
    -Xptxas=--warn-on-double-precision-use,--warn-on-spills,--warning-as-error)
  add_test(NAME cuda_expr_eval_agrees_with_host COMMAND cuda_expr_eval)
  set_tests_properties(cuda_expr_eval_agrees_with_host PROPERTIES SKIP_RETURN_CODE 77 LABELS cuda)
endif()

# The minimal build (CMakeLists.txt, for GPU machines) has those alone: they need no Catch2.
if(MARCHLAB_MINIMAL)
  return()
endif()

find_package(Catch2 REQUIRED)
include(Catch)

add_library(marchlab_test_main STATIC test_main.cpp)
target_link_libraries(marchlab_test_main PUBLIC Catch2::Catch2)
# Catch2's single header is most of a test file's compile time: it is parsed once, here, and
# every test binary reuses that precompiled header (one per binary cost as much as it saved).
# test_main.cpp must see CATCH_CONFIG_MAIN before the header, so the PCH has its own target.
# GCC only: CMake hands clang the header's absolute path behind -Xclang, which ccache cannot
# rewrite, so in another clone the header and every test file that uses it missed the cache
# (35 misses, 105 s of a warm sanitizer build).
set(MARCHLAB_TEST_PCH OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(MARCHLAB_TEST_PCH ON)
  add_library(marchlab_catch_pch OBJECT catch_pch.cpp)
  target_link_libraries(marchlab_catch_pch PRIVATE Catch2::Catch2)
  target_precompile_headers(marchlab_catch_pch PRIVATE <catch2/catch.hpp>)
endif()

# One executable per layer, linking that layer (and what its tests use for truth) only; each
# Catch2 test case becomes one CTest test, labelled with its layer. Cases that run POV-Ray or
# Blender themselves (Catch2 tag [external]) are labelled `external` as well: their time is
# the external program's, so the sanitizer build leaves them out (tests/run.sh). A case whose
# external renderer is missing says so (tests/support/external_program.h) and is reported
# skipped, not passed. Hidden cases (Catch2 tags [.name], such as the minutes-long
# "[.certify]" of noise_test.cpp) stay out of CTest, as Catch2 leaves them out of a plain run.
# marchlab_test(NAME LAYER [EXTERNAL] SOURCES...): EXTERNAL when the binary has [external]
# cases (Catch2 warns about an empty test spec otherwise).
function(marchlab_test name layer)
  cmake_parse_arguments(arg "EXTERNAL" "" "" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE marchlab_test_main marchlab_test_paths)
  if(MARCHLAB_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM marchlab_catch_pch)
  endif()
  add_dependencies(${name} marchlab)
  set(skip SKIP_REGULAR_EXPRESSION "is not installed \\(apt-get install")
  if(MARCHLAB_SANITIZE)
    # Under the sanitizers a process start costs 0.65 s where OpenImageIO's 262 libraries are
    # loaded, more than most cases take: one CTest test per source file there (the failing
    # case is named in its output), and no [external] cases at all.
    foreach(source ${arg_UNPARSED_ARGUMENTS})
      get_filename_component(file ${source} NAME_WE)
      add_test(NAME "${name}: ${file}"
               COMMAND ${name} --filenames-as-tags "[#${file}]~[.]~[external]"
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      # Catch2 exits 0 when a spec matches nothing: that is a failure here.
      set_tests_properties("${name}: ${file}" PROPERTIES LABELS ${layer}
                           FAIL_REGULAR_EXPRESSION "No tests ran")
    endforeach()
    return()
  endif()
  catch_discover_tests(${name} TEST_SPEC "~[.]~[external]"
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS ${layer} ${skip})
  if(arg_EXTERNAL)
    # PROPERTIES cannot carry a list (Catch's script splits it), so the two labels are set by
    # a CTest include file read after the discovered tests.
    catch_discover_tests(${name} TEST_SPEC "[external]~[.]" TEST_LIST ${name}_external
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES ${skip})
    set(labels ${CMAKE_CURRENT_BINARY_DIR}/${name}_external_labels.cmake)
    file(WRITE ${labels} "if(${name}_external)\n"
         "  set_tests_properties(\${${name}_external} PROPERTIES LABELS \"${layer};external\")\n"
         "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels})
  endif()
endfunction()

marchlab_test(scenes_tests scenes
  scenes/loader_test.cpp
  scenes/bad_scenes_test.cpp
  scenes/expression_test.cpp
  scenes/expression_parser_test.cpp)
target_link_libraries(scenes_tests PRIVATE marchlab_scenes)
# Under the sanitizers the CLI refuses a few representative bad scenes (each process start is
# slow there); the loader test still reads every one of them in-process.
if(MARCHLAB_SANITIZE)
  target_compile_definitions(scenes_tests PRIVATE MARCHLAB_CLI_REPRESENTATIVE_ONLY=1)
endif()

marchlab_test(image_tests image
  image/image_file_test.cpp)
target_link_libraries(image_tests PRIVATE marchlab_image_file OpenImageIO::OpenImageIO)

# sdf_test.cpp takes its polyhedra's true distances from reference/common's header-only
# closest-point routine.
marchlab_test(marcher_tests marcher
  marcher/sdf_test.cpp
  marcher/csg_test.cpp
  marcher/march_test.cpp
  marcher/tracer_test.cpp
  marcher/eval_segment_test.cpp
  marcher/step_rule_test.cpp
  marcher/acceleration_test.cpp
  marcher/bvh_test.cpp
  marcher/pixel_grid_test.cpp
  marcher/camera_test.cpp
  marcher/compile_test.cpp
  marcher/render_cpu_test.cpp
  marcher/noise_test.cpp
  marcher/sdf_procedural_test.cpp
  marcher/cloud_test.cpp
  marcher/bound_vote_test.cpp
  marcher/bounds_test.cpp
  marcher/gradient_test.cpp
  marcher/refine_test.cpp
  marcher/expr_enclosure_test.cpp
  marcher/expr_eval_test.cpp
  marcher/expr_lipschitz_test.cpp
  marcher/function_surface_test.cpp
  marcher/simd_eval_test.cpp
  marcher/simd_march_test.cpp
  marcher/simd_clip_test.cpp
  marcher/simd_gradient_test.cpp)
target_link_libraries(marcher_tests PRIVATE marchlab_marcher)

# The references against hand-computed rays and each other; the image comparisons come from
# experiments/validate, the marcher's images for the isosurface checks from marcher/.
marchlab_test(reference_tests reference EXTERNAL
  reference/interval_test.cpp
  reference/tracer_test.cpp
  reference/run_program_test.cpp
  reference/sdl_writer_test.cpp
  reference/povray_isosurface_test.cpp
  reference/povray_function_test.cpp
  reference/render_povray_test.cpp
  reference/scene_export_test.cpp
  reference/render_blender_test.cpp)
target_link_libraries(reference_tests PRIVATE marchlab_reference marchlab_marcher marchlab_validate)

marchlab_test(render_tests render EXTERNAL
  render/convention_test.cpp
  render/scene_check_test.cpp)
target_link_libraries(render_tests PRIVATE marchlab_render)

marchlab_test(experiments_tests experiments
  experiments/compare_test.cpp
  experiments/ray_rounding_test.cpp
  experiments/report_test.cpp
  experiments/references_test.cpp
  experiments/cli_common_test.cpp
  experiments/cli_usage_test.cpp
  experiments/render_command_test.cpp
  experiments/march_options_test.cpp
  experiments/tracers_command_test.cpp
  experiments/check_command_test.cpp
  experiments/validate_command_test.cpp
  experiments/sdfcheck_test.cpp
  experiments/sdfcheck_function_test.cpp
  experiments/speedup_test.cpp
  experiments/regress_test.cpp
  experiments/figures_command_test.cpp
  experiments/hardening_test.cpp
  experiments/fair_embree_test.cpp
  experiments/roofline_test.cpp
  support/render_agreement_test.cpp)
target_link_libraries(experiments_tests PRIVATE marchlab_render marchlab_validate marchlab_sdfcheck
                      marchlab_speedup marchlab_regress marchlab_image_file marchlab_cli_common
                      marchlab_fair_embree marchlab_tracers)

# The longest cases of the Release build (tests/run.sh prints each one's time) carry a COST,
# as the long tests below do: CTest starts them first, and the short ones fill the other core.
if(NOT MARCHLAB_SANITIZE)
  set(costs ${CMAKE_CURRENT_BINARY_DIR}/case_costs.cmake)
  file(WRITE ${costs} "set_tests_properties(\n"
       "  [==[blender depth, normal, mask, id and colour agree with Embree within the "
       "tessellation bound on the canonical scenes]==]\n"
       "  PROPERTIES COST 30)\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${costs})
endif()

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
  set_tests_properties(regress_golden_images PROPERTIES LABELS experiments)
endif()

# The marcher's accuracy against the exact Embree reference on the canonical analytic scenes
# (issue 15's floors: p99 |dZ| <= 2e-6 of the extent, p99 normal error <= 0.005 deg, mask
# disagreement <= 0.00115 %, the 3 pixels of 512^2 it was; results/validation/precise/).
# boxes.json is judged on its own below: its ground plane runs to the horizon, where a float
# camera ray's direction alone moves the depth by more than that.
# A scene file of function surfaces (one declared bound, one "auto") renders from the CLI.
add_test(NAME render_function_scene
         COMMAND marchlab render tests/data/function_scene.json
                 -o ${CMAKE_CURRENT_BINARY_DIR}/function_scene.png
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(render_function_scene PROPERTIES LABELS experiments)
add_test(NAME validate_canonical_scenes_precise
         COMMAND marchlab validate scenes/spheres.json scenes/primitives.json scenes/csg.json
                 --width 512 --height 512 --preset precise
                 --out ${CMAKE_CURRENT_BINARY_DIR}/validation-precise
                 --max-mask-percent 0.00115 --max-id-percent 0.00115 --max-dz-p99 2e-6
                 --max-dz-ulps-p99 2 --max-normal-p99 0.005
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validate_canonical_scenes_precise PROPERTIES LABELS experiments)
# boxes.json: 4 % of its hits lie beyond t = 100 toward the horizon (none was marched before the
# precise preset lost its t_max), where the float ray's direction (resolution 6e-8 rad) moves a
# grazing hit's depth by about t 6e-8 / tan(elevation), and where a float t's own spacing
# exceeds 2e-6 of the extent (beyond t = 84): p99 |dZ| 2.0e-4 of the extent. Less the first-order
# shift of the float ray's rounding (validate's ray-rounding columns) the marcher's depths are
# within p99 1.0 float spacing of the references': that is the limit held here.
add_test(NAME validate_boxes_precise
         COMMAND marchlab validate scenes/boxes.json --width 512 --height 512 --preset precise
                 --out ${CMAKE_CURRENT_BINARY_DIR}/validation-boxes
                 --max-mask-percent 0.00115 --max-id-percent 0.00115 --max-dz-p99 5e-4
                 --max-dz-ulps-p99 2 --max-normal-p99 0.005
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validate_boxes_precise PROPERTIES LABELS experiments)

# No t_max (issue 15): hits beyond t = 100 in a corner, against references not cut off, with
# no pixel hit by one renderer only.
add_test(NAME validate_far_ground_no_t_max
         COMMAND marchlab validate tests/data/far_ground.json --preset precise
                 --references embree,povray --out ${CMAKE_CURRENT_BINARY_DIR}/validation-far-ground
                 --floors --max-mask-percent 0
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validate_far_ground_no_t_max PROPERTIES LABELS "experiments;external")

# Function surfaces against POV-Ray's isosurfaces of the same expressions (scenes/functions.json,
# its four certified examples and a declared bound), at a quarter of its size: the main job's
# run (results/validation/functions/) holds the same limits at full size.
add_test(NAME validate_functions_povray
         COMMAND marchlab validate scenes/functions.json --width 440 --height 170
                 --preset precise --references povray
                 --out ${CMAKE_CURRENT_BINARY_DIR}/validation-functions
                 --max-mask-percent 0.05 --max-id-percent 0.05 --max-dz-p99 1e-6
                 --max-dz-ulps-p99 3 --max-normal-p99 0.01
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validate_functions_povray PROPERTIES LABELS "experiments;external")

# Every pair of the four renderers on the canonical analytic scenes (issue: POV-Ray and Embree
# depths to p99 <= 1e-4 of the extent, Blender within its tessellation bound, mask agreement
# >= 99.5 % for every pair). Small images: Blender's start-up and Booleans dominate. A t_max of
# 100 for all four: Blender's planes end 1000 from the camera, and boxes.json's horizon is
# judged above.
add_test(NAME validate_four_renderers
         COMMAND marchlab validate scenes/spheres.json scenes/primitives.json scenes/csg.json
                 scenes/boxes.json --width 128 --height 128 --preset precise --t-max 100
                 --references embree,povray,blender
                 --out ${CMAKE_CURRENT_BINARY_DIR}/validation-four-way
                 --max-mask-percent 0.5 --max-dz-p99 1e-4 --min-within-bound 99.5
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The longest tests carry a COST, so that CTest starts them first and the short ones fill the
# other core (on a clean build there is no CTestCostData.txt to order by).
set_tests_properties(validate_four_renderers PROPERTIES LABELS "experiments;external" COST 40)

# The minimal build that experiments/gpu/run.sh makes on GPU machines still builds and runs
# (not in the sanitizer build: it is a build check, not a check of code).
if(NOT MARCHLAB_SANITIZE)
  # Beside the build directory when that lies directly in the checkout (build/ gives
  # build-minimal/, at the depth ccache needs to share compiles: minimal_build_test.sh),
  # inside it otherwise.
  get_filename_component(build_parent ${CMAKE_BINARY_DIR} DIRECTORY)
  if(build_parent STREQUAL PROJECT_SOURCE_DIR)
    set(minimal_dir ${CMAKE_BINARY_DIR}-minimal)
  else()
    set(minimal_dir ${CMAKE_BINARY_DIR}/minimal)
  endif()
  add_test(NAME minimal_build_runs_speedup
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/minimal_build_test.sh ${PROJECT_SOURCE_DIR}
                   ${minimal_dir})
  set_tests_properties(minimal_build_runs_speedup PROPERTIES TIMEOUT 600 LABELS house COST 60)
  # A fresh Debian 12 with CUDA 13 configures (the top CMakeLists.txt's minimum says why).
  add_test(NAME configure_with_cuda13_and_cmake_3_25
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cuda13_configure_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/cuda13-configure)
  set_tests_properties(configure_with_cuda13_and_cmake_3_25 PROPERTIES
                       LABELS house SKIP_RETURN_CODE 77 COST 10)
endif()

# cmake --install into a scratch prefix, and the installed program run from another folder
# (cmake/install.cmake; not in the sanitizer build: it checks the layout, not code).
if(NOT MARCHLAB_SANITIZE)
  add_test(NAME install_runs_from_any_folder
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install_runs_from_any_folder PROPERTIES LABELS install TIMEOUT 120)
endif()

# The house rules, which no build changes (so not again in the sanitizer build): every C++
# source is clang-formatted (.clang-format at the top), and every include runs down the layers
# of ARCHITECTURE.md (the checker first shows that it catches a planted upward include).
if(NOT MARCHLAB_SANITIZE)
  find_program(CLANG_FORMAT clang-format)
  if(CLANG_FORMAT)
    add_test(NAME clang_format
             COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSRC=${PROJECT_SOURCE_DIR}
                     -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
    set_tests_properties(clang_format PROPERTIES LABELS house)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layers_checker_catches_an_upward_include
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
                   --self-test)
  add_test(NAME layers
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(layers_checker_catches_an_upward_include layers PROPERTIES LABELS house)
endif()

# The scale study's harness (experiments/scale/, issue 17) without its renders: the scene
# generator is deterministic, its scenes load, no two of its primitives overlap (checked from
# the JSON alone), and the table script records a refused render. A few seconds; not in the
# sanitizer build (it checks the scripts, and marchlab only through `check`).
if(NOT MARCHLAB_SANITIZE)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME scale_study_harness
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/scale_test.py
                   $<TARGET_FILE:marchlab>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(scale_study_harness PROPERTIES LABELS experiments TIMEOUT 60)
endif()
