// Provenance of this binary, generated at build time by cmake/build_info.cmake.
#pragma once

namespace build_info {
extern const char* const commit;     // experiments/common/source_commit.sh at build time
extern const char* const compiler;   // e.g. "GNU 12.2.0"
extern const char* const flags;      // optimisation flags of the build
extern const char* const build_type; // e.g. "Release"
} // namespace build_info
