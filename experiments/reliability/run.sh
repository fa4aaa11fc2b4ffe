#!/usr/bin/env bash
# Writes results/reliability.md: every bad input and fault marchlab is tried against, how
# many, and what each produced, as observed by running them now.
#
#   bash experiments/reliability/run.sh [BUILD_DIR] [ASAN_BUILD_DIR]
#
# BUILD_DIR (default build/) holds the marchlab binary; ASAN_BUILD_DIR (default build-asan/),
# if built, holds the sanitizer build whose scene fuzzer is run for 60 s here.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
build="${1:-build}"
asan="${2:-build-asan}"
bin="$build/marchlab"
[[ -x "$bin" ]] || { echo "reliability: $bin not found; build first" >&2; exit 1; }
out=results/reliability.md
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

rows=()
# row FAULT COUNT RESULT
row() { rows+=("| $1 | $2 | $3 |"); }

# 1. The bad-scene corpus through the CLI: one error line with the file's expected message,
#    exit 1, no output file.
n=0 ok=0 bad=()
for f in tests/data/bad_scenes/*.json; do
  n=$((n + 1))
  expect=$(sed -n '1s|^// expect: ||p' "$f")
  err=$("$bin" render "$f" -o "$tmp/out.png" 2>&1 >/dev/null)
  rc=$?
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [[ $rc -eq 1 && $lines -eq 1 && "$err" == *"$expect"* && ! -e "$tmp/out.png" ]]; then
    ok=$((ok + 1))
  else
    bad+=("$(basename "$f") (exit $rc: $err)")
  fi
done
row "malformed or invalid scene files (\`tests/data/bad_scenes/\`: syntax errors, wrong types, missing and unknown keys, out-of-range numbers, degenerate cameras, deep nesting, ...)" "$n" \
  "$ok refused with exit 1, one line naming the file, the place and what was expected, no output${bad:+; unexpected: ${bad[*]}}"

# 2. Sizes beyond the limits.
r=$("$bin" render scenes/spheres.json --width 100000 -o "$tmp/a.png" 2>&1); rc=$?
row "\`--width 100000\`" 1 "exit $rc: \`${r//$'\n'/ }\`$([[ -e $tmp/a.png ]] && echo ', OUTPUT WRITTEN')"
start=$(date +%s.%N)
r=$("$bin" render scenes/spheres.json --width 32768 --height 32768 -o "$tmp/a.exr" 2>&1); rc=$?
secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
row "32768 x 32768 with an EXR (AOVs): more than this machine's memory" 1 \
  "exit $rc after $secs s: \`${r//$'\n'/ }\`$([[ -e $tmp/a.exr ]] && echo ', OUTPUT WRITTEN')"

# 2b. Command-line errors: one line naming the option, the value and the rule, exit 2.
for args in "render scenes/spheres.json -o $tmp/c.png --sp 4" \
  "render scenes/spheres.json -o $tmp/c.png --spp 100000" \
  "render scenes/spheres.json -o $tmp/c.png --eps -1" "render scenes/spheres.json" "rendr"; do
  r=$("$bin" $args 2>&1); rc=$?
  row "command line \`marchlab ${args//$tmp/TMP}\`" 1 \
    "exit $rc: \`${r//$'\n'/ }\`$([[ -e $tmp/c.png ]] && echo ', OUTPUT WRITTEN')"
done

# 3. Unwritable outputs, before any rendering (a 4096^2, 64 spp Mandelbulb would take minutes).
echo x > "$tmp/file"
what=("a missing directory" "a file where the directory should be" "a directory" \
  "an unknown extension")
i=0
for o in "$tmp/no/such/dir/x.png" "$tmp/file/x.png" "$tmp/" "$tmp/x.tiff"; do
  start=$(date +%s.%N)
  r=$(timeout 60 "$bin" render scenes/mandelbulb.json --width 4096 --height 4096 --spp 64 -o "$o" 2>&1); rc=$?
  secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  row "output path with ${what[$i]} (\`TMP/${o#"$tmp"/}\`), for a render of minutes" 1 \
    "exit $rc after $secs s: \`${r//$tmp/TMP}\`"
  i=$((i + 1))
done

# 4. Signals mid-render: the previous file at the output path stays as it was.
for sig in INT TERM; do
  echo "previous" > "$tmp/prev.png"
  "$bin" render scenes/mandelbulb.json --width 1440 --height 720 --spp 16 --threads 1 \
    -o "$tmp/prev.png" >"$tmp/log" 2>&1 &
  pid=$!
  # once marchlab has its handlers (SigCgt bit 1: SIGINT), as a user's Ctrl-C would find it
  for _ in $(seq 600); do
    m=$(awk '/^SigCgt/ {print $2}' "/proc/$pid/status" 2>/dev/null)
    [[ -n "$m" && $((0x$m & 2)) -ne 0 ]] && break
    sleep 0.1
  done
  sleep 0.5
  kill -"$sig" "$pid"
  wait "$pid"; rc=$?
  left=$(ls "$tmp" | grep -c 'prev.png.tmp' || true)
  row "SIG$sig half a second into a render over an existing file" 1 \
    "exit $rc: \`$(tail -1 "$tmp/log")\`; previous file $( [[ $(cat "$tmp/prev.png") == previous ]] && echo untouched || echo CHANGED), $left temporary files left"
done

# 5. No GPU: --backend cuda fails with one line; auto falls back and says so.
r=$("$bin" render scenes/spheres.json --width 64 --height 64 --backend cuda -o "$tmp/c.png" 2>&1); rc=$?
row "\`--backend cuda\` on a machine without a usable GPU" 1 "exit $rc: \`${r//$'\n'/ }\`"
r=$("$bin" render scenes/spheres.json --width 64 --height 64 --backend auto -o "$tmp/c.png" 2>&1); rc=$?
row "\`--backend auto\` on a machine without a usable GPU" 1 "exit $rc: \`${r//$'\n'/ }\`"

# 6. The POV-Ray reference missing, or failing (a stand-in that exits 2). Hangs are ended by
#    its time limit (--tool-timeout, 600 s by default; a hang is tried below for Blender).
r=$(env PATH=/nonexistent "$bin" render scenes/spheres.json --width 32 --height 32 --backend povray \
  -o "$tmp/p.png" 2>&1); rc=$?
row "\`--backend povray\` with no povray on PATH" 1 "exit $rc: \`${r//$'\n'/ }\`"
mkdir -p "$tmp/fake"
printf '#!/bin/sh\necho "Parse Error: something went wrong" >&2\nexit 2\n' > "$tmp/fake/povray"
chmod +x "$tmp/fake/povray"
r=$(env PATH="$tmp/fake:$PATH" "$bin" render scenes/spheres.json --width 32 --height 32 \
  --backend povray -o "$tmp/p.png" 2>&1); rc=$?
row "\`--backend povray\` with a povray that fails (exit 2)" 1 "exit $rc: \`${r//$'\n'/ }\`"

# 6b. The same for the Blender reference, and a scene it cannot mesh (a smooth blend).
r=$(env PATH=/nonexistent "$bin" render scenes/spheres.json --width 32 --height 32 --backend blender \
  -o "$tmp/b.png" 2>&1); rc=$?
row "\`--backend blender\` with no blender on PATH" 1 "exit $rc: \`${r//$'\n'/ }\`"
printf '#!/bin/sh\necho "marchlab-blender: RuntimeError: something went wrong" >&2\nexit 2\n' \
  > "$tmp/fake/blender"
chmod +x "$tmp/fake/blender"
r=$(env PATH="$tmp/fake:$PATH" "$bin" render scenes/spheres.json --width 32 --height 32 \
  --backend blender -o "$tmp/b.png" 2>&1); rc=$?
row "\`--backend blender\` with a blender that fails (exit 2)" 1 "exit $rc: \`${r//$'\n'/ }\`"
r=$("$bin" render scenes/smooth.json --width 32 --height 32 --backend blender -o "$tmp/b.png" 2>&1); rc=$?
row "\`--backend blender\` on a smooth blend" 1 "exit $rc: \`${r//$'\n'/ }\`"
printf '#!/bin/sh\nexec sleep 60\n' > "$tmp/fake/blender"
r=$(env PATH="$tmp/fake:$PATH" "$bin" render scenes/spheres.json --width 32 --height 32 \
  --backend blender --tool-timeout 2 -o "$tmp/b.png" 2>&1); rc=$?
row "\`--backend blender\` with a blender that hangs (\`--tool-timeout 2\`)" 1 "exit $rc: \`${r//$'\n'/ }\`"

# 7. The fuzzer, if the sanitizer build has it.
fuzz="$asan/tests/fuzz/scene_fuzzer"
if [[ -x "$fuzz" ]]; then
  mkdir -p "$tmp/corpus"
  "$fuzz" -max_total_time=60 -timeout=10 -rss_limit_mb=4096 -dict=tests/fuzz/scene.dict \
    -print_final_stats=1 -artifact_prefix="$tmp/crash-" "$tmp/corpus" scenes tests/data/bad_scenes \
    >"$tmp/fuzz.log" 2>&1; rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$tmp/fuzz.log")
  crashes=$(ls "$tmp" | grep -c '^crash-' || true)
  row "random and mutated scene text through loader, compiler and a 4x3 render (libFuzzer, ASan + UBSan, 60 s)" \
    "${execs:-?} inputs" "exit $rc, $crashes crashes, hangs or sanitizer reports"
else
  row "libFuzzer run" 0 "not run: $fuzz not built (bash tests/run.sh builds it)"
fi

{
  echo "# Reliability: bad inputs and faults"
  echo
  echo "Made by \`bash experiments/reliability/run.sh${1:+ $1}${2:+ $2}\`, which runs each case below now and"
  echo "records what marchlab did. The same cases are CTest tests (\`tests/scenes/bad_scenes_test.cpp\`,"
  echo "\`tests/experiments/hardening_test.cpp\`, \`scene_fuzzer_bounded_run\`), and the whole suite also"
  echo "runs under AddressSanitizer + UndefinedBehaviorSanitizer (\`build-asan/\`, \`bash tests/run.sh\`)."
  echo
  echo "- commit: \`$(bash experiments/common/source_commit.sh)\`"
  echo "- host: $(hostname), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) hardware threads, $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
  echo "- date: $(date -u +%Y-%m-%dT%H:%MZ)"
  echo
  echo "| input or fault | cases | what marchlab did |"
  echo "|---|---:|---|"
  printf '%s\n' "${rows[@]}"
} > "$out.tmp" && mv "$out.tmp" "$out"
echo "reliability: wrote $out"
