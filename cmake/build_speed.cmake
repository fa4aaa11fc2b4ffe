# What makes the build and the test suite fast on a 2-core machine, none of it changing what is
# compiled (each measured: README, "Test suite timings").
#
# ccache, with its cache outside the tree (ccache's own default, ~/.cache/ccache). Paths under
# the source tree are rewritten relative to the build directory and the build directory itself
# is not hashed, so a fresh clone anywhere reuses what an earlier clone compiled in a build
# directory at the same depth (build/, build-asan/, build-minimal/): the Release and minimal
# builds share their GCC compiles, the sanitizer build its clang ones. Not hashing the build
# directory means that a hit's line tables may name the other clone's directory. The sloppiness
# lets it cache compiles that use precompiled headers (pch_defines, time_macros) and accept a
# header newer than the compile's start (the precompiled header is written just before); ccache
# could then keep a header edited during a compile in its old form. A launcher the user set is
# kept.
option(MARCHLAB_CCACHE "Compile through ccache when it is installed" ON)
find_program(MARCHLAB_CCACHE_PROGRAM ccache)
if(MARCHLAB_CCACHE AND MARCHLAB_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${MARCHLAB_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
  if(NOT CMAKE_CUDA_COMPILER_LAUNCHER)
    set(CMAKE_CUDA_COMPILER_LAUNCHER ${launcher})
  endif()
endif()

# Link only the shared libraries a program uses: a test binary of the clang build that does not
# use OpenImageIO loaded its 262 libraries anyway (0.94 s a start under the sanitizers); now
# 6 to 7 (0.08 s). Those that use OpenImageIO still load 262 (0.65 s: tests/CMakeLists.txt).
add_link_options(-Wl,--as-needed)

# mold, when installed, links the large sanitized test binaries faster than ld.bfd.
find_program(MARCHLAB_MOLD mold)
if(MARCHLAB_MOLD)
  add_link_options(-fuse-ld=mold)
endif()
