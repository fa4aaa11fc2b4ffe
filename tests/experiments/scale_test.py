#!/usr/bin/python3
"""The scale study's harness (experiments/scale/) without its minutes of renders:

    python3 tests/experiments/scale_test.py PATH/TO/marchlab     (from the repository root)

- gen_scene.py is deterministic: the same arguments give byte-identical files, wherever they
  are written; another seed gives another scene;
- its scenes load and compile: `marchlab check FILE` exits 0 for every kind at n = 10 and 100;
- no two generated primitives overlap, checked here from the JSON alone (bounding spheres
  computed from the surfaces' own fields), independently of the generator's jittered grid;
  each stands on or above y = 0 and its centre projects inside the frame (scenes/README.md's
  camera);
- scale_table.py turns a run with a refused render, an n not run and a refused validation
  into a README and scale.json that say so, with the floors failed or not run.

Standard library only; a few seconds.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GEN = os.path.join(ROOT, "experiments", "scale", "gen_scene.py")
TABLE = os.path.join(ROOT, "experiments", "scale", "scale_table.py")
MARCHLAB = None


def generate(kind, n, path, seed=None):
    cmd = [sys.executable, GEN, "--kind", kind, "--n", str(n), "-o", path]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    subprocess.run(cmd, check=True)


def load(path):
    """The scene as JSON: // comment lines dropped (the generator writes comments only as
    whole lines before the object)."""
    with open(path, encoding="utf-8") as f:
        text = "".join(line for line in f if not line.lstrip().startswith("//"))
    return json.loads(text)


def bounding(surface):
    """(centre, radius) of a ball holding the surface, from its own fields."""
    t = surface.get("transform", {})
    c = t.get("translate", [0.0, 0.0, 0.0])
    s = t.get("scale", 1.0)
    kind = surface["type"]
    if kind == "sphere":
        r = surface["radius"]
    elif kind == "box":
        r = math.sqrt(sum(h * h for h in surface["half_extents"]))
    elif kind == "capped_cylinder":
        r = math.hypot(surface["radius"], 0.5 * surface["height"])
    else:
        raise AssertionError(f"unexpected surface type {kind}")
    return c, s * r


class Generator(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def test_same_arguments_give_byte_identical_files(self):
        for kind in ("spheres", "boxes", "mixed"):
            a, b = self.path(f"{kind}-a.json"), self.path(f"sub-{kind}.json")
            generate(kind, 300, a, seed=7)
            generate(kind, 300, b, seed=7)
            with open(a, "rb") as fa, open(b, "rb") as fb:
                self.assertEqual(fa.read(), fb.read(), f"{kind}: two runs differ")
        c = self.path("other-seed.json")
        generate("spheres", 300, c, seed=8)
        with open(self.path("spheres-a.json"), "rb") as fa, open(c, "rb") as fc:
            self.assertNotEqual(fa.read(), fc.read(), "another seed gave the same scene")

    def test_header_names_the_command(self):
        p = self.path("h.json")
        generate("boxes", 10, p, seed=3)
        with open(p, encoding="utf-8") as f:
            head = f.read(1000)
        self.assertIn("python3 experiments/scale/gen_scene.py --kind boxes --n 10 --seed 3", head)

    def test_scenes_load_and_compile(self):
        for kind in ("spheres", "boxes", "mixed"):
            for n in (10, 100):
                p = self.path(f"{kind}-{n}.json")
                generate(kind, n, p)
                scene = load(p)
                self.assertEqual(len(scene["surfaces"]), n)
                r = subprocess.run([MARCHLAB, "check", "-q", p], capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, f"marchlab check {kind} n={n}: {r.stderr}")

    def test_no_two_primitives_overlap(self):
        for kind, n in (("spheres", 1000), ("boxes", 500), ("mixed", 500)):
            p = self.path(f"{kind}-{n}.json")
            generate(kind, n, p, seed=11)
            balls = [bounding(s) for s in load(p)["surfaces"]]
            self.assertEqual(len(balls), n)
            # Sweep along x: only pairs closer in x than the largest two radii can touch.
            balls.sort(key=lambda b: b[0][0])
            reach = 2 * max(r for _, r in balls)
            pairs = 0
            for i, (ci, ri) in enumerate(balls):
                for cj, rj in balls[i + 1:]:
                    if cj[0] - ci[0] > reach:
                        break
                    pairs += 1
                    d = math.dist(ci, cj)
                    self.assertGreater(d, ri + rj, f"{kind}: balls at {ci} r {ri} and {cj} r {rj} "
                                                   "overlap")
            self.assertGreater(pairs, n, f"{kind}: the sweep compared too few pairs")
            for c, r in balls:
                self.assertGreaterEqual(c[1] - r, -1e-9, f"{kind}: {c} r {r} below y = 0")

    def test_every_primitive_projects_inside_the_frame(self):
        for n in (10, 1000):
            p = self.path(f"view-{n}.json")
            generate("mixed", n, p)
            scene = load(p)
            cam, img = scene["camera"], scene["image"]
            eye, at = cam["lookfrom"], cam["lookat"]
            w = [a - b for a, b in zip(eye, at)]
            w = [x / math.hypot(*w) for x in w]
            up = cam.get("vup", [0, 1, 0])
            u = [up[1] * w[2] - up[2] * w[1], up[2] * w[0] - up[0] * w[2],
                 up[0] * w[1] - up[1] * w[0]]
            u = [x / math.hypot(*u) for x in u]
            v = [w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]]
            h = math.tan(math.radians(cam["vfov"]) / 2)
            aspect = img["width"] / img["height"]
            for s in scene["surfaces"]:
                c, _ = bounding(s)
                d = [a - b for a, b in zip(c, eye)]
                z = -sum(a * b for a, b in zip(d, w))
                self.assertGreater(z, 0, f"n={n}: {c} behind the camera")
                sx = sum(a * b for a, b in zip(d, u)) / z / (h * aspect)
                sy = sum(a * b for a, b in zip(d, v)) / z / h
                self.assertLess(max(abs(sx), abs(sy)), 1.0, f"n={n}: {c} out of the frame")


class Table(unittest.TestCase):
    def test_refused_row_not_run_row_and_refused_validation(self):
        with tempfile.TemporaryDirectory() as d:
            def stats(name, **fields):
                p = os.path.join(d, name)
                base = {"host": "test host", "build": {"commit": "abc"},
                        "parameters": {"preset": "precise", "compile": {}, "march": {}}}
                base.update(fields)
                with open(p, "w", encoding="utf-8") as f:
                    json.dump(base, f)
                return p
            cpu10 = stats("c10.json", seconds=0.5, load_seconds=0.01, compile_seconds=0.001,
                          steps_per_ray={"mean": 3.0, "max": 40}, rays=262144,
                          leaf_visits_per_evaluation={"mean": 4.5})
            emb10 = stats("e10.json", seconds=0.1, load_seconds=0.01)
            emb100 = stats("e100.json", seconds=0.2, load_seconds=0.02)
            message = "marchlab: error: x.json: surfaces[256]: the scene needs more than 512"
            rows = [
                ["spheres", "10", "cpu", "1", "0", "140000", "0.6", "0.5", "0.1", "0.0", cpu10, ""],
                ["spheres", "10", "embree", "1", "0", "141000", "0.3", "0.2", "0.1", "0.0", emb10, ""],
                ["spheres", "100", "cpu", "1", "1", "130000", "0.2", "0.1", "0.1", "0.0",
                 os.path.join(d, "missing.json"), message],
                ["spheres", "100", "embree", "1", "0", "142000", "0.4", "0.3", "0.1", "0.0", emb100, ""],
            ]
            runs = os.path.join(d, "runs.tsv")
            with open(runs, "w", encoding="utf-8") as f:
                f.writelines("\t".join(r) + "\n" for r in rows)
            validate = os.path.join(d, "validate.tsv")
            with open(validate, "w", encoding="utf-8") as f:
                f.write("refused\t1\tmarchlab: error: validate: too big\tmarchlab validate s.json\n")
            out = os.path.join(d, "out")
            subprocess.run([sys.executable, TABLE, "--runs", runs, "--validate", validate,
                            "--out", out, "--command", "bash experiments/scale/run.sh b o",
                            "--commit", "abc", "--threads", "2", "--repeat", "1", "--seed", "1",
                            "--kinds", "spheres", "--ns", "10 100 1000", "--no-plot"],
                           check=True)
            with open(os.path.join(out, "README.md"), encoding="utf-8") as f:
                readme = f.read()
            with open(os.path.join(out, "scale.json"), encoding="utf-8") as f:
                data = json.load(f)
        row = {r["n"]: r for r in data["rows"]}
        self.assertEqual(row[100]["cpu"]["status"], "refused")
        self.assertEqual(row[100]["cpu"]["message"], message)
        self.assertEqual(row[1000]["cpu"]["status"], "not run")
        self.assertAlmostEqual(row[10]["ratio_cpu_to_embree"], 5.0)
        self.assertEqual(row[10]["cpu"]["median"]["leaf_visits_per_evaluation"], 4.5)
        verdicts = {f["floor"]: f["verdict"] for f in data["floors"]}
        growth = next(v for k, v in verdicts.items() if k.startswith("the 100,000-sphere"))
        self.assertEqual(growth, "not run")
        vs = next(v for k, v in verdicts.items() if "of Embree" in k)
        self.assertEqual(vs, "fail")
        val = next(v for k, v in verdicts.items() if k.startswith("`marchlab validate`"))
        self.assertEqual(val, "fail")
        self.assertIn(message, readme)
        self.assertRegex(readme, r"\| 100 \| 0\.02 \(e\) \| refused \| refused \| 0\.2 \|")
        self.assertRegex(readme, r"\| 1,000 \|[^\n]*not run")
        self.assertIn("**not run**", readme)
        self.assertIn("**fail**", readme)
        self.assertIn("4.5", readme)
        self.assertIn("(r)", readme)
        self.assertIn("not drawn (--no-plot)", readme)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: scale_test.py PATH/TO/marchlab")
    MARCHLAB = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
