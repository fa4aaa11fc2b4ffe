#!/usr/bin/env python3
"""Draws the speedup table (table.csv written by `marchlab speedup`) as a PNG.

With GPU rows: speedup over the serial CPU marcher (left) and over the parallel one (right)
against resolution, one line per thread block and kernel build (exact solid, fast dashed).
Without GPU rows: the serial and parallel CPU render times per resolution, and the note saying
why the GPU rows are missing.

Usage: speedup_plot.py TABLE_CSV OUT_PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # no display on build machines
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{csv_path}: no rows")
    side = lambda r: int(r["resolution"].split("x")[0])
    sizes = sorted({side(r) for r in rows})
    gpu = [r for r in rows if r["gpu_kernel_ms_median"]]
    spp = rows[0]["spp"]

    if gpu:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for ax, col, what in ((axes[0], "speedup_vs_serial", "serial (1 thread)"),
                              (axes[1], "speedup_vs_parallel",
                               f"parallel ({rows[0]['cpu_threads']} threads)")):
            # one line per block and build: the exact build solid, the fast one dashed
            for block, build in dict.fromkeys((r["block"], r.get("build", "exact")) for r in gpu):
                pts = sorted((side(r), float(r[col])) for r in gpu
                             if r["block"] == block and r.get("build", "exact") == build)
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o",
                        linestyle="--" if build == "fast" else "-", label=f"{block} {build}")
            ax.set_xscale("log", base=2)
            ax.set_xticks(sizes, [f"{s}²" for s in sizes])
            ax.set_xlabel("resolution")
            ax.set_ylabel(f"GPU kernel speedup over CPU {what}")
            ax.grid(True, alpha=0.3)
            ax.legend(title="block, build")
        fig.suptitle(f"Speedup of the CUDA render kernel, {spp} spp")
    else:
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        width = 0.38
        xs = range(len(sizes))
        by = {side(r): r for r in rows}
        serial = [float(by[s]["cpu_serial_s"]) for s in sizes]
        parallel = [float(by[s]["cpu_parallel_s"]) for s in sizes]
        ax.bar([x - width / 2 for x in xs], serial, width, label="serial (1 thread)")
        ax.bar([x + width / 2 for x in xs], parallel, width,
               label=f"parallel ({rows[0]['cpu_threads']} threads)")
        ax.set_xticks(list(xs), [f"{s}²" for s in sizes])
        ax.set_xlabel("resolution")
        ax.set_ylabel("CPU render time, s (median)")
        ax.set_yscale("log")
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend()
        note = rows[0].get("note", "")
        ax.set_title(f"CPU marcher, {spp} spp (no GPU rows)", fontsize=10)
        if note:
            fig.text(0.01, 0.01, note, fontsize=6, wrap=True)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
