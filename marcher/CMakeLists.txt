# The core: header-only host+device marcher code, plus the host-only compiler and CPU renderer.
add_library(marchlab_marcher STATIC bounds.cpp camera.cpp compile.cpp expr_compile.cpp render_cpu.cpp
            trace_batch.cpp)
target_include_directories(marchlab_marcher PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_marcher PUBLIC marchlab_scenes marchlab_image glm::glm TBB::tbb)
