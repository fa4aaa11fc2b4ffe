#!/usr/bin/env bash
# Where a frame's time goes: samples the timing scene (spheres.json, 1024x1024, 8 spp, one
# thread) with Linux perf (cpu-clock, every 250 us) for the precise preset and for plain sphere
# tracing, each with the SIMD paths on and off (MARCHLAB_SIMD=off keeps the batched scalar
# path in the same binary: the before and after of issue 18), and writes
# results/perf/profile.md: the share of the samples in each stage of the pipeline (camera rays,
# clipping, march state, distances, refinement, normals, shading, image writing, start-up) by
# the sampled function's name (experiments/bench/profile_table.py holds the table of names).
#
#   bash experiments/bench/profile.sh [BUILD_DIR]      (default: build/ in the repository)
#
# Needs perf (Debian's linux-perf, installed here if missing) and a Release build. Timings mean
# something only on an otherwise idle machine.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
[[ "$build" = /* ]] || build="$PWD/$build"
invocation="bash experiments/bench/profile.sh${1:+ $1}"
cd "$root"
if ! command -v perf >/dev/null; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends linux-perf
fi
cmake --build "$build" --target marchlab
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

frame=(scenes/spheres.json --width 1024 --height 1024 --spp 8 --threads 1 -q)
declare -A flags=([precise]="" [plain]="--omega 1 --no-bounds --no-clip")
rows=()
for preset in precise plain; do
    for simd in on off; do
        name="$preset-simd-$simd"
        # shellcheck disable=SC2086 # the flags are words
        MARCHLAB_SIMD=$simd perf record -q -e cpu-clock -F 4000 -o "$work/$name.data" -- \
            "$build/marchlab" render "${frame[@]}" ${flags[$preset]} -o "$work/$name.png" \
            --stats-json "$work/$name.json" >/dev/null 2>&1
        perf report -i "$work/$name.data" --no-children --sort dso,symbol --stdio -q \
            2>/dev/null >"$work/$name.txt"
        rows+=("--run=$name:$work/$name.txt:$work/$name.json:${flags[$preset]}")
    done
done
/usr/bin/python3 experiments/bench/profile_table.py --out results/perf/profile.md \
    --command "$invocation" --frame "marchlab render ${frame[*]}" "${rows[@]}"
echo "profile.sh: wrote results/perf/profile.md"
