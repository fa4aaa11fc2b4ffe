# The core: header-only host+device marcher code, plus the host-only compiler, CPU renderer and
# the certification of function surfaces' Lipschitz bounds (interval, expr_*).
add_library(marchlab_marcher STATIC bounds.cpp camera.cpp compile.cpp render_cpu.cpp
            trace_batch.cpp interval.cpp expr_enclosure.cpp expr_lipschitz.cpp)
target_include_directories(marchlab_marcher PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_marcher PUBLIC marchlab_scenes marchlab_image glm::glm TBB::tbb)
