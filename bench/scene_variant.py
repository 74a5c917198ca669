#!/usr/bin/env python3
"""Writes a variant of a scene file: the grid at another resolution and solver settings
changed, for the benchmark scripts that run one scene at several sizes or settings.

  bench/scene_variant.py SCENE OUT [--resolution N] [--solver KEY=VALUE ...]
                         [--obj [--shuffle SEED]]

VALUE is read as JSON (1e-3, 5000, true), else kept as a string. --obj writes the grid as a
Wavefront OBJ mesh beside OUT (OUT with .obj), the same vertices and triangles as the solver's
own grid (sim/src/mesh.cc, MakeGrid), and the pinned edges as a vertex list; --shuffle SEED
numbers its vertices in a random order instead (what a mesh's numbering costs the solver)."""
import argparse
import json
import os
import random


def grid_mesh(size, resolution):
    """The solver's grid: vertices row by row, the diagonal alternating from row to row."""
    (sx, sy), (nx, ny) = size, resolution
    positions = [(sx * i / (nx - 1), sy * j / (ny - 1), 0.0) for j in range(ny) for i in range(nx)]
    triangles = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            a = i + nx * j
            b, c, d = a + 1, a + 1 + nx, a + nx
            triangles += [(a, b, c), (a, c, d)] if j % 2 == 0 else [(a, b, d), (b, c, d)]
    return positions, triangles


def edge_vertices(edge, nx, ny):
    return {"x-": [nx * j for j in range(ny)], "x+": [nx - 1 + nx * j for j in range(ny)],
            "y-": list(range(nx)), "y+": [nx * (ny - 1) + i for i in range(nx)]}[edge]


def numbering(count, seed):
    """order[new index] = the grid's vertex: the grid's own order, or (seed) a random one"""
    order = list(range(count))
    if seed is not None:
        random.Random(seed).shuffle(order)
    return order


def as_obj(scene, out, seed):
    """Replaces the scene's grid by an OBJ file of the same mesh, numbered in the order `seed`
    shuffles it to (None: the grid's own order)."""
    grid = scene["mesh"]["grid"]
    nx, ny = grid["resolution"]
    positions, triangles = grid_mesh(grid["size"], grid["resolution"])
    order = numbering(len(positions), seed)
    number = {old: new for new, old in enumerate(order)}
    obj = os.path.splitext(out)[0] + ".obj"
    with open(obj, "w") as f:
        for old in order:
            f.write("v %r %r %r\n" % positions[old])
        for t in triangles:
            f.write("f %d %d %d\n" % tuple(number[v] + 1 for v in t))
    scene["mesh"] = {"obj": os.path.basename(obj), "warp": [1.0, 0.0, 0.0]}
    pin = scene.get("pin", {})
    pinned = set(number[v] for v in pin.get("vertices", []))
    for edge in pin.get("edges", []):
        pinned.update(number[v] for v in edge_vertices(edge, nx, ny))
    if pin:
        scene["pin"] = {"vertices": sorted(pinned)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scene", help="the scene file (JSON) to start from")
    parser.add_argument("out", help="where to write the variant")
    parser.add_argument("--resolution", type=int, help="vertices along each side of the grid")
    parser.add_argument("--solver", action="append", default=[], metavar="KEY=VALUE",
                        help="a solver setting to set (repeatable)")
    parser.add_argument("--obj", action="store_true", help="the grid as an OBJ mesh beside OUT")
    parser.add_argument("--shuffle", type=int, metavar="SEED",
                        help="with --obj: the vertices numbered in a random order")
    args = parser.parse_args()
    if args.shuffle is not None and not args.obj:
        parser.error("--shuffle needs --obj")
    with open(args.scene) as f:
        scene = json.load(f)
    if args.resolution:
        scene["mesh"]["grid"]["resolution"] = [args.resolution, args.resolution]
        scene["name"] = f'{scene.get("name", "scene")} ({args.resolution} x {args.resolution} vertices)'
    for setting in args.solver:
        key, _, text = setting.partition("=")
        try:
            value = json.loads(text)
        except json.JSONDecodeError:
            value = text
        scene.setdefault("solver", {})[key] = value
    if args.obj:
        as_obj(scene, args.out, args.shuffle)
    with open(args.out, "w") as f:
        json.dump(scene, f, indent=1)


if __name__ == "__main__":
    main()
