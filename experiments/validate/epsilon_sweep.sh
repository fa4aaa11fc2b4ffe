#!/usr/bin/env bash
# The epsilon experiment: depth error and steps per ray of the marcher against the exact
# reference, over the hit threshold eps (1e-2 ... 1e-7) and the minimum step, including the
# paper's own settings. Writes results/validation/epsilon/{epsilon.csv,epsilon.png,README.md}.
# Usage: bash experiments/validate/epsilon_sweep.sh [BUILD_DIR] [SIZE]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
size=${2:-256}
out=results/validation/epsilon
scenes="scenes/spheres.json scenes/primitives.json scenes/csg.json scenes/boxes.json"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

run() { # label eps min_step extra...
  local label=$1 eps=$2 min_step=$3
  shift 3
  "./$build/marchlab" validate $scenes --width "$size" --height "$size" --eps "$eps" --min-step "$min_step" \
    "$@" --quiet --out "$work/$label" >/dev/null
  /usr/bin/python3 - "$label" "$eps" "$min_step" "$work/$label/summary.json" >>"$work/rows.csv" <<'PY'
import json, sys
label, eps, min_step, path = sys.argv[1:]
for s in json.load(open(path))["scenes"]:
    name = s["scene"].split("/")[-1].removesuffix(".json")
    p = s["pairs"][0]  # marcher / embree
    print(",".join(map(str, [label, eps, min_step, name, s["mean_steps"], p["mask_disagreement_percent"],
                             p["dz"]["median"], p["dz"]["p99"], p["dz"]["max"], p["dz_relative"]["p99"],
                             p["normal_deg"]["p99"]])))
PY
}

echo "setting,eps,min_step,scene,mean_steps,mask_percent,dz_median,dz_p99,dz_max,dz_p99_relative,normal_p99_deg" >"$work/rows.csv"
for eps in 1e-2 1e-3 1e-4 1e-5 1e-6 1e-7; do
  run "eps=$eps" "$eps" 0
  run "eps=$eps min_step=1e-3" "$eps" 1e-3
done
# The paper's own settings: machine epsilon, min step 1e-3, t_max 1000, normal h 1e-3.
run "paper" 1.1920929e-07 1e-3 --preset paper
mv "$work/rows.csv" "$out/epsilon.csv"
/usr/bin/python3 experiments/validate/epsilon_plot.py "$out/epsilon.csv" "$out/epsilon.png"
{
  echo "# Epsilon experiment"
  echo
  echo "The marcher's depth error against the exact Embree reference, and its steps per ray, as the hit"
  echo "threshold eps and the minimum step vary; every other parameter is the precise preset's"
  echo "(t_max 100, 1000 steps, normal h 1e-4), except the row \`paper\`, which is the paper preset."
  echo "Pixel centres, ${size}x${size}, on $scenes."
  echo
  echo "- command: \`bash experiments/validate/epsilon_sweep.sh $build $size\`"
  echo "- commit: \`$(bash experiments/common/source_commit.sh)\`"
  echo "- host: $(hostname), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) hardware threads"
  echo "- data: [epsilon.csv](epsilon.csv)"
  echo
  echo "![epsilon](epsilon.png)"
  echo
  echo "| setting | scene | steps/ray | mask % | p99 \|dZ\| | max \|dZ\| | p99 normal ° |"
  echo "| --- | --- | --- | --- | --- | --- | --- |"
  tail -n +2 "$out/epsilon.csv" | awk -F, '{printf "| %s | %s | %.1f | %.4f | %.2e | %.2e | %.3f |\n", $1, $4, $5, $6, $8, $9, $11}'
} >"$out/README.md"
echo "epsilon_sweep: wrote $out/README.md"
