#!/usr/bin/python3
"""Writes results/perf/README.md from the Google Benchmark JSON of bench_sdf and bench_render.

Besides the marcher's own tables: the marcher against the fair Embree baseline on the same
frames and threads (and the three images compared), and the roofline row (this CPU's FP32 peak,
the formula written out, against the marcher's achieved GFLOP/s per scene, by the project's
per-opcode flop counts).

Run by experiments/bench/run.sh (Debian's /usr/bin/python3, standard library only):

    /usr/bin/python3 experiments/bench/perf_table.py --dir results/perf \
        --command "bash experiments/bench/run.sh"

Every number in the README is read from the JSON files or computed from them, the floors'
verdicts included; only the floors themselves and the design notes' anchor are constants here.
"""

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys

# The project's floors for the timing scene (spheres.json, 1024x1024, 8 spp, precise preset).
FLOOR_SERIAL_S = 1.5  # one thread renders a frame in at most this many seconds
FLOOR_SPEEDUP = 1.8  # two threads are at least this many times faster than one
# Quoted from shared/DESIGN.md ("Anchors"/"The paper, and what its authors' code did"): the
# paper authors' serial CPU code (double precision, virtual dispatch) on one core of this
# machine class. Not measured here.
ANCHOR_AUTHORS_SERIAL_S = 3.7
# Quoted from shared/DESIGN.md ("Anchors"): Embree's single-ray API on the timing scene, on one
# core and on two of this machine class (with rtcIntersect16 packets: up to 23 and about 36, as
# the text says). Not measured here; the measured Embree rows are ours.
ANCHOR_EMBREE_MRAYS = {1: 13.0, 2: 29.0}
# Issue 7's floor: mean steps per ray on each canonical scene at least this much lower than
# plain sphere tracing.
FLOOR_STEP_CUT = 0.30
# Issue 18's floors against the fair Embree baseline (same frame, same threads): the marcher's
# Mrays/s at least this many times the baseline's, on spheres.json at 1 thread and on boxes.json.
FLOOR_FAIR = {"spheres": 1.5, "boxes": 1.0}
# The roofline's one assumption: FP32 FMA units per core, each as wide as the SIMD width read
# from /proc/cpuinfo. 2 for AMD Zen 5 (family 26: two 512-bit FMA pipes on its desktop and
# server parts) and Zen 4 (family 25: two 256-bit FMA pipes, which at 16 floats counts as 1),
# and for Intel's server cores with AVX-512 (Skylake-SP onward, two 512-bit FMA ports on most
# models). Not read from the machine: no interface reports it.
FMA_UNITS = {("AuthenticAMD", "26"): (2, "AMD Zen 5 (family 26): two 512-bit FMA pipes per core"),
             ("AuthenticAMD", "25"): (1, "AMD Zen 4 (family 25): two 256-bit FMA pipes, one "
                                         "16-float FMA per cycle")}
FMA_UNITS_DEFAULT = (2, "two FMA units per core of the full SIMD width (assumed)")
CANONICAL = ["spheres", "primitives", "csg", "smooth", "boxes"]
VARIANTS = [
    ("plain", "plain"),
    ("relax", "relaxation only"),
    ("bounds", "bounds only"),
    ("clip", "clipping only"),
    ("precise", "all (precise preset)"),
]

PRIMITIVES = [
    ("sphere", "sphere"),
    ("box", "box"),
    ("triangular_prism", "triangular prism"),
    ("capped_cylinder", "capped cylinder"),
    ("pyramid", "pyramid"),
    ("infinite_cylinder", "infinite cylinder"),
    ("plane", "plane"),
    ("perturbed_sphere", "perturbed sphere (direct: raw; compiled: / L, far-field bound)"),
    ("perlin_sphere", "Perlin sphere, 4 octaves (direct: raw; compiled: / L, far-field bound)"),
    ("mandelbulb", "Mandelbulb, power 8, 10 iterations"),
]
# Programs of two leaves (bench_sdf.cpp: a translated sphere and a rotated, scaled box) and the
# box alone in its similarity frame: what a transform or a combinator adds to the leaves' rows.
# Not primitives: issue 18's per-primitive floor does not apply to them.
COMPOSITES = [
    ("function", "function surface (functions.json's gold expression)"),
    ("similarity_box", "box in a similarity frame (rotated, scaled)"),
    ("union", "union (sphere, box)"),
    ("intersection", "intersection (sphere, box)"),
    ("difference", "difference (sphere, box)"),
    ("smooth_union", "smooth union, k 0.2"),
    ("smooth_intersection", "smooth intersection, k 0.2"),
    ("smooth_difference", "smooth difference, k 0.2"),
]
# Issue 18's floor: every primitive's SIMD evaluation at least this many times its scalar
# evaluate() per thread.
FLOOR_SIMD = 4.0
SDF_WAYS = [
    ("direct", "direct `sd*`"),
    ("scalar", "scalar `evaluate`"),
    ("batch", "batched `evaluate_batch`"),
    ("simd", "SIMD `simd_evaluate_batch`"),
]
TIME_UNIT_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}



def split_preset(p):
    """A preset as {"march": ..., "compile": ...}; files written before the compile options
    left the march parameters had them all in one object (bounds and clip beside eps)."""
    if "march" in p:
        return p
    return {"march": p, "compile": {"bounds": p.get("bounds"), "clip": p.get("clip")}}

def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"perf_table.py: cannot read {path}: {e}")


def runs(doc):
    """run_name -> one result dict: the median aggregate where repetitions were aggregated,
    else the median over the repetitions' iteration entries (one entry: itself)."""
    groups = {}
    for b in doc.get("benchmarks", []):
        groups.setdefault(b.get("run_name", b["name"]), []).append(b)
    out = {}
    for name, entries in groups.items():
        errors = [e for e in entries if e.get("error_occurred")]
        if errors:
            out[name] = {"error": errors[0].get("error_message", "error")}
            continue
        medians = [e for e in entries if e.get("aggregate_name") == "median"]
        stddevs = [e for e in entries if e.get("aggregate_name") == "stddev"]
        if medians:
            r = dict(medians[0])
            r["stddev"] = stddevs[0] if stddevs else None
            r["repetitions"] = medians[0].get("repetitions", 1)
        else:
            its = [e for e in entries if e.get("run_type", "iteration") == "iteration"]
            r = dict(its[0])
            keys = [k for k, v in its[0].items() if isinstance(v, (int, float))]
            for k in keys:
                vals = [e[k] for e in its if isinstance(e.get(k), (int, float))]
                r[k] = statistics.median(vals)
            r["stddev"] = None
            r["repetitions"] = len(its)
        out[name] = r
    return out


def seconds(r, key="real_time"):
    return r[key] * TIME_UNIT_S[r.get("time_unit", "ns")]


def fmt_rate(v):
    """Evaluations per second in M/s, three significant figures or more."""
    m = v / 1e6
    return f"{m:,.0f}" if m >= 100 else f"{m:.1f}" if m >= 10 else f"{m:.2f}"


def git_describe(root):
    """The sources' commit, by the one definition every result uses (results/ itself left out)."""
    try:
        return subprocess.run(
            ["bash", os.path.join(root, "experiments/common/source_commit.sh"), root],
            capture_output=True, text=True, check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown (source_commit.sh failed)"


def caches_text(ctx):
    caches = ctx.get("caches") or []
    if not caches:
        return "not reported"
    parts = []
    for c in caches:
        size = c.get("size", 0)
        size_s = f"{size // (1 << 20)} MiB" if size >= (1 << 20) else f"{size // 1024} KiB"
        share = c.get("num_sharing", 0)
        parts.append(f"L{c.get('level')} {c.get('type', '').lower()} {size_s}"
                     + (f" (shared by {share})" if share > 1 else ""))
    return ", ".join(parts)


def build_text(ctx):
    try:
        b = json.loads(ctx.get("marchlab_build", ""))
    except ValueError:
        return None, "not recorded"
    return b.get("commit"), (f"{b.get('build_type', '?')}, {b.get('compiler', '?')}, "
                             f"`{b.get('flags', '?')}`")


def load_text(ctx):
    la = ctx.get("load_avg")
    return ", ".join(f"{x:.2f}" for x in la) if la else "not reported"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default="results/perf",
                    help="folder with bench_sdf.json and bench_render.json; README.md goes here")
    ap.add_argument("--command", default="bash experiments/bench/run.sh",
                    help="the command that produced the JSON files, for the README")
    ap.add_argument("--other-cpu", action="append", default=[], metavar="NAME:CPU_S:WALL_S",
                    help="CPU seconds that other processes used while benchmark NAME ran for "
                         "WALL_S seconds (measured by run.sh); repeatable")
    args = ap.parse_args()
    other = {}
    for item in args.other_cpu:
        try:
            name, cpu, wall = item.rsplit(":", 2)
            other[name] = (float(cpu), float(wall))
        except ValueError:
            sys.exit(f"perf_table.py: --other-cpu wants NAME:CPU_S:WALL_S, got {item!r}")

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sdf_doc = load(os.path.join(args.dir, "bench_sdf.json"))
    render_doc = load(os.path.join(args.dir, "bench_render.json"))
    sdf, render = runs(sdf_doc), runs(render_doc)
    sctx, rctx = sdf_doc.get("context", {}), render_doc.get("context", {})

    L = []
    w = L.append
    w("# Performance: SDF evaluations and CPU rendering")
    w("")
    w("Generated by `experiments/bench/perf_table.py` from `bench_sdf.json` and "
      "`bench_render.json` beside this file; do not edit by hand. To regenerate:")
    w("")
    w("```")
    w(args.command)
    w("```")
    w("")
    bin_commit, build = build_text(rctx)
    w(f"- Commit: `{git_describe(root)}` (at generation; the binaries were built at "
      f"`{bin_commit or 'unknown'}`)")
    w(f"- Date: {rctx.get('date', '?')} (bench_render), {sctx.get('date', '?')} (bench_sdf); "
      f"table written {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')}")
    w(f"- Host: {rctx.get('marchlab_host', '?')}; Google Benchmark: host_name "
      f"`{rctx.get('host_name', '?')}`, num_cpus {rctx.get('num_cpus', '?')}, mhz_per_cpu "
      f"{rctx.get('mhz_per_cpu', '?')}, caches {caches_text(rctx)}")
    w(f"- Build: {build}")
    ncpu = rctx.get("num_cpus") or 0
    if other:
        parts = []
        for name in ("bench_sdf", "bench_render"):
            if name in other:
                cpu, wall = other[name]
                share = f", {100 * cpu / (wall * ncpu):.1f}% of the machine" if ncpu and wall else ""
                parts.append(f"{name} {cpu:.1f} CPU-s in {wall:.0f} s{share}")
        w("- Other processes' CPU time while the benchmarks ran (from /proc/stat, measured by "
          "run.sh): " + "; ".join(parts))
    w(f"- Load average when each binary started (1, 5, 15 min; includes work that ended "
      f"before): bench_sdf {load_text(sctx)}; bench_render {load_text(rctx)}")
    if rctx.get("library_build_type") == "debug" or sctx.get("library_build_type") == "debug":
        w("- Google Benchmark reports its own library as a debug build (Debian's "
          "libbenchmark-dev 1.7.1); that affects the harness between iterations, not the code "
          "measured.")
    w("")

    # --- SDF table -----------------------------------------------------------------------
    w("## SDF evaluations per second (one thread)")
    w("")
    w(f"Millions of evaluations per second, over {sctx.get('marchlab_points', 'fixed points')}. "
      "*direct*: the `sd*` function of `marcher/sdf.h` in a plain loop; *scalar*: a compiled "
      "one-primitive `Program` through `marcher::evaluate`, one point a call (as the march "
      "calls it); *batched*: the same `Program` through `marcher::evaluate_batch`. The "
      "compiled leaf also applies its (identity) world-to-local transform and scale. The "
      "direct and batched loops are auto-vectorised where the compiler manages it; the scalar "
      "interpreter is not. *SIMD*: the same `Program` through `marcher::simd_evaluate_batch` "
      "(explicit SIMD by Google Highway, `marcher/simd_eval.h`) on the target it dispatched to, "
      f"{sctx.get('marchlab_simd', 'not named')}; — where it does not cover the opcode (the "
      "renderer then uses the batched interpreter).")
    w("")
    w("| program | " + " | ".join(h for _, h in SDF_WAYS) + " | batched / scalar | SIMD / scalar |")
    w("|---|" + "---:|" * (len(SDF_WAYS) + 2))
    slower = []
    simd_ratios = {}
    for key, label in PRIMITIVES + COMPOSITES:
        cells, rate = [], {}
        for way, _ in SDF_WAYS:
            r = sdf.get(f"sdf/{way}/{key}")
            if r is None:
                cells.append("—" if way == "simd" or key == "function" else "missing")
            elif "error" in r:
                cells.append(f"error: {r['error']}")
            else:
                rate[way] = r["items_per_second"]
                cells.append(fmt_rate(rate[way]))
        ratio = (f"{rate['batch'] / rate['scalar']:.2f}x"
                 if "batch" in rate and "scalar" in rate else "—")
        simd_ratio = "—"
        if "simd" in rate and "scalar" in rate:
            simd_ratio = f"{rate['simd'] / rate['scalar']:.2f}x"
            if (key, label) in PRIMITIVES:
                simd_ratios[label] = rate["simd"] / rate["scalar"]
        if "batch" in rate and "scalar" in rate and rate["batch"] < rate["scalar"]:
            slower.append(label)
        w(f"| {label} | " + " | ".join(cells) + f" | {ratio} | {simd_ratio} |")
    w("")
    if simd_ratios:
        short = [l for l, r in simd_ratios.items() if r < FLOOR_SIMD]
        uncovered = [l for k, l in PRIMITIVES if f"sdf/simd/{k}" not in sdf]
        w(f"Issue 18's floor, every primitive's SIMD evaluation at least {FLOOR_SIMD:g}x its "
          f"scalar `evaluate`: lowest {min(simd_ratios.values()):.2f}x; **"
          + ("meets" if not short else "does not meet") + "** the floor on the "
          f"{len(simd_ratios)} vectorised primitives"
          + (f" (short: {', '.join(short)})" if short else "")
          + (f"; not vectorised yet: {', '.join(uncovered)}" if uncovered else "") + ".")
        w("")

    # --- Render table --------------------------------------------------------------------
    rows = []
    for name, r in render.items():
        if not name.startswith("render/"):
            continue
        parts = name.split("/")
        preset = parts[2] if len(parts) > 2 else "?"
        if "error" in r:
            rows.append({"name": name, "preset": preset, "error": r["error"]})
            continue
        sd = r.get("stddev")
        rows.append({
            "name": name, "preset": preset,
            "threads": int(round(r.get("render_threads", 0))),
            "s": seconds(r), "s_sd": seconds(sd) if sd else None,
            "mrays": r["items_per_second"] / 1e6,
            "steps": r.get("steps_per_ray"), "max_steps": r.get("max_steps"),
            "reps": r.get("repetitions", 1),
            "frames": r.get("iterations") if r.get("run_type") != "aggregate" else None,
        })
    serial = next((x for x in rows if x["preset"] == "precise" and x.get("threads") == 1
                   and "error" not in x), None)
    parallel = max((x for x in rows if x["preset"] == "precise" and "error" not in x
                    and x["threads"] > 1), key=lambda x: x["threads"], default=None)
    speedup = serial["s"] / parallel["s"] if serial and parallel else None

    scene = rctx.get("marchlab_scene", "scenes/spheres.json")
    image = rctx.get("marchlab_image", "1024x1024, 8 spp")
    frames = ""
    name_iters = [p for x in rows for p in x["name"].split("/") if p.startswith("iterations:")]
    if name_iters:
        frames = f"{name_iters[0].split(':')[1]} frames per repetition, "
    reps = rows[0]["reps"] if rows else 1
    w(f"## CPU renderer: `{scene}`, {image}")
    w("")
    w(f"`marcher::render_cpu`, colour only (no AOV planes), wall clock, {frames}median of {reps} "
      "repetitions after one untimed warm-up frame (± is the standard deviation over the "
      "repetitions). Mrays/s counts the colour samples traced (width × height × spp per frame). "
      "Steps are SDF evaluations of a ray's march (normals not included).")
    w("")
    w("| threads | renderer / preset | s / frame (median) | Mrays/s | mean steps / ray | max steps | "
      "speedup over 1 thread |")
    w("|---:|---|---:|---:|---:|---:|---:|")
    for x in rows:
        if "error" in x:
            w(f"| ? | {x['preset']} | error: {x['error']} | | | | |")
            continue
        if x["preset"] == "embree":
            w(f"| {x['threads']} | embree (reference) | {x['s']:.3f} | {x['mrays']:.2f} | — | — | — |")
            continue
        sp = (f"{speedup:.2f}x" if x is parallel and speedup
              else "1.00x" if x is serial else "—")
        sd = f" ± {x['s_sd']:.3f}" if x["s_sd"] is not None else ""
        ms = f"{x['max_steps']:.0f}" if x["max_steps"] is not None else "?"
        w(f"| {x['threads']} | {x['preset']} | {x['s']:.3f}{sd} | {x['mrays']:.2f} | "
          f"{x['steps']:.2f} | {ms} | {sp} |")
    w("")
    if "marchlab_precise_preset" in rctx:
        presets = {k: split_preset(json.loads(rctx[f"marchlab_{k}_preset"]))
                   for k in ("precise", "paper")}

        def desc(p):
            m = p["march"]
            t_max = "none" if m["t_max"] is None else f"{m['t_max']:g}"
            normals = m.get("normals", "central")
            normals = (f"normals by central differences with h {m['normal_h']:.3g}"
                       if normals == "central" else "AD normals")
            refine = ", hits refined" if m.get("refine") else ""
            return (f"eps {m['eps']:.3g}, min step {m['min_step']:g}, t_max {t_max}, "
                    f"max steps {m['max_steps']}, {normals}{refine}")
        pm, pc = presets["precise"]["march"], presets["precise"]["compile"]
        w(f"Presets (`marcher/preset.h`): *precise*: {desc(presets['precise'])}, "
          f"over-relaxation omega {pm.get('omega', 1):g}, bounding spheres "
          f"{'on' if pc.get('bounds') else 'off'}, ray clipping "
          f"{'on' if pc.get('clip') else 'off'}; *plain*: the same with omega 1 "
          f"and neither bounds nor clipping (sphere tracing as in the paper, with the precise "
          f"thresholds); *paper*: {desc(presets['paper'])}. The paper preset's hits come from "
          "overshooting into the surface (steps of at least 0.001), so its step counts and "
          "images are not those of the precise preset; it is timed on one thread for the "
          "record. *embree*: the exact reference (`reference/embree/`): Embree 3's closest hit "
          "(`rtcIntersect1`) on user geometry with closed-form roots for the spheres, the hit "
          "recomputed in double, with the same cameras, samples and (double-precision) "
          "shading; its clock includes building the BVH.")
        w("")

    # --- Marcher against Embree, same scene, same threads ---------------------------------
    by = {(x["preset"], x["threads"]): x for x in rows if "error" not in x}
    ratio_lines = []
    for th in sorted({t for (_, t) in by}):
        e = by.get(("embree", th))
        if not e:
            continue
        for preset in ("precise", "plain"):
            m = by.get((preset, th))
            if m:
                ratio_lines.append((th, preset, m["mrays"], e["mrays"], m["mrays"] / e["mrays"]))
    if ratio_lines:
        w("### The marcher against Embree (same scene, shading and threads, one run)")
        w("")
        w("| threads | marcher | marcher Mrays/s | Embree Mrays/s | marcher / Embree |")
        w("|---:|---|---:|---:|---:|")
        for th, preset, m, e, r in ratio_lines:
            w(f"| {th} | {preset} | {m:.2f} | {e:.2f} | **{r:.2f}x** |")
        w("")

    # --- Every scene -----------------------------------------------------------------------
    scenes = {}
    for name, r in render.items():
        parts = name.split("/")
        if len(parts) >= 3 and parts[0] == "scene":
            scenes.setdefault(parts[1], {})[parts[2]] = r
    cuts = {}
    if scenes:
        w("## Every canonical and figure scene (all threads): what each acceleration buys")
        w("")
        w("Each scene at its own size, spp and seed, colour only, one frame per repetition, "
          "median over the repetitions. Steps per ray count SDF evaluations while marching "
          "(fallbacks of over-relaxation included), plus the texture samples of depth-marched "
          "cloud materials. *plain*: omega 1, no bounds, no clipping; then each acceleration "
          "alone; *all*: the precise preset. Embree is timed where the scene is analytic.")
        w("")
        w("| scene | image | " + " | ".join(f"steps: {lab}" for _, lab in VARIANTS)
          + " | steps cut | s plain | s all | time cut | Mrays/s all | Mrays/s Embree | all / Embree |")
        w("|---|---|" + "---:|" * (len(VARIANTS) + 7))
        for label, v in scenes.items():
            image = rctx.get(f"marchlab_image_{label}", "?")
            cells = []
            for key, _ in VARIANTS:
                r = v.get(key)
                cells.append("—" if r is None or "error" in r else f"{r.get('steps_per_ray', 0):.2f}")
            p, a, e = v.get("plain"), v.get("precise"), v.get("embree")
            if p and a and "error" not in p and "error" not in a:
                cut = 1 - a["steps_per_ray"] / p["steps_per_ray"]
                cuts[label] = cut
                tcut = 1 - seconds(a) / seconds(p)
                extra = (f"{100 * cut:.0f} % | {seconds(p):.3f} | {seconds(a):.3f} | "
                         f"{100 * tcut:.0f} % | {a['items_per_second'] / 1e6:.2f}")
            else:
                extra = "— | — | — | — | —"
            if e and "error" not in e and a and "error" not in a:
                extra += (f" | {e['items_per_second'] / 1e6:.2f} | "
                          f"{a['items_per_second'] / e['items_per_second']:.2f}x")
            else:
                extra += " | — | —"
            w(f"| {label} | {image} | " + " | ".join(cells) + f" | {extra} |")
        w("")
        w("## Exact answers: what refinement and AD normals cost (all threads)")
        w("")
        w("The precise preset (hits refined to the SDF's zero, normals from the exact gradient "
          "by forward-mode AD: `marcher/refine.h`, `marcher/eval_gradient.h`) against the same "
          "march with the march's own hits and central-difference normals (six evaluations, "
          "h = 1e-4). Steps per ray count the march only, the same in both; the refinement's "
          "and the normals' evaluations show in the time alone.")
        w("")
        w("| scene | s central, unrefined | s AD, refined | time ratio |")
        w("|---|---:|---:|---:|")
        for label, v in scenes.items():
            c, a = v.get("central"), v.get("precise")
            if c and a and "error" not in c and "error" not in a:
                w(f"| {label} | {seconds(c):.3f} | {seconds(a):.3f} | "
                  f"{seconds(a) / seconds(c):.2f}x |")
        w("")

    # --- The fair Embree baseline ------------------------------------------------------------
    fair = {}
    for name, r in render.items():
        parts = name.split("/")
        if len(parts) >= 4 and parts[0] == "fair" and parts[3].startswith("threads:"):
            fair.setdefault(parts[1], {})[(parts[2], int(parts[3].split(":")[1]))] = r
    try:
        fair_ctx = json.loads(rctx.get("marchlab_fair_embree", "{}"))
    except ValueError:
        fair_ctx = {}
    fair_ratios = {}
    if fair:
        w("## The marcher against a fair Embree baseline (same frames, same threads, one run)")
        w("")
        w("*fair Embree*: `experiments/bench/fair_embree.h`, what an Embree 3 user would write "
          "for the same frame: built-in geometry (every sphere a point of one "
          "`RTC_GEOMETRY_TYPE_SPHERE_POINT` geometry; boxes, prisms, pyramids and planes as one "
          "triangle mesh), `rtcIntersect16` packets of 4x4 pixels at one sample index, built "
          "from the marcher's own camera and sample positions (`marcher::pixel_ray`, so the rays "
          "are bit-identical), the marcher's Phong shading (`marcher::shade`) in float on "
          "Embree's geometric normal, the same oneTBB 16x16 tiles and thread count as "
          "`render_cpu`, and the scene built and committed once, outside the clock. It renders "
          "scenes of spheres, boxes, prisms, pyramids and planes only (spheres.json and "
          "boxes.json of the shipped ones) and refuses the rest by name (CSG, cylinders, "
          "procedural surfaces, clouds). *marcher*: `render_cpu`, precise preset. Colour only, "
          "wall clock, median over the repetitions.")
        w("")
        w("| scene | image | threads | marcher s / frame | marcher Mrays/s | fair Embree s / frame "
          "| fair Embree Mrays/s | marcher / fair Embree |")
        w("|---|---|---:|---:|---:|---:|---:|---:|")
        for label, v in fair.items():
            image = fair_ctx.get(label, {}).get("image", "?")
            for th in sorted({t for (_, t) in v}):
                m, e = v.get(("marcher", th)), v.get(("embree_packets", th))
                if not m or not e or "error" in m or "error" in e:
                    err = (m or {}).get("error") or (e or {}).get("error") or "missing"
                    w(f"| {label} | {image} | {th} | {err} | | | | |")
                    continue
                ratio = m["items_per_second"] / e["items_per_second"]
                fair_ratios[(label, th)] = ratio
                w(f"| {label} | {image} | {th} | {seconds(m):.3f} | "
                  f"{m['items_per_second'] / 1e6:.2f} | {seconds(e):.3f} | "
                  f"{e['items_per_second'] / 1e6:.2f} | **{ratio:.2f}x** |")
        w("")
        natives = {str(c.get("native_packets16")) for c in fair_ctx.values()}
        geo = "; ".join(f"{k}: {c.get('spheres', 0)} sphere points, {c.get('triangles', 0)} "
                        "triangles" for k, c in fair_ctx.items())
        w(f"Embree's geometry: {geo}. This Embree build traces 16-wide packets natively: "
          f"{'yes' if natives == {'True'} else 'no' if natives == {'False'} else '?'} "
          "(`RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED`).")
        w("")
        checks = {k: c["check"] for k, c in fair_ctx.items() if "check" in c}
        if checks:
            w("The same frames compared once, before the timing (with AOVs, so the pixel-centre "
              "rays are traced too): *mask*: pixels whose pixel-centre rays hit in one image and "
              "miss in the other; colour differences over every pixel and channel; *reference*: "
              "the validation reference (`reference/embree/`, exact hits in double).")
            w("")
            w("| scene | images compared | mask pixels differing | mean \\|d rgb\\| | max \\|d rgb\\| "
              "| pixels with a channel off by > 1/255 |")
            w("|---|---|---:|---:|---:|---:|")
            pairs = [("fair_vs_marcher", "fair Embree against the marcher"),
                     ("fair_vs_reference", "fair Embree against the reference"),
                     ("marcher_vs_reference", "the marcher against the reference")]
            for label, c in checks.items():
                n = c.get("pixels", 0)
                for key, text in pairs:
                    x = c.get(key)
                    if not x:
                        continue
                    w(f"| {label} | {text} | {x['mask_differ']} of {n:,} | "
                      f"{x['mean_abs_rgb']:.2e} | {x['max_abs_rgb']:.3f} | "
                      f"{x['pixels_over_1_255']} |")
            w("")

    # --- Roofline ----------------------------------------------------------------------------
    try:
        cpu = json.loads(rctx.get("marchlab_cpu", "{}"))
    except ValueError:
        cpu = {}
    if cpu.get("mhz") and cpu.get("cpus"):
        units, why = FMA_UNITS.get((cpu.get("vendor"), str(cpu.get("family"))),
                                   FMA_UNITS_DEFAULT)
        width = int(cpu.get("simd_floats", 1))
        fma = 2 if cpu.get("fma") else 1
        ghz = cpu["mhz"] / 1000.0
        cores = int(cpu["cpus"])
        per_core = width * fma * units * ghz
        peak = cores * per_core
        w("## Roofline: the marcher's SDF arithmetic against this CPU's FP32 peak")
        w("")
        w("Peak = cores x SIMD width x 2 (an FMA is two flops) x FMA units per core x clock:")
        w("")
        w("```")
        w(f"{cores} cores x {width} floats ({cpu.get('simd')}) x {fma} x {units} FMA units x "
          f"{ghz:.3f} GHz = {peak:.1f} GFLOP/s ({per_core:.1f} per core)")
        w("```")
        w("")
        w(f"Cores, the widest vector ISA in the flags and the clock ('cpu MHz', the mean over "
          f"the CPUs) are read from /proc/cpuinfo by bench_render (CPU: {cpu.get('vendor')} "
          f"family {cpu.get('family')}, \"{cpu.get('model')}\"; FMA "
          f"{'in the flags' if cpu.get('fma') else 'not in the flags'}). The FMA units are an "
          f"assumption, not read: {why}. A virtual machine's 'cpu MHz' is its nominal clock; "
          "boost clocks make the true peak higher.")
        w("")
        w("Achieved = SDF evaluations per second (mean steps per ray x rays per second, the "
          "renderer's own counts) x flops per evaluation, the sum over the compiled program's "
          "instructions of the project's per-opcode counts (`experiments/speedup/work_count.h`, "
          "the table the GPU speedup table uses: +, -, *, /, sqrt, min, max and a selecting "
          "compare 1 each; a leaf's move into its frame and its rescale included; through "
          "`experiments/bench/roofline.h`). Only the march's evaluations are counted, not "
          "refinement, normals, clipping, ray generation or shading, so the GFLOP/s is a lower "
          "bound on the arithmetic done, except where the program has bounding spheres: their "
          "guarded subtrees are counted in full, though a guard often skips them, so those rows "
          "(marked ≤) are an upper bound on the SDF's share. Left out: scenes with displaced "
          "spheres, the Mandelbulb, function surfaces or hierarchies (no fixed count) and cloud "
          "materials (whose texture samples count as steps).")
        w("")
        w("| scene | marcher | threads | flops / evaluation | M evaluations / s | GFLOP/s | "
          "% of the peak of those threads |")
        w("|---|---|---:|---:|---:|---:|---:|")
        all_threads = int(rctx.get("marchlab_all_threads", cores) or cores)

        def roof(label, variant, th, r):
            if not r or "error" in r or "sdf_flops" not in r:
                return
            evals = r["steps_per_ray"] * r["items_per_second"] / 1e9
            flops = r["sdf_flops"]
            le = "≤ " if r.get("sdf_flops_upper_bound") else ""
            pk = per_core * min(th, cores)
            w(f"| {label} | {variant} | {th} | {le}{flops:.0f} | {1e3 * evals:.1f} | "
              f"{le}{evals * flops:.2f} | {le}{100 * evals * flops / pk:.2f} % |")
        # the timing scene's rows (1 and all threads), the fair comparison's other scenes, then
        # every scene on all threads
        for name, r in render.items():
            parts = name.split("/")
            if parts[0] == "render" and len(parts) > 2 and parts[2] in ("plain", "precise"):
                roof(f"spheres ({rctx.get('marchlab_image', '?')})", parts[2],
                     int(round(r.get("render_threads", 0))), r)
        for label, v in fair.items():
            if label == "spheres" and any(n.startswith("render/") for n in render):
                continue
            for th in sorted({t for (_, t) in v}):
                roof(f"{label} ({fair_ctx.get(label, {}).get('image', '?')})", "precise", th,
                     v.get(("marcher", th)))
        for label, v in scenes.items():
            if label == "spheres" and any(n.startswith("render/") for n in render):
                continue  # the timing scene's rows above
            for key in ("plain", "precise"):
                roof(f"{label} ({rctx.get(f'marchlab_image_{label}', '?')})", key, all_threads,
                     v.get(key))
        w("")

    # --- Profile (profile.sh's own file, when it has been run) -------------------------------
    profile = os.path.join(args.dir, "profile.md")
    if os.path.exists(profile):
        w("## Where a frame's time goes")
        w("")
        w("Sampled by Linux perf, written by `bash experiments/bench/profile.sh` (a separate run, "
          "its own commit and date there): [profile.md](profile.md).")
        w("")

    # --- Floors --------------------------------------------------------------------------
    w("## Floors")
    w("")
    w(f"The project's floors for this scene (precise preset): one thread renders a frame in "
      f"at most {FLOOR_SERIAL_S:g} s, and two threads are at least {FLOOR_SPEEDUP:g}x faster "
      "than one.")
    w("")
    if serial:
        ok = serial["s"] <= FLOOR_SERIAL_S
        w(f"- One thread: {serial['s']:.3f} s per frame: "
          f"**{'meets' if ok else 'does not meet'}** the floor of {FLOOR_SERIAL_S:g} s.")
    else:
        w("- One thread: no result.")
    if parallel and speedup:
        if parallel["threads"] == 2:
            ok = speedup >= FLOOR_SPEEDUP
            w(f"- Two threads: {parallel['s']:.3f} s per frame, {speedup:.2f}x the one-thread "
              f"speed: **{'meets' if ok else 'does not meet'}** the floor of "
              f"{FLOOR_SPEEDUP:g}x.")
        else:
            w(f"- All threads here are {parallel['threads']}, not 2: {speedup:.2f}x over one "
              "thread; the two-thread floor is not checked by this run.")
    else:
        w("- Two threads: not measured (one hardware thread, or no result); the floor is not "
          "checked by this run.")
    w("")
    canon = [c for c in CANONICAL if c in cuts]
    if canon:
        low = [c for c in canon if cuts[c] < FLOOR_STEP_CUT]
        mean_cut = statistics.mean(cuts[c] for c in canon)
        w(f"- Steps per ray, precise against plain, on the canonical scenes: "
          + ", ".join(f"{c} {100 * cuts[c]:.0f} % fewer" for c in canon)
          + f" (mean {100 * mean_cut:.0f} %): **"
          + ("meets" if not low else "does not meet") + f"** the floor of "
          f"{100 * FLOOR_STEP_CUT:.0f} % fewer on every scene"
          + (f" (short: {', '.join(low)})" if low else "") + ".")
    for th, preset, m, e, r in ratio_lines:
        if preset == "precise":
            w(f"- The marcher against Embree on {th} thread{'s' if th > 1 else ''}: "
              f"{m:.2f} against {e:.2f} Mrays/s, {r:.2f}x: **"
              f"{'meets' if r >= 1 else 'does not meet'}** the floor of at least Embree's rate.")
    for label, floor in FLOOR_FAIR.items():
        ths = [1] if label == "spheres" else sorted(t for (l, t) in fair_ratios if l == label)
        for th in ths:
            r = fair_ratios.get((label, th))
            if r is None:
                continue
            w(f"- The marcher against the fair Embree baseline on {label}.json, {th} "
              f"thread{'s' if th > 1 else ''}: {r:.2f}x its Mrays/s: **"
              f"{'meets' if r >= floor else 'does not meet'}** issue 18's floor of "
              f"{floor:g}x.")
    w("")
    w(f"Anchor for comparison, quoted from the project's design notes (kept outside this repository), not "
      f"measured here: the paper authors' straightforward serial code (double precision, "
      f"virtual dispatch) takes about {ANCHOR_AUTHORS_SERIAL_S:g} s for this scene at 1024², "
      "8 spp on one core of this machine class.")
    if serial:
        w(f"The one-thread precise render above is {ANCHOR_AUTHORS_SERIAL_S / serial['s']:.1f}x "
          "faster than that figure.")
    w("The same notes put Embree's single-ray API on this scene at about "
      f"{ANCHOR_EMBREE_MRAYS[1]:g} Mrays/s on one core and {ANCHOR_EMBREE_MRAYS[2]:g} on two "
      "(quoted, not measured), and with `rtcIntersect16` packets at up to 23 on one core and "
      "36 on two. The *embree (reference)* rows above are this project's validation "
      "reference, whose user-geometry callbacks, double-precision hit recomputation and "
      "double shading cost more than that; the fair baseline's rows (its own section) are "
      "Embree as its users run it, measured here.")
    w("")
    notes = []
    if slower:
        notes.append("The batched interpreter is slower than the scalar one for: "
                     + ", ".join(slower) + ".")
    for name, (cpu, wall) in other.items():
        if ncpu and wall and cpu > 0.05 * wall * ncpu:
            notes.append(f"Other processes took {100 * cpu / (wall * ncpu):.0f}% of the "
                         f"machine while {name} ran, so its numbers may be pessimistic"
                         + (" (the multi-threaded ones most)." if name == "bench_render"
                            else "."))
    la = rctx.get("load_avg") or []
    if not other and la and ncpu and la[0] > 0.25 * ncpu:
        notes.append(f"bench_render started with a 1-minute load average of {la[0]:.2f} on "
                     f"{ncpu} CPUs: other work may have been running, so the times may be "
                     "pessimistic (the multi-threaded ones most).")
    if notes:
        w("## Caveats")
        w("")
        for n in notes:
            w(f"- {n}")
        w("")

    path = os.path.join(args.dir, "README.md")
    with open(path, "w") as f:
        f.write("\n".join(L))


if __name__ == "__main__":
    main()
