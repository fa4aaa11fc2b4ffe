#!/usr/bin/env bash
# The scale study (issue 17, items 3 and 4): how load, compile and render time, steps per ray,
# SDF leaf visits per evaluation and peak memory grow with the number of primitives n, for the
# marcher (--backend cpu) and the Embree reference (--backend embree) on the same threads.
#
#   bash experiments/scale/run.sh BUILD OUTDIR [N...]
#   bash experiments/scale/run.sh build results/scale            # n = 10 ... 100,000
#   SCALE_KINDS=spheres bash experiments/scale/run.sh build /tmp/s 10 100
#
# For each kind (spheres, boxes, mixed; SCALE_KINDS picks) and n it generates a scene with
# experiments/scale/gen_scene.py (seed SCALE_SEED, default 1) into a scratch folder
# (SCALE_SCRATCH, default BUILD/scale-scratch, not committed), renders it at 512x512, 1 spp,
# SCALE_THREADS threads (default: all hardware threads) with each backend under GNU time
# (/usr/bin/time: peak resident memory), SCALE_REPEAT times (default 3; the table takes the
# median render time), plus Embree on a 1x1 image as often (its device and BVH build and one
# ray: Embree's build is inside its render time). A render the marcher refuses (nonzero exit)
# is recorded once with its one-line message, and the run goes on; likewise a render stopped
# after SCALE_TIMEOUT seconds (default 600). Then `marchlab validate` on the 10,000-sphere
# scene against Embree with --floors (when spheres and 10000 are in the run). Writes
# OUTDIR/scale.json (every number and where it came from), OUTDIR/README.md (the tables and
# the issue's floors) and OUTDIR/scale.png (log-log render time against n) through
# experiments/scale/scale_table.py, and OUTDIR/validate/ (validate's summary) when it ran.
#
# Timings mean something only on an otherwise idle machine; the README records how much CPU
# other processes took during the renders.
set -euo pipefail

if [[ $# -lt 2 ]]; then
    echo "usage: bash experiments/scale/run.sh BUILD OUTDIR [N...]" >&2
    exit 2
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build_arg=$1 out_arg=$2
shift 2
ns=("$@")
[[ ${#ns[@]} -gt 0 ]] || ns=(10 100 1000 10000 100000)
invocation="bash experiments/scale/run.sh $build_arg $out_arg${*:+ $*}"
build=$build_arg out=$out_arg
[[ "$build" = /* ]] || build="$PWD/$build"
[[ "$out" = /* ]] || out="$PWD/$out"
marchlab="$build/marchlab"
if [[ ! -x "$marchlab" ]]; then
    echo "run.sh: $marchlab not found: build it first (bash experiments/build.sh $build_arg)" >&2
    exit 1
fi
for n in "${ns[@]}"; do
    [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "run.sh: n must be a positive integer, got '$n'" >&2; exit 2; }
done
kinds=(${SCALE_KINDS:-spheres boxes mixed})
for kind in "${kinds[@]}"; do
    case $kind in spheres | boxes | mixed) ;; *)
        echo "run.sh: SCALE_KINDS: unknown kind '$kind' (spheres, boxes, mixed)" >&2; exit 2 ;;
    esac
done
threads=${SCALE_THREADS:-$(nproc)}
repeat=${SCALE_REPEAT:-3}
seed=${SCALE_SEED:-1}
limit=${SCALE_TIMEOUT:-600} # seconds one render may take before it is stopped and recorded
if [[ ! -x /usr/bin/time ]]; then
    echo "run.sh: /usr/bin/time (GNU time) not found: apt-get install time" >&2
    exit 1
fi
scratch=${SCALE_SCRATCH:-$build/scale-scratch}
[[ "$scratch" = /* ]] || scratch="$PWD/$scratch"
# Debian's python3 (matplotlib for the plot) where a PATH one (pyenv) may lack it.
python=/usr/bin/python3
[[ -x $python ]] || python=python3
cd "$root"
rm -rf "$scratch/scenes" "$scratch/runs" "$scratch/validate" # this script's own, nothing else
mkdir -p "$scratch/scenes" "$scratch/runs" "$out"
t_start=$(date +%s.%N)

machine_busy() { # CPU seconds the whole machine has spent busy (/proc/stat)
    awk -v hz="$(getconf CLK_TCK)" '/^cpu /{print ($2 + $3 + $4 + $7 + $8 + $9) / hz}' /proc/stat
}

# One line per process in runs.tsv: kind n backend rep rc rss_kib wall_s user_s sys_s
# other_cpu_s stats_json message
runs=$scratch/runs.tsv
: >"$runs"
# measure KIND N BACKEND REP SCENE: one render; returns its exit status.
measure() {
    local kind=$1 n=$2 backend=$3 rep=$4 scene=$5
    local base="$scratch/runs/$kind-$n-$backend-$rep" rc=0 b0 b1 msg="" size=512 real=$backend
    # embree-1x1: Embree on one pixel, whose time is its device and BVH build plus one ray.
    [[ $backend != embree-1x1 ]] || size=1 real=embree
    rm -f "$base.json" "$base.time"
    b0=$(machine_busy)
    /usr/bin/time -f '%M %e %U %S' -o "$base.time" timeout "$limit" \
        "$marchlab" render "$scene" --width "$size" --height "$size" --spp 1 --threads "$threads" \
        --backend "$real" -q -o "$base.png" --stats-json "$base.json" \
        >"$base.out" 2>"$base.err" || rc=$?
    b1=$(machine_busy)
    # GNU time writes "Command exited with non-zero status N" before its format line.
    read -r rss wall user sys < <(tail -n 1 "$base.time")
    other=$(awk -v b0="$b0" -v b1="$b1" -v u="$user" -v s="$sys" \
        'BEGIN { o = (b1 - b0) - (u + s); if (o < 0) o = 0; printf "%.2f", o }')
    if [[ $rc -ne 0 ]]; then
        msg=$(grep -m 1 'marchlab: error' "$base.err" || tail -n 1 "$base.err" || true)
        [[ $rc -ne 124 ]] || msg="timed out after $limit s (SCALE_TIMEOUT)"
        [[ -n "$msg" ]] || msg="exit status $rc, no message"
    fi
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$kind" "$n" "$backend" "$rep" \
        "$rc" "$rss" "$wall" "$user" "$sys" "$other" "$base.json" \
        "$(printf '%s' "$msg" | tr '\t\n' '  ')" >>"$runs"
    [[ $rep -eq 1 ]] || rm -f "$base.png" # the first repetition's image is kept for the preview
    return "$rc"
}

# The process's fixed part: a one-sphere scene, once per backend (kind "baseline" in runs.tsv).
scene=${scratch#"$root"/}/scenes/baseline-1.json
python3 experiments/scale/gen_scene.py --kind spheres --n 1 --seed "$seed" -o "$scene"
for backend in cpu embree; do
    measure baseline 1 "$backend" 1 "$scene" || true
done

for kind in "${kinds[@]}"; do
    for n in "${ns[@]}"; do
        # Relative to the checkout when the scratch folder is inside it, so that the messages
        # recorded in results/ do not carry this machine's paths.
        scene=${scratch#"$root"/}/scenes/$kind-$n.json
        python3 experiments/scale/gen_scene.py --kind "$kind" --n "$n" --seed "$seed" -o "$scene"
        for backend in cpu embree embree-1x1; do
            for ((rep = 1; rep <= repeat; ++rep)); do
                if ! measure "$kind" "$n" "$backend" "$rep" "$scene"; then
                    echo "run.sh: $kind n=$n $backend: refused: $(tail -n 1 "$runs" | cut -f 12)" >&2
                    break # a refusal is the same every time: recorded once
                fi
            done
            echo "run.sh: $kind n=$n $backend done" >&2
        done
    done
done

# The issue's validation floor: the 10,000-sphere scene against Embree, by validate --floors.
validation=$scratch/validate.tsv
: >"$validation"
rm -rf "$out/validate"
if [[ " ${kinds[*]} " == *" spheres "* && " ${ns[*]} " == *" 10000 "* ]]; then
    scene=${scratch#"$root"/}/scenes/spheres-10000.json
    vcmd=("$marchlab" validate "$scene" --width 512 --height 512 --references embree --floors
          --threads "$threads" --out "$scratch/validate")
    rc=0
    "${vcmd[@]}" >"$scratch/validate.out" 2>"$scratch/validate.err" || rc=$?
    msg=$(grep -m 1 'marchlab: error' "$scratch/validate.err" || true)
    verdict=$(grep -m 1 '^validate: ' "$scratch/validate.out" || true)
    if [[ $rc -eq 0 ]]; then
        status=pass
    elif [[ -n "$msg" ]]; then
        status=refused
    else
        status=fail
        msg=$verdict
    fi
    if [[ -f "$scratch/validate/summary.md" ]]; then
        mkdir -p "$out/validate"
        cp "$scratch/validate/summary.md" "$scratch/validate/summary.json" "$out/validate/"
    fi
    printf '%s\t%s\t%s\t%s\n' "$status" "$rc" "$(printf '%s' "$msg" | tr '\t\n' '  ')" \
        "$build_arg/marchlab validate $scene --width 512 --height 512 --references embree --floors --threads $threads --out ${scratch#"$root"/}/validate" \
        >"$validation"
    echo "run.sh: validate spheres n=10000: $status" >&2
fi

# Previews: the spheres scene at the largest n each backend rendered, as it rendered it.
rm -f "$out"/preview-*.png
for backend in cpu embree; do
    for ((i = ${#ns[@]} - 1; i >= 0; --i)); do
        png="$scratch/runs/spheres-${ns[i]}-$backend-1.png"
        if [[ -f "$png" ]]; then
            cp "$png" "$out/preview-spheres-${ns[i]}-$backend.png"
            break
        fi
    done
done

t_end=$(date +%s.%N)
wall=$(awk -v a="$t_start" -v b="$t_end" 'BEGIN { printf "%.1f", b - a }')
"$python" experiments/scale/scale_table.py --runs "$runs" --validate "$validation" \
    --out "$out" --command "$invocation" --commit "$(bash experiments/common/source_commit.sh)" \
    --threads "$threads" --repeat "$repeat" --seed "$seed" --kinds "${kinds[*]}" \
    --ns "${ns[*]}" --wall-seconds "$wall"
echo "run.sh: wrote $out_arg/README.md, scale.json and scale.png in $wall s"
