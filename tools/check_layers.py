#!/usr/bin/env python3
"""Dependencies run one way: the check of the library's layering.

    tools/check_layers.py BUILD_DIR [OBJECT.o ...] [--object LAYER:FILE.o ...] [--quiet]

The layers, lowest first (docs/architecture.md):

    common -> model -> io -> extract -> analysis -> inversion -> figures -> pipeline -> cli

A file may call what its own layer or a lower one defines, never a higher
one, and no files call each other in a circle (within a layer either).
The calls are read off the compiled objects with nm (what each defines,
what each needs), so a call the preprocessor or a macro hides is seen as
the linker sees it. The objects are the ones given (CTest passes the
build's own, $<TARGET_OBJECTS:...>), else every object under BUILD_DIR's
CMakeFiles (a stale object of a moved file counts then). --object adds an object of one's own to a layer (the
test shows that a back-edge fails). Prints each violation on a line and
exits 1 when there is any; 0 and a one-line summary otherwise.
"""
import argparse
import os
import subprocess
import sys

LAYERS = ["common", "model", "io", "extract", "analysis", "inversion",
          "figures", "pipeline", "cli"]
# Objects outside src/<layer>/: the generated similarity table is the
# model's.
SPECIAL = {"similarity_table.c.o": "model"}


def layer_of_path(path):
    """(layer, label) of an object by the source folder in its path."""
    parts = os.path.normpath(path).split(os.sep)
    name = parts[-1]
    if name in SPECIAL:
        return SPECIAL[name], name[:-2]
    for i in range(len(parts) - 1, -1, -1):
        if parts[i] == "cli":
            return "cli", "/".join(parts[i:])[:-2]
        if parts[i] == "src" and i + 1 < len(parts) and parts[i + 1] in LAYERS:
            return parts[i + 1], "/".join(parts[i:])[:-2]
    sys.exit("check_layers: %s: in no layer" % path)


def objects(build, given):
    """(layer, label, path) of every object of the library and the program."""
    if given:
        return [layer_of_path(p) + (p,) for p in given]
    found = []
    for target in ("glissando_core_objects.dir", "glissando_objects.dir",
                   "glissando_cli.dir"):
        top = os.path.join(build, "CMakeFiles", target)
        for root, _, files in os.walk(top):
            for f in sorted(files):
                if not f.endswith(".o"):
                    continue
                path = os.path.join(root, f)
                rel = os.path.relpath(path, top)
                parts = rel.split(os.sep)
                if f in SPECIAL:
                    layer = SPECIAL[f]
                elif parts[0] == "cli":
                    layer = "cli"
                elif parts[0] == "src" and parts[1] in LAYERS:
                    layer = parts[1]
                else:
                    sys.exit("check_layers: %s: in no layer" % rel)
                found.append((layer, rel[:-2], path))
    if not found:
        sys.exit("check_layers: no objects under %s/CMakeFiles: build first" % build)
    return found


def symbols(paths):
    """path -> (defined, undefined) global symbols, by one call of nm."""
    out = subprocess.run(["nm", "-g", "-A"] + paths, check=True,
                         capture_output=True, text=True).stdout
    table = {p: (set(), set()) for p in paths}
    for line in out.splitlines():
        path = line.split(":", 1)[0]
        parts = line[len(path) + 1:].split()
        defined, needed = table.setdefault(path, (set(), set()))
        if len(parts) == 2 and parts[0] == "U":
            needed.add(parts[1])
        elif len(parts) == 3 and parts[1] in "TDRBCVWi":
            defined.add(parts[2])
    return table


def cycles(edges, nodes):
    """The strongly connected components of more than one file (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build")
    ap.add_argument("objects", nargs="*", help="the objects to check")
    ap.add_argument("--object", action="append", default=[],
                    help="LAYER:FILE.o, an extra object in a layer")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    objs = objects(a.build, [p for p in a.objects if p.endswith(".o")])
    for spec in a.object:
        layer, _, path = spec.partition(":")
        if layer not in LAYERS or not os.path.exists(path):
            sys.exit("check_layers: --object %s: want LAYER:FILE.o with LAYER one of %s"
                     % (spec, ", ".join(LAYERS)))
        objs.append((layer, "extra/" + os.path.basename(path)[:-2], path))
    owner, layer_of, needs = {}, {}, {}
    table = symbols([path for _, _, path in objs])
    for layer, label, path in objs:
        defined, needed = table[path]
        layer_of[label] = layer
        needs[label] = needed
        for s in defined:
            owner.setdefault(s, label)
    edges, bad = {}, []
    for label, needed in needs.items():
        for s in sorted(needed):
            dep = owner.get(s)
            if dep is None or dep == label:
                continue  # a system library's, or its own
            edges.setdefault(label, set()).add(dep)
            lu, ld = LAYERS.index(layer_of[label]), LAYERS.index(layer_of[dep])
            if ld > lu:
                bad.append("back-edge: %s (%s) calls %s of %s (%s)"
                           % (label, layer_of[label], s, dep, layer_of[dep]))
    for comp in cycles(edges, needs.keys()):
        bad.append("circle: %s call each other" % ", ".join(comp))
    for line in bad:
        print(line)
    if bad:
        print("check_layers: %d violations of %s" % (len(bad), " -> ".join(LAYERS)))
        return 1
    if not a.quiet:
        n = sum(len(v) for v in edges.values())
        print("check_layers: %d files, %d file-to-file calls, all downward or "
              "sideways, no circle" % (len(objs), n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
