# The core: header-only host+device marcher code, plus the host-only compiler (function
# surfaces' expressions lowered by expr_compile, their Lipschitz bounds certified by interval,
# expr_enclosure and expr_lipschitz) and the CPU renderer.
add_library(marchlab_marcher STATIC bounds.cpp bvh_build.cpp camera.cpp compile.cpp expr_compile.cpp
            render_cpu.cpp trace_batch.cpp interval.cpp expr_enclosure.cpp expr_lipschitz.cpp)
target_include_directories(marchlab_marcher PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_marcher PUBLIC marchlab_scenes marchlab_image glm::glm TBB::tbb)
