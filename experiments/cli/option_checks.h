// Validators for command-line values whose failures read as the rest of marchlab's errors:
// "expected an integer from 1 to 65536, got 100000". CLI11's own (Range, PositiveNumber)
// print their bounds with every digit of a float's limits and say "Value x not in range".
// CLI11 puts the option's name in front ("--spp: expected ..."), and main() prints the line.
// The numeric ones hand the value on as they read it (in decimal): give them with transform(),
// not check(), which would drop that and let CLI11 read "010" as octal.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace cli {

// An integer in [lo, hi]. An accepted value is handed on in decimal ("010" is ten, as it reads).
CLI::Validator int_range(long long lo, long long hi);

// A finite number in [lo, hi].
CLI::Validator number_range(double lo, double hi);

// A finite number > 0, or >= 0.
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// One of `allowed`, with the closest as a suggestion when the value is misspelt.
CLI::Validator one_of(std::vector<std::string> allowed);

// A comma-separated list whose items are each one of `allowed`.
CLI::Validator list_of(std::vector<std::string> allowed);

// A CUDA thread block "WxH": positive sides, at most 1024 threads in all.
CLI::Validator block_size();

} // namespace cli
