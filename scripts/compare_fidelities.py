#!/usr/bin/python3
"""Compare the three fidelities on one scene: a 2D profile, the sliced 3D model and the full 3D
shear kernel, side by side.

Runs SCENE_2D as it is, and SCENE_3D twice (`slices.shear = "slices"` and `"full"`), then prints
for each: T_dev/t_c, T_rev/t_c and T_rev/T_dev of the 2D dune or the 3D run's central slice,
the same from the horn length's plateau (3D), the developed Z/L and horn length, and the cost
(wall time, cells, steps). Development is the first flow phase, reversal the first later phase
against it; every number comes from the runs' output attributes and series.

Usage: /usr/bin/python3 scripts/compare_fidelities.py SCENE_2D SCENE_3D [--out DIR]
       [--set KEY=VALUE ...]   (overrides passed to every run, e.g. --set grid.nx=256)
"""
import argparse
import math
import os
import subprocess
import sys
import time

import netCDF4

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DUNES = os.path.join(ROOT, "build", "release", "dunes")


def run(scene, out, overrides):
    cmd = [DUNES, "run", scene, "-q", "--overwrite", "-o", out]
    for o in overrides:
        cmd += ["--set", o]
    start = time.monotonic()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"compare_fidelities: {scene}: {done.stderr.strip()}")
    return time.monotonic() - start


def attr(ds, name):
    return float(ds.getncattr(name)) if name in ds.ncattrs() else math.nan


def summarise(label, path, wall):
    with netCDF4.Dataset(path) as ds:
        phases = [k for k in range(1, 20) if f"phase{k}_direction" in ds.ncattrs()]
        moving = [k for k in phases if attr(ds, f"phase{k}_direction") != 0]
        dev = moving[0] if moving else None
        rev = next((k for k in moving[1:]
                    if attr(ds, f"phase{k}_direction") == -attr(ds, f"phase{dev}_direction")), None)
        def T(k, key="development_time"):  # a phase's time over its t_c (NaN if unknown)
            if not k:
                return math.nan
            t_c = attr(ds, f"phase{k}_t_c")
            return attr(ds, f"phase{k}_{key}") / t_c if t_c > 0 else math.nan
        cells = ds.dimensions["x"].size * (ds.dimensions["y"].size if "y" in ds.dimensions else 1)
        steps = float(ds["steps"][-1])
        row = {"fidelity": label, "T_dev/t_c": T(dev), "T_rev/t_c": T(rev),
               "T_rev/T_dev": T(rev) / T(dev) if dev and rev and T(dev) > 0 else math.nan,
               "horns T_dev/t_c": T(dev, "development_time_horns"),
               "horns T_rev/t_c": T(rev, "development_time_horns"),
               "Z/L": attr(ds, f"phase{dev}_Z_over_L") if dev else math.nan,
               "horn (m)": attr(ds, f"phase{dev}_horn_length") if dev else math.nan,
               "wall (s)": wall, "cells": cells, "steps": steps}
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene_2d")
    ap.add_argument("scene_3d")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "compare"))
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for label, scene, extra in [("2D profile", args.scene_2d, []),
                                ("sliced 3D", args.scene_3d, ["slices.shear=slices"]),
                                ("full 3D", args.scene_3d, ["slices.shear=full"])]:
        out = os.path.join(args.out, label.replace(" ", "_") + ".nc")
        wall = run(scene, out, args.set + extra)
        rows.append(summarise(label, out, wall))
    keys = list(rows[0])
    print(" | ".join(f"{k:>15}" for k in keys))
    for r in rows:
        print(" | ".join(f"{r[k]:>15.4g}" if isinstance(r[k], float) else f"{r[k]:>15}"
                         for k in keys))


if __name__ == "__main__":
    main()
