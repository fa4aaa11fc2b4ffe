# What makes the build and the test suite fast on a 2-core machine, none of it changing what is
# compiled (each measured: README, "Test suite timings").
#
# ccache, with its cache outside the tree (ccache's own default, ~/.cache/ccache). Paths under
# the source tree are hashed relative to it and the build directory is not hashed, so a fresh
# clone anywhere, and each of the Release, sanitizer and minimal builds, reuses what an earlier
# one compiled. The sloppiness lets it cache compiles that use precompiled headers.
option(MARCHLAB_CCACHE "Compile through ccache when it is installed" ON)
find_program(MARCHLAB_CCACHE_PROGRAM ccache)
if(MARCHLAB_CCACHE AND MARCHLAB_CCACHE_PROGRAM)
  set(launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${MARCHLAB_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${launcher})
  set(CMAKE_CUDA_COMPILER_LAUNCHER ${launcher})
endif()

# Link only the shared libraries a program uses: without it every test process of the clang
# build loaded 262 of them (0.94 s a start under the sanitizers, 0.13 s with it).
add_link_options(-Wl,--as-needed)

# mold links the large sanitizer and debug-info binaries several times faster than ld.bfd.
find_program(MARCHLAB_MOLD mold)
if(MARCHLAB_MOLD)
  add_link_options(-fuse-ld=mold)
endif()

# ccache can cache compiles that use clang's precompiled headers only without their timestamp.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:SHELL:-Xclang -fno-pch-timestamp>")
endif()
