#!/usr/bin/env python3
"""Fails when a source includes a header of a layer above its own.

The layers and what each may include are read from the table in ARCHITECTURE.md (the one
between the "layers:begin" and "layers:end" markers), so the document and the check cannot
drift apart. Checked:

- the table itself runs one way: no layer reaches itself through the folders it may include
  (marcher/ and reference/, which must not include each other, would form such a cycle);
- every include of a C++ or CUDA source under a layer's folder, in any spelling the compiler
  accepts with -I at the checkout's root: "folder/x.h", <folder/x.h>, no space after include,
  and paths with ../ (resolved against the including file);
- every top-level folder that holds such sources is a layer (tests/ alone is outside the
  layers, and may include anything), so a new folder must be placed in the table.

  check_layers.py ROOT          check the tree at ROOT; exit 1 with one line per violation
  check_layers.py --self-test   check that planted violations of each kind are caught
"""
import os
import pathlib
import re
import sys
import tempfile

INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*([<"])([^">\n]+)[">]', re.MULTILINE)
ROW = re.compile(r"^\|\s*`([a-z_]+)/`\s*\|(.*)\|\s*$")
SOURCES = {".h", ".hh", ".hpp", ".hxx", ".inl", ".ipp", ".c", ".cc", ".cpp", ".cxx", ".cu",
           ".cuh", ".in"}
OUTSIDE = {"tests"}  # may include every layer; nothing includes it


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


def table_cycles(layers):
    """Layers that reach themselves through what they may include (the table must be a DAG)."""
    found = []
    for start in sorted(layers):
        seen, todo = set(), [a for a in layers[start] if a != start]
        while todo:
            f = todo.pop()
            if f == start:
                found.append(f"ARCHITECTURE.md: {start}/ reaches itself through the folders it "
                             "may include: the layers must run one way")
                break
            if f in seen or f not in layers:
                continue
            seen.add(f)
            todo.extend(a for a in layers[f] if a != f)
    return found


def sources(folder):
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
        for name in sorted(filenames):
            path = pathlib.Path(dirpath) / name
            if path.suffix in SOURCES:
                yield path


def target_folder(root, path, bracket, spelled):
    """The top-level folder an include names, or None for a header outside the checkout."""
    beside = path.parent / spelled  # where a quoted include is looked for first
    if bracket == '"' and (beside.exists() or spelled.startswith((".", ".."))):
        resolved = beside.resolve()
    else:
        resolved = (root / spelled).resolve()
    try:
        rel = resolved.relative_to(root.resolve())
    except ValueError:
        return None
    parts = rel.parts
    if len(parts) < 2:
        return None
    if bracket == "<" and not (root / parts[0]).is_dir():
        return None  # a system header such as <glm/glm.hpp>
    return parts[0]


def violations(root):
    root = pathlib.Path(root)
    layers = read_layers(root)
    found = table_cycles(layers)
    for layer in sorted(layers):
        if not (root / layer).is_dir():
            found.append(f"ARCHITECTURE.md: layer {layer}/ does not exist")
    for top in sorted(p for p in root.iterdir() if p.is_dir() and not p.name.startswith(".")):
        if top.name in OUTSIDE or top.name.startswith("build") or top.name in layers:
            continue
        first = next(sources(top), None)
        if first is not None:
            found.append(f"{first.relative_to(root)}: {top.name}/ holds sources but is not a "
                         "layer in ARCHITECTURE.md")
    for layer, allowed in sorted(layers.items()):
        for path in sources(root / layer):
            text = path.read_text(errors="replace")
            for m in INCLUDE.finditer(text):
                target = target_folder(root, path, m.group(1), m.group(2).strip())
                if target is None or target in allowed:
                    continue
                line = text.count("\n", 0, m.start()) + 1
                if target not in layers:
                    why = f"{target}/ is not a layer in ARCHITECTURE.md"
                else:
                    why = f"{layer}/ may include only " + ", ".join(
                        f"{a}/" for a in sorted(allowed))
                close = '"' if m.group(1) == '"' else ">"
                found.append(f"{path.relative_to(root)}:{line}: includes {m.group(1)}"
                             f"{m.group(2).strip()}{close}: {why}")
    return found


def self_test():
    """A tree that keeps its layers passes; each kind of violation is then caught."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        table = ("<!-- layers:begin -->\n| folder | may include |\n| --- | --- |\n"
                 "| `scenes/` | |\n| `marcher/` | `scenes/` |\n"
                 "| `render/` | `marcher/`, `scenes/` |\n<!-- layers:end -->\n")
        (root / "ARCHITECTURE.md").write_text(table)
        for d in ("scenes", "marcher", "render", "tests"):
            (root / d).mkdir()
        (root / "render" / "a.cpp").write_text(
            '#include "marcher/b.h"\n#include <scenes/c.h>\n#include <glm/glm.hpp>\n'
            '#include "../scenes/c.h"\n')
        (root / "tests" / "t.cpp").write_text('#include "render/a.h"\n')
        if violations(root):
            sys.exit("self-test: a tree that keeps its layers was reported:\n  " +
                     "\n  ".join(violations(root)))
        (root / "marcher" / "b.h").write_text('#pragma once\n\n#include "render/a.h"\n')
        (root / "marcher" / "c.inl").write_text('#include<render/a.h>\n')
        (root / "marcher" / "d.cpp").write_text('#include "../render/a.h"\n')
        (root / "scenes" / "c.h").write_text('#include "tools/x.h"\n')
        (root / "tools").mkdir()
        (root / "tools" / "x.h").write_text("#pragma once\n")
        found = violations(root)
        only = "marcher/ may include only marcher/, scenes/"
        expected = [
            "tools/x.h: tools/ holds sources but is not a layer in ARCHITECTURE.md",
            f"marcher/b.h:3: includes \"render/a.h\": {only}",
            f"marcher/c.inl:1: includes <render/a.h>: {only}",
            f"marcher/d.cpp:1: includes \"../render/a.h\": {only}",
            'scenes/c.h:1: includes "tools/x.h": tools/ is not a layer in ARCHITECTURE.md',
        ]
        if found != expected:
            sys.exit("self-test: expected\n  " + "\n  ".join(expected) + "\ngot\n  " +
                     "\n  ".join(found))
        (root / "ARCHITECTURE.md").write_text(
            table.replace("| `scenes/` | |", "| `scenes/` | `render/` |"))
        if not any("scenes/ reaches itself" in v for v in violations(root)):
            sys.exit("self-test: a table with a cycle was not reported")
    print("check_layers self-test: upward includes in every spelling, an unknown folder and a "
          "table that runs both ways are caught")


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
        sys.exit(f"{len(found)} violation(s) of the layers (ARCHITECTURE.md)")
    print(f"layers: every include of {', '.join(f'{l}/' for l in read_layers(root))} "
          "runs downward, and the table runs one way")


if __name__ == "__main__":
    main()
