#!/usr/bin/env python3
"""Writes a variant of a scene file: the grid at another resolution and solver settings
changed, for the benchmark scripts that run one scene at several sizes or settings.

  bench/scene_variant.py SCENE OUT [--resolution N] [--solver KEY=VALUE ...]

VALUE is read as JSON (1e-3, 5000, true), else kept as a string."""
import argparse
import json


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scene", help="the scene file (JSON) to start from")
    parser.add_argument("out", help="where to write the variant")
    parser.add_argument("--resolution", type=int, help="vertices along each side of the grid")
    parser.add_argument("--solver", action="append", default=[], metavar="KEY=VALUE",
                        help="a solver setting to set (repeatable)")
    args = parser.parse_args()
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
    with open(args.out, "w") as f:
        json.dump(scene, f, indent=1)


if __name__ == "__main__":
    main()
