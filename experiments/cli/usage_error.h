// Command-line errors in the house style. Every error in what was typed (an unknown option or
// command, a missing or malformed value, a value out of range) prints one line on stderr,
//   marchlab: error: render: --spp: expected an integer from 1 to 65536, got '100000'
//   marchlab: error: render: unknown option '--sp' (did you mean --spp?)
// and exits with status 2 (kUsageExit); errors found later, in a file or while running, exit
// with 1 (CommandError), an interrupt with 130. --help and --version exit 0.
#pragma once

#include <CLI/CLI.hpp>

namespace cli {

inline constexpr int kUsageExit = 2;

// Prints `e` as one line (or the help or version text it asks for) and returns the exit status.
int report_parse_error(CLI::App& app, const CLI::ParseError& e);

} // namespace cli
