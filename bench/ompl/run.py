#!/usr/bin/env python3
"""OMPL baseline for `lie plan`: RRT-Connect in the Reeds-Shepp space.

Builds `reeds_shepp_parking.cpp` against Debian's `libompl-dev` (OMPL 1.5;
`apt-get install libompl-dev`), converts each scene of `examples/scenes/`
to its input, and plans every seed in a process of its own (OMPL's seed is
global and set once per process). Prints, per scene and range, the same
figures as `lie bench`'s planning rows: solved (exact solutions) out of the
seeds, solved within 2 s, median and max time, median length and gear
changes of the solved paths, how many solved paths pass a re-check at
0.5 mm of rear-axle motion, and the obstacle-free Reeds-Shepp distance
(a lower bound of the length). Times are CPU seconds of the planning
process (the planner is stopped on CPU time, so that load does not starve
it); `lie plan`'s are wall seconds.

Not part of CI. Usage:
    python3 bench/ompl/run.py [--seeds 100] [--time 5] [--ranges 0,0.5]
        [--simplify] [scene.json ...]
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def scene_text(path):
    """The C++ program's input for the scene JSON at `path`."""
    with open(path) as f:
        s = json.load(f)
    car = s["car"]
    lines = [
        f"car {car['length']} {car['width']} {car['wheelbase']} {car['rear_overhang']}",
        "start {} {} {}".format(*s["start"][:3]),
        "goal {} {} {}".format(*s["goal"][:3]),
        "bounds {} {} {} {}".format(*s["bounds"]["min"], *s["bounds"]["max"]),
        f"limits {s['limits']['phi_max']} {s['limits']['theta_max']}",
    ]
    for o in s["obstacles"]:
        (kind, v), = o.items()
        if kind == "cuboid":
            lines.append("box {} {} {} {} {}".format(*v["center"], *v["half_extents"], v.get("angle", 0.0)))
        elif kind == "ball":
            lines.append("ball {} {} {}".format(*v["center"], v["radius"]))
        elif kind == "polygon":
            pts = v["points"] if isinstance(v, dict) else v
            lines.append("poly {} {}".format(len(pts), " ".join(f"{x} {y}" for x, y in pts)))
        else:
            sys.exit(f"{path}: obstacle kind {kind!r} is not supported here")
    return "\n".join(lines) + "\n"


def build(out):
    cmd = [
        "g++", "-O2", "-std=c++14", os.path.join(HERE, "reeds_shepp_parking.cpp"),
        "-I/usr/include/ompl-1.5", "-I/usr/include/eigen3", "-o", out,
        "-lompl", "-lpthread",
    ]
    subprocess.run(cmd, check=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--time", type=float, default=5.0)
    ap.add_argument("--ranges", default="0,0.5", help="RRT-Connect ranges; 0 is OMPL's default")
    ap.add_argument("--simplify", action="store_true", help="simplify solved paths (counted in the time)")
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    scenes = a.scenes or sorted(
        os.path.join(ROOT, "examples", "scenes", f)
        for f in os.listdir(os.path.join(ROOT, "examples", "scenes"))
        if f.endswith(".json")
    )
    exe = os.path.join(tempfile.mkdtemp(), "reeds_shepp_parking")
    build(exe)
    print("| scene | range | solved | within 2 s | median / max CPU time (s) | median length (m) | median gear changes | re-check ok | free-space RS distance (m) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for sc in scenes:
        text = scene_text(sc)
        for r in (float(x) for x in a.ranges.split(",")):
            runs = []
            for seed in range(1, a.seeds + 1):
                p = subprocess.run(
                    [exe, str(seed), str(a.time), str(r), "1" if a.simplify else "0"],
                    input=text, capture_output=True, text=True, check=True,
                )
                runs.append(json.loads(p.stdout))
            ok = [x for x in runs if x["solved"]]
            times = [x["time"] for x in runs]
            med = lambda v: statistics.median(v) if v else math.nan
            print(
                f"| {os.path.basename(sc)} | {'default' if r <= 0 else r} | {len(ok)}/{len(runs)} "
                f"| {sum(1 for x in ok if x['time'] <= 2.0)} "
                f"| {med(times):.3f} / {max(times):.3f} "
                f"| {med([x['length'] for x in ok]):.2f} | {med([x['cusps'] for x in ok])} "
                f"| {sum(1 for x in ok if x['recheck_ok'])}/{len(ok)} | {runs[0]['rs_distance']:.2f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
