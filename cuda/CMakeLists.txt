# CUDA kernels and launches only; everything they compute comes from marcher/.
add_library(marchlab_cuda STATIC render_cuda.cu)
target_include_directories(marchlab_cuda PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_cuda PUBLIC marchlab_marcher PRIVATE CUDA::cudart_static)
target_compile_definitions(marchlab_cuda PUBLIC MARCHLAB_HAVE_CUDA=1)
# GLM's constexpr functions are host functions to nvcc without relaxed constexpr; its defaulted
# constructors warn (20012) in every translation unit. Device code must not touch double, and a
# register spill is a performance bug: ptxas turns either into a build error, so CI (which has
# nvcc but no GPU) enforces both. --fmad=false: no fused multiply-adds, as on the CPU (the top
# CMakeLists.txt says why); division and sqrt are IEEE-rounded, nvcc's default.
target_compile_options(marchlab_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012 --fmad=false
  -Xptxas=--warn-on-double-precision-use,--warn-on-spills,--warning-as-error>)
