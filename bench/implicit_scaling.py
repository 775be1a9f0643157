#!/usr/bin/python3
"""Cost per simulated second against the number of cells on a 2D ring, SSP-RK3 against ROS2.

Two beds, each run for a short window at every resolution with both schemes:
  sinusoid  configs/verification/flat_bed_sinusoid.toml (a small sinusoid on thick sand, no
            bubble, no slip face: the smooth case), 2 s;
  heap      flume case c's heap and flow on its 6 m ring (a slip face forms at once), 1 s.
Diagnostics are sampled only at the window's end, so that their samples do not set the step.
SSP-RK3 runs at the scene's settings (its step is the stability limit or the bed-change bound);
ROS2 (physics.md §10.8) runs with its error control (the sinusoid: relative 1e-12, absolute
1e-10 m, the bound off, so that only the error estimate sets the step) or with the bed-change
bound (the heap: f = 1 on the step's actual change, the error control off). Each ROS2 run is
compared with the SSP-RK3 run of the same grid: the L2 difference of the final beds over the L2
of the SSP-RK3 bed's relief (h minus its mean). The exponent p of cost ~ N^p is fitted between
consecutive grids and over the whole range.

Usage: /usr/bin/python3 bench/implicit_scaling.py [--nx 4096,8192,16384,32768,65536]
       [--beds sinusoid,heap] [--out DIR] [--dunes PATH] [--resume]
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

import netCDF4
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_DUNES = os.path.join(ROOT, "build", "release", "dunes")
SINUSOID = os.path.join(ROOT, "configs", "verification", "flat_bed_sinusoid.toml")
HEAP_WINDOW = 1.0      # s
SINUSOID_WINDOW = 2.0  # s
HEAP = """# flume case c (configs/flume/case_c.toml): its heap, flow and calibrated shear, {window} s
[grid]
nx = {nx}
length = 6.0
[shear]
A = 5.0
B = 0.65
[transport]
slope_mu = 0.2
[flow]
fluid = "water"
u_star = 0.103
[initial]
shape = "heap"
height = 0.073
length = 0.39
[time]
duration = {window}
[diagnostics]
every = {window}
[output]
every = {window}
"""
SCHEMES = {
    "sinusoid": {"ssp_rk3": [],
                 "ros2": ['time.integrator="ros2"', "time.relative_tolerance=1e-12",
                          "time.absolute_tolerance=1e-10", "time.max_dh_repose_fraction=1000"]},
    "heap": {"ssp_rk3": [],
             "ros2": ['time.integrator="ros2"', "time.relative_tolerance=0.9",
                      "time.absolute_tolerance=1", "time.max_dh_repose_fraction=1"]},
}


def scene_file(bed, nx, out_dir):
    if bed == "sinusoid":
        return SINUSOID, [f"grid.nx={nx}", f"time.duration={SINUSOID_WINDOW}",
                          f"output.every={SINUSOID_WINDOW}",
                          f"diagnostics.every={SINUSOID_WINDOW}"]
    path = os.path.join(out_dir, f"heap_{nx}.toml")
    with open(path, "w") as f:
        f.write(HEAP.format(nx=nx, window=HEAP_WINDOW))
    return path, []


def run(dunes, bed, scheme, nx, out_dir, resume):
    name = os.path.join(out_dir, f"{bed}_{scheme}_{nx}")
    if resume and os.path.exists(name + ".json"):
        with open(name + ".json") as f:
            return json.load(f)
    scene, settings = scene_file(bed, nx, out_dir)
    cmd = [dunes, "run", scene, "-q", "--overwrite", "-o", name + ".nc"]
    for s in settings + SCHEMES[bed][scheme]:
        cmd += ["--set", s]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {done.stderr.strip()}")
    m = re.search(r"run finished: t = (\S+) s, (\d+) steps, (\S+) s wall", done.stdout)
    row = {"bed": bed, "scheme": scheme, "nx": nx, "simulated_s": float(m[1]),
           "steps": int(m[2]), "wall_s": float(m[3]), "path": name + ".nc"}
    row["cost_s_per_s"] = row["wall_s"] / row["simulated_s"]
    with open(name + ".json", "w") as f:
        json.dump(row, f)
    return row


def final_bed(path):
    with netCDF4.Dataset(path) as ds:
        return np.asarray(ds["h"][-1], dtype=float)


def difference(path, reference):
    h, r = final_bed(path), final_bed(reference)
    relief = r - r.mean()
    return float(np.sqrt(np.mean((h - r) ** 2) / np.mean(relief ** 2)))


def exponent(rows):
    n = np.log([r["nx"] for r in rows])
    c = np.log([r["cost_s_per_s"] for r in rows])
    return float(np.polyfit(n, c, 1)[0]) if len(rows) > 1 else math.nan


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", default="4096,8192,16384,32768,65536")
    ap.add_argument("--beds", default="sinusoid,heap")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "implicit_scaling"))
    ap.add_argument("--dunes", default=DEFAULT_DUNES)
    ap.add_argument("--resume", action="store_true")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    grids = [int(n) for n in a.nx.split(",")]
    for bed in a.beds.split(","):
        rows = {s: [run(a.dunes, bed, s, nx, a.out, a.resume) for nx in grids]
                for s in SCHEMES[bed]}
        print(f"\n{bed}: cost per simulated second (wall s / s), steps, and ROS2 against "
              "SSP-RK3 on the same grid")
        print("| nx | SSP-RK3 steps | SSP-RK3 cost | ROS2 steps | ROS2 cost | speed-up | "
              "ROS2 - SSP-RK3 (L2 / relief) |")
        print("|---|---|---|---|---|---|---|")
        for e, i in zip(rows["ssp_rk3"], rows["ros2"]):
            print(f"| {e['nx']} | {e['steps']} | {e['cost_s_per_s']:.3g} | {i['steps']} | "
                  f"{i['cost_s_per_s']:.3g} | {e['cost_s_per_s'] / i['cost_s_per_s']:.2f} | "
                  f"{difference(i['path'], e['path']):.2e} |")
        for s, r in rows.items():
            steps = ", ".join(f"{exponent(r[k:k + 2]):.2f}" for k in range(len(r) - 1))
            print(f"{s}: cost ~ N^{exponent(r):.2f} over {grids[0]}-{grids[-1]} "
                  f"(between consecutive grids: {steps})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
