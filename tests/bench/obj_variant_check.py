#!/usr/bin/env python3
"""Test (ctest bench_scene_variant_obj): bench/scene_variant.py --obj writes the solver's own
grid as an OBJ mesh. Numbered as the grid is, the OBJ scene gives the grid scene's run to the
bit; numbered at random (--shuffle), the same motion to the PCG's tolerance (another SSOR order),
on the double sweeps (the numbering does not pair up).

  obj_variant_check.py FABRIC_SIM SCENE_VARIANT SCENE WORKDIR"""
import importlib.util
import json
import os
import subprocess
import sys

STEPS = 300
SEED = 5


def run(fabric_sim, scene, out):
    subprocess.run([fabric_sim, "run", scene, "--steps", str(STEPS), "--quiet", "--output", out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


def main():
    fabric_sim, variant, scene, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    natural, shuffled = os.path.join(work, "natural.json"), os.path.join(work, "shuffled.json")
    tight = os.path.join(work, "tight.json")
    subprocess.run([sys.executable, variant, scene, natural, "--obj"], check=True)
    subprocess.run([sys.executable, variant, scene, tight, "--solver", "tolerance=1e-9", "--solver",
                    "velocity_tolerance=1e-12", "--solver", "max_iterations=2000"], check=True)
    subprocess.run([sys.executable, variant, scene, shuffled, "--obj", "--shuffle", str(SEED)], check=True)
    grid = run(fabric_sim, scene, os.path.join(work, "grid.out.json"))
    same = run(fabric_sim, natural, os.path.join(work, "natural.out.json"))
    other = run(fabric_sim, shuffled, os.path.join(work, "shuffled.out.json"))
    reference = run(fabric_sim, tight, os.path.join(work, "tight.out.json"))["positions"]
    # the shuffled mesh renumbered in rows, its pins translated by the map
    renumbered_obj, mapping = os.path.join(work, "renumbered.obj"), os.path.join(work, "map.json")
    subprocess.run([fabric_sim, "renumber", os.path.join(work, "shuffled.obj"), renumbered_obj, "--map", mapping],
                   check=True, stdout=subprocess.DEVNULL)
    with open(shuffled) as f:
        renumbered_scene = json.load(f)
    with open(mapping) as f:
        new_of_old = json.load(f)["new_of_old"]
    renumbered_scene["mesh"]["obj"] = "renumbered.obj"
    renumbered_scene["pin"]["vertices"] = sorted(new_of_old[v] for v in renumbered_scene["pin"]["vertices"])
    renumbered = os.path.join(work, "renumbered.json")
    with open(renumbered, "w") as f:
        json.dump(renumbered_scene, f)
    back = run(fabric_sim, renumbered, os.path.join(work, "renumbered.out.json"))
    failures = []
    if same["positions"] != grid["positions"] or same["pcg"] != grid["pcg"]:
        failures.append("the OBJ in the grid's numbering does not reproduce the grid's run")
    # the shuffled mesh's vertex k is the grid's vertex order[k], as scene_variant.py numbers it
    spec = importlib.util.spec_from_file_location("scene_variant", variant)
    scene_variant = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(scene_variant)
    order = scene_variant.numbering(len(grid["positions"]), SEED)
    unshuffled = [None] * len(order)
    for k, p in enumerate(other["positions"]):
        unshuffled[order[k]] = p

    def distance(a, b):  # the largest coordinate difference, m
        return max(abs(x - y) for p, q in zip(a, b) for x, y in zip(p, q))

    error_grid, error_shuffled = distance(grid["positions"], reference), distance(unshuffled, reference)
    print(f"after {STEPS} steps, from a tight solve: the grid {error_grid:.3g} m, the grid numbered at random "
          f"{error_shuffled:.3g} m (the two {distance(unshuffled, grid['positions']):.3g} m apart); PCG "
          f"iterations a step {other['pcg']['iterations_mean']:.2f} against {grid['pcg']['iterations_mean']:.2f}")
    if not 0.0 < error_grid < 1e-4:  # m: the scene's tolerance, 1e-3, against a 1 cm press
        failures.append(f"the grid's run is {error_grid} m from the tight solve")
    if not error_shuffled < 1.5 * error_grid:
        failures.append(f"the shuffled mesh's run is {error_shuffled} m from the tight solve")
    if back["positions"] != grid["positions"] or back["pcg"] != grid["pcg"]:
        failures.append("the shuffled mesh renumbered by fabric-sim renumber does not give the grid's run")
    if unshuffled == grid["positions"]:
        failures.append("the shuffled mesh's run is the grid's to the bit: was it shuffled?")
    if other["pcg"]["single_precision_sweeps"]:
        failures.append("a randomly numbered mesh ran the paired sweeps")
    for f in failures:
        print("FAIL:", f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
