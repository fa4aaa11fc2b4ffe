#!/usr/bin/env bash
# The minimal build (MARCHLAB_MINIMAL, what experiments/gpu/run.sh builds on GPU machines that
# have none of marchlab's other packages) still configures, builds and writes a speedup table.
# Without it being checked here, a dependency added to the speedup path would first show on
# the one scarce GPU run. CUDA is left out (the full build compiles it); this checks the
# minimal target graph and that `marchlab speedup` runs from it. It also checks that a
# machine whose nvcc cannot compile gets a build without CUDA and a line saying why, not a
# failed configure: the nvcc found here (CUDACXX) is one that always fails.
#
# The compile flags are the Release build's, and BUILD_DIR lies as deep below SOURCE_DIR as
# that build (tests/CMakeLists.txt passes build-minimal beside build/): ccache rewrites paths
# relative to the build directory, so the compiles the two share come from its cache.
#
# Usage: tests/minimal_build_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
rm -rf "$build"
mkdir -p "$build/fake-nvcc"
log=$build/test.log
printf '#!/bin/sh\necho "nvcc: broken on purpose" >&2\nexit 1\n' >"$build/fake-nvcc/nvcc"
chmod +x "$build/fake-nvcc/nvcc"
CUDACXX="$build/fake-nvcc/nvcc" cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DMARCHLAB_MINIMAL=ON >"$log" 2>&1 || { cat "$log"; exit 1; }
grep -q 'CUDA backend: off (no working nvcc found' "$log" ||
    { echo "configure did not say why CUDA is off:"; cat "$log"; exit 1; }
cmake --build "$build" --target marchlab >>"$log" 2>&1 || { tail -30 "$log"; exit 1; }
# Only speedup is there: the other subcommands are not built.
# grep reads all of it: with -q it would stop at the match, and pipefail would fail on the
# help's SIGPIPE.
"$build/marchlab" --help | grep '^  speedup ' >/dev/null || { echo "no speedup subcommand"; exit 1; }
if "$build/marchlab" render "$src/scenes/spheres.json" -o "$build/x.png" >/dev/null 2>&1; then
    echo "the minimal build has a render subcommand"
    exit 1
fi
cd "$src"
"$build/marchlab" speedup scenes/spheres.json --sizes 16 --blocks 8x8 --spp 1 --cpu-runs 1 \
    --no-plot -q --out "$build/speedup"
for f in table.md table.csv meta.json; do
    [[ -s "$build/speedup/$f" ]] || { echo "speedup wrote no $f"; exit 1; }
done
grep -q '^| 16x16 | - | - | 1 |' "$build/speedup/table.md" || { cat "$build/speedup/table.md"; exit 1; }
echo "minimal build: configured, built and wrote a speedup table"
