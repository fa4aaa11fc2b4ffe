# sdfcheck: the marcher's distance functions against true distances (Embree closest-point
# queries on reference/'s exact meshes, closed forms, exact CSG, numeric zero sets), and
# function surfaces' Lipschitz bounds, balls and values (function_check.h). The
# `marchlab sdfcheck` subcommand lives in cli/.
add_library(marchlab_sdfcheck STATIC catalogue.cpp csg_distance.cpp double_expression.cpp
            function_check.cpp mesh_distance.cpp report.cpp sampling.cpp sdfcheck.cpp
            zero_set_distance.cpp)
target_include_directories(marchlab_sdfcheck PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_sdfcheck PUBLIC marchlab_marcher marchlab_reference TBB::tbb
                      glm::glm)
