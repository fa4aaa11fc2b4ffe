# speedup: the paper's Table 1 (timings, ncu metrics) and the FP32 work count. The
# `marchlab speedup` subcommand lives in cli/; the plot is drawn by speedup_plot.py.
add_library(marchlab_speedup STATIC gpu_device.cpp measure.cpp ncu_profile.cpp
            speedup_table.cpp timings.cpp work_count.cpp)
target_include_directories(marchlab_speedup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_speedup PUBLIC marchlab_marcher marchlab_run_program TBB::tbb
                      nlohmann_json::nlohmann_json)
if(MARCHLAB_HAVE_CUDA)
  target_link_libraries(marchlab_speedup PUBLIC marchlab_cuda)
endif()
