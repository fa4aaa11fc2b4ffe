#!/usr/bin/env bash
# The GPU half of issue 6, in one go on a machine with an NVIDIA GPU:
#   1. nvidia-smi (which GPU and driver)                      -> OUTDIR/nvidia-smi.txt
#   2. the minimal build (MARCHLAB_MINIMAL: marcher, CUDA backend, `marchlab speedup`, GPU
#      tests) into build-gpu/, with .gpu-deps/ if present    -> OUTDIR/build.log
#   3. the CTest tests cuda_gpu_agrees_with_cpu (a skip, no usable GPU, stops the script) and
#      cuda_kernel_resources (registers, occupancy, refused blocks) -> OUTDIR/test.log
#   4. marchlab speedup (the paper's Table 1, ncu metrics where ncu is installed)
#                                                             -> OUTDIR/speedup/, speedup.log
# Every step runs under `timeout`, sized so that the whole script ends within 8 minutes on one
# GPU with a 16-core host: it keeps a deadline and gives each step at most what is left. A
# failure stops the script with one line saying which step and where its log is, except a
# disagreement of the GPU with the CPU: the table is still measured, and the script fails last.
#
# Usage: experiments/gpu/run.sh OUTDIR   (MARCHLAB_BUILD=dir overrides build-gpu)
#
# On a GPU machine without marchlab's Debian packages or network: run
# experiments/gpu/fetch_deps.sh on a Debian 12 machine first, copy the checkout with .gpu-deps/
# there, and carry OUTDIR back as one file (results/speedup/README.md has the steps):
#   bash experiments/gpu/run.sh /tmp/gpu; rc=$?; tar czf gpu-run.tgz -C /tmp/gpu .; exit $rc
set -euo pipefail

if [[ $# -ne 1 ]]; then
    echo "usage: $0 OUTDIR" >&2
    exit 2
fi
cd "$(dirname "$0")/../.."
mkdir -p "$1"
out=$(cd "$1" && pwd)
build=${MARCHLAB_BUILD:-build-gpu}
deadline=$((SECONDS + 470)) # 8 minutes less a margin for the script itself

log() { echo "[gpu/run.sh $(date +%H:%M:%S)] $*" | tee -a "$out/run.log"; }
fail() {
    log "FAIL: $*"
    exit 1
}
# Seconds for the next step: its own cap, or what is left before the deadline if less.
allow() {
    local left=$((deadline - SECONDS))
    ((left < $1)) && echo "$left" || echo "$1"
}

# The CUDA toolkit's tools (ncu, nvcc) are often installed but not on PATH.
export PATH="$PATH:/usr/local/cuda/bin"
# GLM, oneTBB, CLI11 and nlohmann-json unpacked by fetch_deps.sh, where the machine lacks them.
deps="$PWD/.gpu-deps/root/usr"
if [[ -d "$deps" ]]; then
    export CMAKE_PREFIX_PATH="$deps${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
    export LD_LIBRARY_PATH="$deps/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
: >"$out/run.log"
log "output in $out, build in $build"

# 1. The GPU and its driver.
command -v nvidia-smi >/dev/null ||
    fail "nvidia-smi is not on PATH: this machine has no NVIDIA driver, so there is no GPU to time"
if ! timeout 30 nvidia-smi >"$out/nvidia-smi.txt" 2>&1; then
    fail "nvidia-smi failed, no usable GPU: $(tail -n 1 "$out/nvidia-smi.txt")"
fi
timeout 30 nvidia-smi --query-gpu=name,driver_version,clocks.max.sm,memory.total \
    --format=csv >>"$out/nvidia-smi.txt" 2>&1 || true
log "GPU: $(timeout 30 nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | head -n 1)"
if command -v ncu >/dev/null; then log "ncu: $(command -v ncu)"; else log "ncu: not found"; fi

# 2. Build (Release, minimal, with the CUDA backend).
t=$(allow 270)
log "building (limit ${t}s)$([[ -d "$deps" ]] && echo ", dependencies from .gpu-deps")"
if ! timeout "$t" bash -c "cmake -S . -B '$build' -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DMARCHLAB_MINIMAL=ON && cmake --build '$build' --parallel $(nproc)" \
    >"$out/build.log" 2>&1; then
    fail "build failed or ran over ${t}s: see $out/build.log ($(tail -n 1 "$out/build.log"))"
fi
grep -q '^CMAKE_CUDA_COMPILER:.*nvcc' "$build/CMakeCache.txt" ||
    fail "$build was configured without nvcc: no CUDA backend (see $out/build.log)"

# 3. GPU and CPU images agree, and the kernel's resources are as the runtime says. ctest counts
# a skip (exit 77: no usable GPU) as success, so the result line itself must say Passed. A skip
# stops here; a disagreement fails the script after the table; a resources failure is only
# reported.
t=$(allow 60)
log "testing cuda_gpu_agrees_with_cpu and cuda_kernel_resources (limit ${t}s)"
timeout "$t" ctest --test-dir "$build" -R '^cuda_(gpu_agrees_with_cpu|kernel_resources)$' \
    --output-on-failure --timeout "$t" >"$out/test.log" 2>&1 || true
disagree=""
if ! grep -Eq 'cuda_gpu_agrees_with_cpu \.+ +Passed' "$out/test.log"; then
    grep -Eq 'cuda_gpu_agrees_with_cpu \.+\*+Skipped' "$out/test.log" &&
        fail "cuda_gpu_agrees_with_cpu skipped: no usable GPU (see $out/test.log)"
    disagree="cuda_gpu_agrees_with_cpu did not pass: see $out/test.log"
    log "WARNING: $disagree; measuring the table anyway"
fi
grep -Eq 'cuda_kernel_resources \.+ +Passed' "$out/test.log" ||
    log "WARNING: cuda_kernel_resources did not pass: see $out/test.log"

# 4. The speedup table. ncu gets what is left after the CPU rows and GPU timings (about a
# minute on a 16-core host), so the table is written even when profiling is slow.
t=$(allow 400)
((t >= 90)) || fail "only ${t}s left for marchlab speedup"
log "marchlab speedup (limit ${t}s)"
if ! timeout "$t" "$build/marchlab" speedup scenes/spheres.json --out "$out/speedup" \
    --ncu-timeout 60 --ncu-budget $((t - 75)) >"$out/speedup.log" 2>&1; then
    fail "marchlab speedup failed or ran over ${t}s: see $out/speedup.log"
fi
grep -q '"gpu_rows": true' "$out/speedup/meta.json" ||
    fail "marchlab speedup wrote no GPU rows: see $out/speedup/table.md"
[[ -z "$disagree" ]] || fail "$disagree (the table was written: $out/speedup/table.md)"
log "done in ${SECONDS}s: $out/speedup/table.md"
