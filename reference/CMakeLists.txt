# Independent reference renderers. They read scenes/ and write experiments/image/, and never
# include marcher/. POV-Ray is an external program (`povray`, found on PATH at run time), so
# its exporter and runner need nothing at build time.
find_package(embree 3 REQUIRED)

add_library(marchlab_reference STATIC
  common/view.cpp
  common/similarity.cpp
  embree/interval.cpp
  embree/solid.cpp
  embree/tracer.cpp
  embree/render_embree.cpp
  common/run_program.cpp
  common/work_dir.cpp
  povray/sdl_writer.cpp
  povray/povray_runner.cpp
  povray/render_povray.cpp)
target_include_directories(marchlab_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_reference PUBLIC marchlab_scenes marchlab_image glm::glm TBB::tbb embree)
