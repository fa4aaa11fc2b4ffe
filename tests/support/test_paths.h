// Where the tests find the checkout and this build's marchlab executable. Both are compiled into
// one generated source (tests/CMakeLists.txt, test_paths.cpp.in), not into every test file as
// macros: a test file then does not depend on where the checkout lies, and ccache serves it to
// every clone.
#pragma once

namespace test {

extern const char* const kSourceDir;      // the repository's root, absolute
extern const char* const kMarchlabBinary; // the marchlab executable of this build, absolute

} // namespace test
