// Empty on purpose: the object library marchlab_catch_pch compiles it so that CMake builds the
// Catch2 precompiled header that every test binary reuses (tests/CMakeLists.txt).
