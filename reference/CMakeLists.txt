# Independent reference renderers. They read scenes/ and write image/, and never
# include marcher/. POV-Ray and Blender are external programs (`povray`, `blender`, found on
# PATH at run time), so their exporters and runners need nothing at build time.

# Running external programs under a time limit: the references', and ncu's and the plot's for
# marchlab speedup, which the minimal build (CMakeLists.txt) also has.
add_library(marchlab_run_program STATIC common/run_program.cpp common/work_dir.cpp)
target_include_directories(marchlab_run_program PUBLIC ${PROJECT_SOURCE_DIR})
if(MARCHLAB_MINIMAL)
  return()
endif()

find_package(embree 3 REQUIRED)

# Blender's scene builder is built into marchlab as a string, so the binary works from any
# folder; editing the script re-runs this.
file(READ blender/build_scene.py BUILD_SCENE_PY)
configure_file(blender/build_scene_py.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/reference/blender/build_scene_py.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS blender/build_scene.py)

add_library(marchlab_reference STATIC
  common/view.cpp
  common/similarity.cpp
  embree/interval.cpp
  embree/solid.cpp
  embree/tracer.cpp
  embree/render_embree.cpp
  povray/sdl_format.cpp
  povray/material_writer.cpp
  povray/expression_writer.cpp
  povray/csg_writer.cpp
  povray/isosurface_writer.cpp
  povray/sdl_writer.cpp
  povray/povray_runner.cpp
  povray/render_povray.cpp
  blender/scene_export.cpp
  blender/blender_runner.cpp
  blender/render_blender.cpp)
target_include_directories(marchlab_reference PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(marchlab_reference PUBLIC marchlab_run_program marchlab_scenes marchlab_image_file
                      glm::glm TBB::tbb embree)
