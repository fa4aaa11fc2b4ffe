#!/usr/bin/env bash
# The configure succeeds with CUDA 13 under a FindCUDAToolkit module that, like CMake 3.25.0's,
# marks CUDA::nvToolsExt deprecated without checking that the target exists (CUDA 13 has no
# nvToolsExt library). Such a module fails every project whose minimum is 3.25 or later; this
# one's minimum is 3.22...3.25 (top CMakeLists.txt). Debian's 3.25.1 module has the guard, so
# the test makes the unguarded module from it and first shows that it does fail a 3.25 project.
#   cuda13_configure_test.sh SOURCE_DIR WORK_DIR       exit 77: skipped, with the reason
set -euo pipefail
src=$1 work=$2
nvcc=${CUDACXX:-/usr/local/cuda/bin/nvcc}
if ! [ -x "$nvcc" ]; then
  echo "skipped: no nvcc at $nvcc"
  exit 77
fi
if ls "$(dirname "$nvcc")"/../lib*/libnvToolsExt* >/dev/null 2>&1; then
  echo "skipped: this CUDA toolkit has libnvToolsExt (the failure needs one without, as CUDA 13)"
  exit 77
fi

rm -rf "$work" && mkdir -p "$work/modules" "$work/probe"
echo 'message("${CMAKE_ROOT}")' >"$work/root.cmake"
modules=$(cmake -P "$work/root.cmake" 2>&1)/Modules
guard='if(TARGET CUDA::nvToolsExt AND CMAKE_MINIMUM_REQUIRED_VERSION'
if ! grep -qF "$guard" "$modules/FindCUDAToolkit.cmake"; then
  echo "skipped: $modules/FindCUDAToolkit.cmake has no nvToolsExt guard to take out"
  exit 77
fi
for f in "$modules"/*; do ln -s "$f" "$work/modules/"; done
rm "$work/modules/FindCUDAToolkit.cmake"
sed "s/$guard/if(CMAKE_MINIMUM_REQUIRED_VERSION/" "$modules/FindCUDAToolkit.cmake" \
  >"$work/modules/FindCUDAToolkit.cmake"

# The unguarded module fails a project that declares 3.25 (the reported failure).
cat >"$work/probe/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(probe LANGUAGES CXX)
find_package(CUDAToolkit REQUIRED)
EOF
if CUDACXX=$nvcc cmake -S "$work/probe" -B "$work/probe/build" -DCMAKE_MODULE_PATH="$work/modules" \
  -DCUDAToolkit_ROOT="$(dirname "$nvcc")/.." >"$work/probe.log" 2>&1; then
  echo "FAIL: the unguarded module configured a 3.25 project, so this test shows nothing"
  exit 1
fi
grep -q "could not find TARGET CUDA::nvToolsExt" "$work/probe.log" || {
  cat "$work/probe.log"
  echo "FAIL: the 3.25 probe failed, but not on CUDA::nvToolsExt"
  exit 1
}

# marchlab configures under it, with the CUDA backend on.
if ! CUDACXX=$nvcc cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_MODULE_PATH="$work/modules" \
  -DMARCHLAB_TESTS=OFF -DMARCHLAB_BENCHMARKS=OFF >"$work/configure.log" 2>&1; then
  cat "$work/configure.log"
  echo "FAIL: marchlab's configure stopped under the unguarded FindCUDAToolkit"
  exit 1
fi
grep -q "CUDA backend: on" "$work/configure.log" || {
  cat "$work/configure.log"
  echo "FAIL: configured, but without the CUDA backend"
  exit 1
}
echo "ok: a 3.25 project fails on CUDA::nvToolsExt; marchlab configures with the CUDA backend on"
