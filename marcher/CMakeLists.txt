# The core: header-only host+device marcher code, plus the host-only compiler (function
# surfaces' expressions lowered by expr_compile, their Lipschitz bounds certified by interval,
# expr_enclosure and expr_lipschitz) and the CPU renderer.
add_library(marchlab_marcher STATIC bounds.cpp bvh_build.cpp camera.cpp compile.cpp expr_compile.cpp
            render_cpu.cpp trace_batch.cpp interval.cpp expr_enclosure.cpp expr_lipschitz.cpp)
target_include_directories(marchlab_marcher PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_marcher PUBLIC marchlab_scenes marchlab_image glm::glm TBB::tbb)

# The explicit-SIMD interpreter (simd_eval.h) and ray clipping (simd_clip.h): Google Highway,
# host only (no .cu file includes them). Compiled for the x86-64 baseline, not -march=native,
# so that foreach_target.h builds every target (the one-lane SCALAR, SSE4, AVX2, AVX3) and the
# dispatcher picks the best at run time; with -march=native Highway would build the native
# target alone and no fallback could be tested.
# SSSE3 is left out (SSE4 covers every x86-64 CPU since 2008; one target less to compile).
# The inline scalar helpers these files share with others (glm) compute the same IEEE values
# whichever -march compiled them: -ffp-contract=off holds for them too.
# The minimal build (GPU machines, which carry no Debian packages in) may lack Highway: there
# simd_eval_none.cpp stands in, covering no program, and simd_clip_none.cpp loops the scalar
# clipping; every other build requires it.
if(MARCHLAB_MINIMAL)
  find_package(hwy 1.0 CONFIG QUIET)
else()
  find_package(hwy 1.0 CONFIG REQUIRED)
endif()
if(hwy_FOUND)
  target_sources(marchlab_marcher PRIVATE simd_eval.cpp simd_clip.cpp simd_march.cpp
              simd_gradient.cpp)
  # trace_batch.cpp marches in simd_march.h's lanes only where Highway is (no stand-in)
  target_compile_definitions(marchlab_marcher PRIVATE MARCHLAB_HAVE_HIGHWAY=1)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    # The sanitizer build (clang, ASan + UBSan) took 2.5 minutes for simd_eval.cpp with all four
    # targets: it keeps the best and the scalar one; the Release build tests all four.
    set(disabled "HWY_SSSE3")
    if(MARCHLAB_SANITIZE)
      set(disabled "HWY_SSSE3|HWY_SSE4|HWY_AVX2")
    endif()
    set_source_files_properties(simd_eval.cpp simd_clip.cpp simd_march.cpp simd_gradient.cpp
                                PROPERTIES
                                COMPILE_OPTIONS "-march=x86-64"
                                COMPILE_DEFINITIONS "HWY_DISABLED_TARGETS=(${disabled})")
  endif()
  target_link_libraries(marchlab_marcher PRIVATE hwy::hwy)
  message(STATUS "SIMD interpreter: Highway ${hwy_VERSION}")
else()
  target_sources(marchlab_marcher PRIVATE simd_eval_none.cpp simd_clip_none.cpp)
  message(STATUS "SIMD interpreter: off (Highway not found)")
endif()
