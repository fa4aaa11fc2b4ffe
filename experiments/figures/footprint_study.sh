#!/usr/bin/env bash
# The pixel-footprint study (issue 15, item 3): does a hit threshold that grows with distance,
# eps(t) = max(eps, lambda t theta), bring a 2-spp image of figures 8 and 9 closer to a
# 256-spp reference than the fixed threshold does? For each scene, at its figure size (the
# scene file's own width and height) and seed, it renders the fixed-eps reference at REF_SPP,
# then at 2 spp the fixed-eps image and one image per lambda, and measures each image's RMSE
# against the reference with OpenImageIO's idiff (linear RGB from EXR). Writes
# results/figures/footprint.md (the table, with every render's provenance) and
# results/figures/footprint_fig8.png, footprint_fig9.png (fixed, best footprint, reference).
#
# Usage: bash experiments/figures/footprint_study.sh [BUILD_DIR] [REF_SPP]
#   LAMBDAS="0.03 0.1 0.25 0.5 1 2 4"  the footprints tried
#   REUSE_REFERENCE=1      reuse the references left in BUILD_DIR/footprint_study/ by an
#                          earlier run (the table then names the reference's own commit)
# Not part of the test suite: the 256-spp references take minutes (the table says how many).
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
ref_spp=${2:-256}
lambdas=${LAMBDAS:-0.03 0.1 0.25 0.5 1 2 4}
spp=2
out=results/figures
# Kept, not a temporary folder: the references are the expensive part, and REUSE_REFERENCE
# picks them up again.
work=$build/footprint_study
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
mkdir -p "$work" "$out"
for tool in oiiotool idiff; do
  command -v "$tool" >/dev/null || {
    echo "footprint_study: $tool not found (Debian: openimageio-tools, experiments/install_deps.sh)" >&2
    exit 1
  }
done

render() { # scene label spp extra...
  local scene=$1 label=$2 n=$3
  shift 3
  "./$build/marchlab" render "scenes/$scene.json" --spp "$n" "$@" --exr-channels RGB -q \
    -o "$work/$scene.$label.exr" -o "$work/$scene.$label.png" --stats-json "$work/$scene.$label.json"
}

rmse() { # image reference: idiff's "RMS error" (idiff exits non-zero when images differ)
  (idiff "$1" "$2" || true) | awk '/RMS error/ {print $NF}'
}

rows=$work/rows.tsv
: >"$rows"
for fig in fig8:displacement fig9:mandelbulb; do
  id=${fig%%:*} scene=${fig#*:}
  if [ "${REUSE_REFERENCE:-0}" = 1 ] && [ -f "$work/$scene.ref.json" ]; then
    echo "footprint_study: $scene: reusing $work/$scene.ref.exr" >&2
  else
    echo "footprint_study: $scene: reference, $ref_spp spp" >&2
    render "$scene" ref "$ref_spp" --footprint 0
  fi
  ref=$work/$scene.ref.exr
  printf '%s\t%s\tref\t-\t%s\tyes\t0\n' "$id" "$scene" "$ref_spp" >>"$rows"
  echo "footprint_study: $scene: fixed eps and footprints $lambdas, $spp spp" >&2
  # Each also without hit refinement: refinement steps on from the march's hit to the SDF's
  # zero, up to kRefineWindow eps(t) / cos theta (marcher/refine.h), which can reach into the very detail
  # the footprint stepped over. The figures keep the preset's refinement; these rows say what
  # that costs.
  for refine in yes no; do
    flag=() suffix=""
    [ "$refine" = no ] && flag=(--no-refine) suffix=.norefine
    for l in 0 $lambdas; do
      label=$([ "$l" = 0 ] && echo fixed || echo "fp$l")$suffix
      render "$scene" "$label" "$spp" --footprint "$l" "${flag[@]}"
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$id" "$scene" "$label" "$l" "$spp" "$refine" \
        "$(rmse "$work/$scene.$label.exr" "$ref")" >>"$rows"
    done
  done
done

# The table, and for each figure the lambda of least error (printed as "ID LABEL LAMBDA" lines).
command="bash experiments/figures/footprint_study.sh $build $ref_spp"
[ -n "${LAMBDAS:-}" ] && command="LAMBDAS=\"$lambdas\" $command"
[ "${REUSE_REFERENCE:-0}" = 1 ] && command="REUSE_REFERENCE=1 $command"
best=$work/best.txt
/usr/bin/python3 - "$rows" "$work" "$out/footprint.md" "$best" "$command" \
  "$(bash experiments/common/source_commit.sh)" "$(oiiotool --version)" <<'PY'
import datetime, json, sys
rows_path, work, md_path, best_path, command, commit, oiio = sys.argv[1:]
rows = [l.rstrip("\n").split("\t") for l in open(rows_path)]
stats = {(r[1], r[2]): json.load(open(f"{work}/{r[1]}.{r[2]}.json")) for r in rows}
first = stats[(rows[0][1], rows[0][2])]
lines = [
    "# Pixel-footprint detail: fixed against growing hit threshold",
    "",
    "The march's hit threshold grows with distance when asked: eps(t) = max(eps, lambda t theta),",
    "theta the angle of one pixel (`marchlab render --footprint LAMBDA`). Each 2-spp image is",
    "compared with a reference of the same scene at its figure size and seed, rendered with the",
    "fixed threshold at many samples per pixel; RMSE is OpenImageIO's `idiff` over linear RGB",
    "(EXR), and seconds are the render's own timing (`--stats-json`: the render alone, not loading",
    "or writing). Every render uses the precise preset except for `--footprint`; the CPU is shared",
    "with other work, so the seconds compare within one run only.",
    "",
    f"- command: `{command}`",
    # The renders' own build commits (a reused reference may name an older one), then the
    # checkout's when this table was written.
    "- commit of the renders' build: "
    + ", ".join(f"`{c}`" for c in dict.fromkeys(s["build"]["commit"] for s in stats.values()))
    + f" (checkout when the table was written: `{commit}`)",
    f"- host: {first['host']}",
    f"- date: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%dT%H:%M:%SZ}",
    f"- OpenImageIO: {oiio}",
    "",
]
best = {}
for scene in dict.fromkeys(r[1] for r in rows):
    rs = [r for r in rows if r[1] == scene]
    fig = rs[0][0]
    ref = stats[(scene, "ref")]
    p = ref["parameters"]
    err = {r[2]: float(r[6]) for r in rs}
    fixed = err["fixed"]
    # Candidates for the figure: footprints with the preset's refinement, as it renders them.
    fps = [(err[r[2]], r[3], r[2]) for r in rs if r[2].startswith("fp") and r[5] == "yes"]
    b = min(fps)
    best[fig] = b
    lines += [
        f"## {fig}: `{p['scene']}`, {p['width']}x{p['height']}, seed {p['seed']}",
        "",
        f"Reference: fixed eps, {p['spp']} spp, {ref['seconds']:.1f} s "
        f"({ref['steps_per_ray']['mean']:.1f} steps/ray), rendered {ref['date']} by "
        f"`{ref['command']}`; build `{json.dumps(ref['build'])}`.",
        f"March parameters of the reference: `{json.dumps(p['march'])}`; compile options: "
        f"`{json.dumps(p['compile'])}`. The other rows differ from it in spp, `--footprint` and "
        "(where the refine column says no) `--no-refine` only.",
        "",
        "| image | footprint lambda | refine | spp | RMSE vs reference | / fixed | seconds | steps/ray | closer than fixed |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rs:
        if r[2] == "ref":
            continue
        s = stats[(scene, r[2])]
        e = err[r[2]]
        name = "fixed eps" if r[3] == "0" else "footprint"
        closer = "-" if r[3] == "0" else ("yes" if e < fixed else "**no**")
        lines.append(
            f"| {name} | {r[3]} | {r[5]} | {r[4]} | {e:.5f} | {e / fixed:.2f} | "
            f"{s['seconds']:.2f} | {s['steps_per_ray']['mean']:.1f} | {closer} |")
    worse = [l for e, l, _ in fps if e >= fixed]
    # The figure's choice: the footprint of least error where it beats the fixed threshold,
    # else none (experiments/cli/figures_command.cpp carries it).
    choice = f"lambda {b[1]}" if b[0] < fixed else "none (the fixed threshold)"
    lines += [
        "",
        f"Least error among the footprints with refinement: lambda {b[1]} (RMSE {b[0]:.5f} "
        f"against {fixed:.5f} fixed)."
        + (f" Not closer to the reference than the fixed threshold: lambda {', '.join(worse)}."
           if worse else " Every lambda tried is closer to the reference than the fixed threshold."),
        f"Choice for {fig} (`marchlab figures`' default for it): **{choice}**.",
        "",
        f"![{fig}: fixed, footprint, reference](footprint_{fig}.png)",
        "",
    ]
open(md_path, "w").write("\n".join(lines))
with open(best_path, "w") as f:
    for fig, (e, l, label) in best.items():
        f.write(f"{fig} {label} {l}\n")
PY

# Side by side: fixed (2 spp), the footprint of least error (2 spp), reference, each captioned.
while read -r id label lambda; do
  scene=$([ "$id" = fig8 ] && echo displacement || echo mandelbulb)
  caption() { # label text
    local s=$work/$scene.$1.json
    local e=${2:-}
    printf '%s' "$(jq -r '"\(.parameters.spp) spp, \(.seconds * 100 | round / 100) s"' "$s")$e"
  }
  e_fixed=$(awk -v s="$scene" '$2 == s && $3 == "fixed" {printf "%.5f", $7}' "$rows")
  e_fp=$(awk -v s="$scene" -v l="$label" '$2 == s && $3 == l {printf "%.5f", $7}' "$rows")
  w=$(jq .parameters.width "$work/$scene.ref.json")
  h=$(jq .parameters.height "$work/$scene.ref.json")
  gap=4 strip=30
  text=":size=18:color=1,1,1:font=$font"
  oiiotool "$work/$scene.fixed.png" --create "$((3 * w + 2 * gap))x$((h + strip))" 3 \
    --text:x=8:y=$((h + 22))$text "fixed eps: $(caption fixed), RMSE $e_fixed" \
    --text:x=$((w + gap + 8)):y=$((h + 22))$text "footprint lambda $lambda: $(caption "$label"), RMSE $e_fp" \
    --text:x=$((2 * (w + gap) + 8)):y=$((h + 22))$text "reference, fixed eps: $(caption ref)" \
    --paste +0+0 "$work/$scene.$label.png" --swap --paste "+$((w + gap))+0" \
    "$work/$scene.ref.png" --swap --paste "+$((2 * (w + gap)))+0" \
    --attrib Software "marchlab footprint_study.sh" --attrib "marchlab:command" "$command" \
    -o "$out/footprint_$id.png"
  echo "footprint_study: $id: least error at lambda $lambda; wrote $out/footprint_$id.png" >&2
done <"$best"
echo "footprint_study: wrote $out/footprint.md" >&2
