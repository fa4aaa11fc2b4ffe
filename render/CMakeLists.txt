# The render front end: one entry point for every renderer (the marcher on the CPU or CUDA,
# and the Embree, POV-Ray and Blender references), each filling the same image::AovImage.
# Above marcher/, cuda/ and reference/; below experiments/ and the CLI.
add_library(marchlab_render STATIC backend.cpp certified_scene.cpp resources.cpp scene_check.cpp)
target_include_directories(marchlab_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_render PUBLIC marchlab_marcher marchlab_reference marchlab_image)
if(MARCHLAB_HAVE_CUDA)
  target_link_libraries(marchlab_render PUBLIC marchlab_cuda)
endif()
