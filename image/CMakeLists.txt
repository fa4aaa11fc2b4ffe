# The image layer, at the bottom beside scenes/: the planes every renderer fills and the view
# it writes them through (no dependencies), and their files (OpenImageIO) as a separate
# library, so that the marcher and the minimal build need no OpenImageIO.
add_library(marchlab_image STATIC aov_image.cpp)
target_include_directories(marchlab_image PUBLIC ${PROJECT_SOURCE_DIR})

if(NOT MARCHLAB_MINIMAL)
  add_library(marchlab_image_file STATIC image_file.cpp)
  target_link_libraries(marchlab_image_file PUBLIC marchlab_image OpenImageIO::OpenImageIO)
endif()
