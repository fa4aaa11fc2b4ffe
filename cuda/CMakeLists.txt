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

# The fast build (render_cuda.h, Build::Fast): the same source under --use_fast_math (fused
# multiply-adds, approximate division, sqrt and transcendentals, flush-to-zero), for sm_90 and
# compute_90 PTX alone (the lent H100s and H200s, and later GPUs by JIT; on an older one it is
# refused with one line and the speedup table says it was not timed), as objects of
# marchlab_cuda, whose exact build dispatches to it.
add_library(marchlab_cuda_fast OBJECT render_cuda.cu)
target_include_directories(marchlab_cuda_fast PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_cuda_fast PRIVATE marchlab_marcher)
target_compile_definitions(marchlab_cuda_fast PRIVATE MARCHLAB_HAVE_CUDA=1 MARCHLAB_CUDA_FAST=1)
set_target_properties(marchlab_cuda_fast PROPERTIES CUDA_ARCHITECTURES 90)
target_compile_options(marchlab_cuda_fast PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -diag-suppress=20012 --use_fast_math
  -Xptxas=--warn-on-double-precision-use,--warn-on-spills,--warning-as-error>)
target_sources(marchlab_cuda PRIVATE $<TARGET_OBJECTS:marchlab_cuda_fast>)
