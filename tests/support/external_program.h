// Helpers for tests of the external renderers (POV-Ray, Blender): whether the real program is
// installed (where it is not, a test that needs it warns, and CTest reports it skipped through
// SKIP_REGULAR_EXPRESSION in tests/CMakeLists.txt), stand-in programs that fail or hang in
// chosen ways, and a PATH without the real one.
#pragma once

#include "reference/common/run_program.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace test {

// Whether `program` is on PATH; warns once per calling test when it is not (the warning's
// words are what CTest matches to report the test skipped).
inline bool have_program(const std::string& program) {
    if (!reference::find_program(program).empty()) return true;
    WARN(program << " is not installed (apt-get install " << program << "): its checks not run");
    return false;
}

// Writes an executable shell script `name` with `body` into `dir`; returns its path.
inline std::string fake_program(const std::filesystem::path& dir, const std::string& name,
                                const std::string& body) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
    return path;
}

// Sets PATH for the lifetime of the object, then restores it.
class ScopedPath {
public:
    explicit ScopedPath(const std::string& path)
        : saved_(std::getenv("PATH") ? std::getenv("PATH") : "") {
        ::setenv("PATH", path.c_str(), 1);
    }
    ~ScopedPath() { ::setenv("PATH", saved_.c_str(), 1); }
    ScopedPath(const ScopedPath&) = delete;
    ScopedPath& operator=(const ScopedPath&) = delete;

private:
    std::string saved_;
};

} // namespace test
