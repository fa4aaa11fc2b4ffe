#!/usr/bin/env python3
"""Fails when a source includes a header of a layer above its own.

The layers and what each may include are read from the table in ARCHITECTURE.md (the one
between the "layers:begin" and "layers:end" markers), so the document and the check cannot
drift apart. Every `#include "folder/..."` of a C++ or CUDA source under a layer's folder must
name a folder that the layer's row lists (its own folder always may). A folder that no row
names is reported too, so a new top-level folder must be placed in the table.

  check_layers.py ROOT          check the tree at ROOT; exit 1 with one line per violation
  check_layers.py --self-test   check that a planted upward include is caught
"""
import pathlib
import re
import sys
import tempfile

INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]+"([A-Za-z0-9_]+)/[^"]+"', re.MULTILINE)
ROW = re.compile(r"^\|\s*`([a-z_]+)/`\s*\|(.*)\|\s*$")
SOURCES = {".h", ".hpp", ".cpp", ".cu", ".cuh", ".in"}


def read_layers(root):
    """{folder: set of folders it may include}, from ARCHITECTURE.md's layer table."""
    text = (root / "ARCHITECTURE.md").read_text()
    try:
        table = text.split("<!-- layers:begin -->")[1].split("<!-- layers:end -->")[0]
    except IndexError:
        sys.exit("ARCHITECTURE.md: no table between <!-- layers:begin --> and <!-- layers:end -->")
    layers = {}
    for line in table.splitlines():
        m = ROW.match(line.strip())
        if m:
            cells = m.group(2).split("|")
            allowed = set(re.findall(r"`([a-z_]+)/`", cells[-1]))
            layers[m.group(1)] = allowed | {m.group(1)}
    if not layers:
        sys.exit("ARCHITECTURE.md: the layer table has no rows")
    return layers


def violations(root):
    layers = read_layers(root)
    found = []
    for layer, allowed in sorted(layers.items()):
        folder = root / layer
        if not folder.is_dir():
            found.append(f"ARCHITECTURE.md: layer {layer}/ does not exist")
            continue
        for path in sorted(folder.rglob("*")):
            if path.suffix not in SOURCES or not path.is_file():
                continue
            text = path.read_text(errors="replace")
            for m in INCLUDE.finditer(text):
                target = m.group(1)
                if target in allowed:
                    continue
                line = text.count("\n", 0, m.start()) + 1
                rel = path.relative_to(root)
                if target not in layers:
                    why = f"{target}/ is not a layer in ARCHITECTURE.md"
                else:
                    why = f"{layer}/ may include only " + ", ".join(
                        f"{a}/" for a in sorted(allowed))
                found.append(f'{rel}:{line}: includes "{target}/...": {why}')
    return found


def self_test():
    """A planted upward include (marcher/ including render/) and an unknown folder must fail."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "ARCHITECTURE.md").write_text(
            "<!-- layers:begin -->\n| folder | may include |\n| --- | --- |\n"
            "| `scenes/` | |\n| `marcher/` | `scenes/` |\n| `render/` | `marcher/`, `scenes/` |\n"
            "<!-- layers:end -->\n")
        for d in ("scenes", "marcher", "render"):
            (root / d).mkdir()
        (root / "render" / "a.cpp").write_text('#include "marcher/b.h"\n#include "scenes/c.h"\n')
        if violations(root):
            sys.exit("self-test: a tree that keeps its layers was reported")
        (root / "marcher" / "b.h").write_text('#pragma once\n\n#include "render/a.h"\n')
        (root / "scenes" / "c.h").write_text('#include "tools/x.h"\n')
        found = violations(root)
        expected = ['marcher/b.h:3: includes "render/...": marcher/ may include only marcher/, '
                    'scenes/',
                    'scenes/c.h:1: includes "tools/...": tools/ is not a layer in ARCHITECTURE.md']
        if found != expected:
            sys.exit("self-test: expected\n  " + "\n  ".join(expected) + "\ngot\n  " +
                     "\n  ".join(found))
    print("check_layers self-test: an upward include and an unknown folder are caught")


def main():
    if sys.argv[1:] == ["--self-test"]:
        self_test()
        return
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = pathlib.Path(sys.argv[1])
    found = violations(root)
    for v in found:
        print(v)
    if found:
        sys.exit(f"{len(found)} include(s) against the layers (ARCHITECTURE.md)")
    print(f"layers: every include of {', '.join(f'{l}/' for l in read_layers(root))} "
          "runs downward")


if __name__ == "__main__":
    main()
