#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every test through CTest; then
# the same suite again in a clang build under AddressSanitizer and UndefinedBehaviorSanitizer
# (any report fails the test that triggered it), which also runs the scene fuzzer for 60 s.
set -euo pipefail
cd "$(dirname "$0")/.."
bash experiments/install_deps.sh
bash experiments/build.sh build
(cd build && ctest --output-on-failure --parallel "$(nproc)" --timeout 600)

# -O1 keeps the sanitized suite fast enough; no CUDA or benchmarks there (nothing to check).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DMARCHLAB_SANITIZE=ON -DMARCHLAB_CUDA=OFF \
  -DMARCHLAB_BENCHMARKS=OFF >/dev/null
cmake --build build-asan --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-asan && ctest --output-on-failure --parallel "$(nproc)" --timeout 900)
