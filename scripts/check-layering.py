#!/usr/bin/env python3
"""Checks the module layering of a configured build (issue 13, shared/STYLE.md).

    scripts/check-layering.py BUILD_DIR

Reads BUILD_DIR/module-graph.txt (written at configure time by scripts/module_graph.cmake: one
"TARGET -> DEPENDENCY" per direct link between plumbline's own targets) and fails when
  - the product (the window plumbline-app, and every core library) reaches the generator
    (plumbline_synth) or the evaluation (plumbline_eval), directly or through another target;
  - a library links one above it in the layer order below (dependencies point one way).
"""
import sys

# Lowest first; a target may link only targets earlier in this list (or at its own level).
LAYERS = [
    ["plumbline_util"],
    ["plumbline_geometry"],
    ["plumbline_image"],
    ["plumbline_cad", "plumbline_bcf", "plumbline_slam"],
    ["plumbline_project"],
    ["plumbline_inputs"],
    ["plumbline_registration", "plumbline_planes"],
    ["plumbline_spatial"],
    ["plumbline_texture", "plumbline_metric", "plumbline_synth"],
    ["plumbline_eval", "plumbline_report", "plumbline_app_core"],
    ["plumbline", "plumbline-app"],
]
EVALUATION = {"plumbline_synth", "plumbline_eval"}
# What may reach the evaluation: the CLI (its eval and synth commands) and evaluation itself.
MAY_EVALUATE = {"plumbline", "plumbline_eval", "plumbline_synth"}


def main():
    path = sys.argv[1] + "/module-graph.txt"
    edges = {}
    for line in open(path):
        if "->" in line:
            a, b = (x.strip() for x in line.split("->"))
            edges.setdefault(a, set()).add(b)
    level = {t: i for i, layer in enumerate(LAYERS) for t in layer}
    problems = []
    for a, deps in sorted(edges.items()):
        for b in sorted(deps):
            if a in level and b in level and level[b] > level[a]:
                problems.append(f"{a} links {b}, a layer above it")

    def reach(t, seen):
        for d in edges.get(t, ()):
            if d not in seen:
                seen.add(d)
                reach(d, seen)
        return seen

    for t in sorted(level):
        if t in MAY_EVALUATE:
            continue
        bad = reach(t, set()) & EVALUATION
        if bad:
            problems.append(f"{t} reaches {', '.join(sorted(bad))}: the product must not ship the generator")
    unknown = sorted((set(edges) | {d for ds in edges.values() for d in ds}) - set(level))
    for t in unknown:
        problems.append(f"{t} is in no layer of scripts/check-layering.py: place it")
    for p in problems:
        print(p)
    if not problems:
        print(f"layering: {sum(len(d) for d in edges.values())} links between {len(level)} targets, all downwards; "
              "no product target reaches synth or eval")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
