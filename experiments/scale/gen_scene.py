#!/usr/bin/python3
"""Writes a reproducible random scene of n spheres, boxes or mixed primitives for the scale
study (issue 17), in marchlab's scene format (scenes/README.md):

    python3 experiments/scale/gen_scene.py --kind spheres|boxes|mixed --n N [--seed S] -o FILE.json

Deterministic: the same --kind, --n and --seed give a byte-identical file (random.Random(seed)
is the same generator on every platform and Python 3 version, and every number is written by
Python's shortest round-trip repr). Standard library only.

Layout, the same at every n:

- **A field on a slab.** The primitives stand on a square-ish grid of unit cells in the xz
  plane, `cols = ceil(sqrt(n))` by `rows = ceil(n / cols)`, of which n cells, drawn at random,
  hold one primitive each; so the density is constant (one primitive per unit area) and the
  field's side grows as sqrt(n). Each primitive's bottom is at y >= 0 and its centre at most
  JITTER_Y = 0.5 above its bounding radius: a slab 2 MAX_RADIUS + JITTER_Y = 1.4 thick.
- **The primitives.** spheres: radius 0.3 to 0.45; boxes: half extents 0.18 to 0.26 each,
  rotated by three angles in [0, 360); mixed: a third of each of spheres, boxes and capped
  cylinders (radius 0.2 to 0.3, height 0.4 to 0.6, rotated likewise), drawn at random. All
  uniform draws.
- **No overlaps, by construction (a jittered grid).** Each primitive has a bounding sphere of
  radius R (sphere: its radius; box: |half_extents|; capped cylinder: sqrt(r^2 + (h/2)^2)),
  and its centre is jittered inside its cell by at most 0.5 - R - GAP/2 along x and z, so
  its bounding sphere lies inside the cell's column shrunk by GAP/2: any two primitives are
  at least GAP = 0.05 apart. R is at most MAX_RADIUS = 0.45, so every cell leaves a jitter.
- **The camera pulled back as sqrt(n).** It looks at the slab's centre from 60 degrees above
  the horizon and 15 degrees round from +z (so the grid's rows do not line up with the
  pixels), vfov 40 degrees, square image; its distance is the smallest (bisection) that puts
  every corner of the slab's box inside the middle 95 % of the frame. The field thus fills
  the same part of the view at every n, while the number of primitives in it grows: at
  n = 100,000 that is 317 x 316 cells on 512 x 512 pixels, so a primitive is about a pixel
  across there and a pixel-centre ray sees only part of them (no view of 512 x 512 pixels
  can show 100,000 primitives at more than 2.6 pixels each).
- **A few materials** (four diffuse ones, drawn at random per primitive), two directional
  lights, the sky, 512 x 512 at 1 sample per pixel.

Each primitive is one top-level surface (so the id AOV names it), in the order of its cell.
The file starts with // comments naming the command that made it (without the output path,
so that the file does not depend on where it was written).
"""

import argparse
import json
import math
import os
import random
import sys

GAP = 0.05  # the least distance between two primitives' bounding spheres
MAX_RADIUS = 0.45  # the largest bounding radius primitive() draws (a box's: 0.26 sqrt(3))
JITTER_Y = 0.5  # how far above its bounding radius a primitive's centre may sit
ELEVATION_DEG = 60.0
AZIMUTH_DEG = 15.0
VFOV_DEG = 40.0
FILL = 0.95  # the slab's corners stay inside this fraction of the half-frame
IMAGE = {"width": 512, "height": 512, "spp": 1, "seed": 0}
MATERIALS = {
    "brick": {"type": "diffuse", "ka": [0.8, 0.35, 0.25], "kd": [0.8, 0.35, 0.25], "ks": 0.3,
              "la": 0.25, "shininess": 16},
    "slate": {"type": "diffuse", "ka": [0.35, 0.45, 0.6], "kd": [0.35, 0.45, 0.6], "ks": 0.5,
              "la": 0.25, "shininess": 32},
    "sand": {"type": "diffuse", "ka": [0.85, 0.75, 0.5], "kd": [0.85, 0.75, 0.5], "ks": 0.3,
             "la": 0.25, "shininess": 16},
    "ivory": {"type": "diffuse", "ka": 0.9, "kd": 0.9, "ks": 0.5, "la": 0.25, "shininess": 32},
}
LIGHTS = [
    {"type": "directional", "direction": [1, 2, 1.5], "intensity": 0.55},
    {"type": "directional", "direction": [-1.5, 1, 0.5], "intensity": 0.3},
]
KINDS = ("spheres", "boxes", "mixed")


def r5(x):
    """Five decimals: enough for the geometry, and short lines in a 100,000-surface file."""
    v = round(x, 5)
    return 0.0 if v == 0 else v  # no "-0.0"


def primitive(rng, kind):
    """One primitive in its local frame: (surface fields without transform, bounding radius,
    rotation or None)."""
    if kind == "mixed":
        kind = rng.choice(("spheres", "boxes", "cylinders"))
    if kind == "spheres":
        r = r5(rng.uniform(0.3, 0.45))
        return {"type": "sphere", "radius": r}, r, None
    if kind == "boxes":
        h = [r5(rng.uniform(0.18, 0.26)) for _ in range(3)]
        rot = [r5(rng.uniform(0.0, 360.0)) for _ in range(3)]
        return {"type": "box", "half_extents": h}, math.sqrt(sum(v * v for v in h)), rot
    r = r5(rng.uniform(0.2, 0.3))
    height = r5(rng.uniform(0.4, 0.6))
    rot = [r5(rng.uniform(0.0, 360.0)) for _ in range(3)]
    return ({"type": "capped_cylinder", "radius": r, "height": height},
            math.sqrt(r * r + 0.25 * height * height), rot)


def camera_frame(lookfrom, lookat):
    w = [a - b for a, b in zip(lookfrom, lookat)]
    wl = math.sqrt(sum(v * v for v in w))
    w = [v / wl for v in w]
    up = (0.0, 1.0, 0.0)
    u = [up[1] * w[2] - up[2] * w[1], up[2] * w[0] - up[0] * w[2], up[0] * w[1] - up[1] * w[0]]
    ul = math.sqrt(sum(v * v for v in u))
    u = [v / ul for v in u]
    v = [w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]]
    return u, v, w


def fits(distance, lookat, direction, corners):
    """True when every corner projects inside FILL of the half-frame (square image)."""
    lookfrom = [a + distance * d for a, d in zip(lookat, direction)]
    u, v, w = camera_frame(lookfrom, lookat)
    limit = FILL * math.tan(math.radians(VFOV_DEG) / 2)
    for c in corners:
        p = [a - b for a, b in zip(c, lookfrom)]
        z = -sum(a * b for a, b in zip(p, w))
        if z <= 0:
            return False
        if abs(sum(a * b for a, b in zip(p, u))) > limit * z:
            return False
        if abs(sum(a * b for a, b in zip(p, v))) > limit * z:
            return False
    return True


def fit_distance(lookat, direction, corners, far):
    """The smallest camera distance (bisection, 60 halvings) at which the corners fit."""
    lo, hi = 0.0, far
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if fits(mid, lookat, direction, corners):
            hi = mid
        else:
            lo = mid
    return hi


def camera(cols, rows, top):
    """Looks at the slab's centre from ELEVATION_DEG above the horizon, AZIMUTH_DEG round
    from +z, from the smallest distance at which the slab's corners fit the frame."""
    el, az = math.radians(ELEVATION_DEG), math.radians(AZIMUTH_DEG)
    direction = [math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)]
    hx, hz = 0.5 * cols, 0.5 * rows
    corners = [(x, y, z) for x in (-hx, hx) for y in (0.0, top) for z in (-hz, hz)]
    lookat = [0.0, r5(0.5 * top), 0.0]
    distance = fit_distance(lookat, direction, corners, 10.0 * (cols + rows + top))
    distance *= 1.0001  # so that the rounding of lookfrom below still fits
    lookfrom = [r5(a + distance * d) for a, d in zip(lookat, direction)]
    return {"lookfrom": lookfrom, "lookat": lookat, "vup": [0, 1, 0], "vfov": VFOV_DEG}


def generate(kind, n, seed):
    """The scene as a dict and the grid it used."""
    rng = random.Random(seed)
    cols = max(1, math.ceil(math.sqrt(n)))
    rows = max(1, math.ceil(n / cols))
    cells = sorted(rng.sample(range(cols * rows), n))
    names = sorted(MATERIALS)
    surfaces = []
    for cell in cells:
        row, col = divmod(cell, cols)
        cx = col - 0.5 * (cols - 1)
        cz = row - 0.5 * (rows - 1)
        fields, radius, rot = primitive(rng, kind)
        jitter = 0.5 - radius - 0.5 * GAP
        assert jitter > 0, "a primitive's bounding sphere must fit its cell"
        x = r5(cx + rng.uniform(-jitter, jitter))
        z = r5(cz + rng.uniform(-jitter, jitter))
        y = r5(radius + rng.uniform(0.0, JITTER_Y))
        transform = {"translate": [x, y, z]}
        if rot is not None:
            transform["rotate"] = rot
        surface = {"type": fields.pop("type"), **fields, "material": rng.choice(names),
                   "transform": transform}
        surfaces.append(surface)
    top = 2 * MAX_RADIUS + JITTER_Y  # the slab's top bounds every primitive's
    scene = {
        "camera": camera(cols, rows, top),
        "image": dict(IMAGE),
        "background": {"type": "sky"},
        "lights": LIGHTS,
        "materials": MATERIALS,
        "surfaces": surfaces,
    }
    return scene, cols, rows


def dumps(value):
    return json.dumps(value, separators=(", ", ": "), ensure_ascii=True)


def write(scene, kind, n, seed, cols, rows, out):
    command = f"python3 experiments/scale/gen_scene.py --kind {kind} --n {n} --seed {seed}"
    out.write(f"// Scale-study scene (issue 17): {n} {kind} on a jittered {cols} x {rows} grid of\n"
              "// unit cells on a slab, seen from above at an angle; no two primitives' bounding\n"
              f"// spheres closer than {GAP}. Generated by (output path left out):\n"
              f"//   {command}\n"
              "// experiments/scale/gen_scene.py's docstring describes the layout.\n")
    out.write("{\n")
    for key in ("camera", "image", "background", "lights"):
        out.write(f'  "{key}": {dumps(scene[key])},\n')
    out.write('  "materials": {\n')
    names = list(scene["materials"])
    for i, name in enumerate(names):
        sep = "," if i + 1 < len(names) else ""
        out.write(f"    {dumps(name)}: {dumps(scene['materials'][name])}{sep}\n")
    out.write("  },\n")
    out.write('  "surfaces": [\n')
    for i, s in enumerate(scene["surfaces"]):
        sep = "," if i + 1 < len(scene["surfaces"]) else ""
        out.write(f"    {dumps(s)}{sep}\n")
    out.write("  ]\n}\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kind", choices=KINDS, required=True)
    parser.add_argument("--n", type=int, required=True, help="number of primitives, >= 1")
    parser.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    parser.add_argument("-o", "--output", required=True, help="scene file to write")
    args = parser.parse_args()
    if args.n < 1:
        parser.error("--n must be at least 1")
    scene, cols, rows = generate(args.kind, args.n, args.seed)
    tmp = args.output + ".tmp"
    with open(tmp, "w", encoding="ascii", newline="\n") as out:
        write(scene, args.kind, args.n, args.seed, cols, rows, out)
    os.replace(tmp, args.output)  # no partial file on failure


if __name__ == "__main__":
    sys.exit(main())
