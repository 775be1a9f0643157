#!/usr/bin/python3
"""Calibrate the shape parameters of the flume scenes against the developed 2 kg dunes.

The reference study's developed dunes g, h and i (Z and L, validation/data/flume_cases.csv) are
the developed states of heaps a, b and c. For every combination of the parameters given on the
command line this script develops heaps a, b and c to steady (the first flow phase only, with
the scene defaults otherwise), reads the developed crest height Z and length L the model reports
(the first phase's phase_Z and phase_L_eq of each output), and scores the combination by the
sum of squared relative residuals of Z and L over the three dunes. Only shape is fitted: no
time scale and no static fraction enters the score.

Usage:
  /usr/bin/python3 scripts/calibrate_flume.py --set shear.B=0.55,0.65,0.75 \\
      --set transport.slope_mu=0.3,0.4,0.5 [-j 2] [--nx 4096] [--out results.csv]
Each --set gives a key and its candidate values; the grid is their cartesian product.
"""
import argparse
import concurrent.futures as futures
import csv
import itertools
import os
import subprocess
import sys
import tempfile

import netCDF4

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DUNES = os.path.join(ROOT, "build", "release", "dunes")
HEAPS = {"a": "g", "b": "h", "c": "i"}  # heap case -> its measured developed dune


def read_cases():
    with open(os.path.join(ROOT, "validation", "data", "flume_cases.csv")) as f:
        rows = [line for line in f if not line.startswith("#")]
    return {r["case"]: r for r in csv.DictReader(rows)}


def scene_text(heap, nx):
    u = float(heap["ustar_m_s"])
    t_c_guess = 350.0 * 0.5 * (0.05 / u) ** 3  # only sizes the guard: ~12 t_c
    return f"""[grid]
nx = {nx}
length = 6.0
[flow]
u_star = {u}
[[flow.phase]]
direction = 1
steady = true
max_duration = {12 * t_c_guess:.1f}
[initial]
shape = "heap"
height = {float(heap['Z_mm']) / 1000}
length = {float(heap['L_mm']) / 1000}
[output]
every = {max(0.5, t_c_guess / 40):.2f}
"""


def develop(case, heap, overrides, nx, workdir):
    tag = case + "_" + "_".join(f"{k}={v}" for k, v in overrides)
    scene = os.path.join(workdir, tag + ".toml")
    out = os.path.join(workdir, tag + ".nc")
    with open(scene, "w") as f:
        f.write(scene_text(heap, nx))
    cmd = [DUNES, "run", scene, "-q", "--overwrite", "-o", out]
    for k, v in overrides:
        cmd += ["--set", f"{k}={v}"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    with netCDF4.Dataset(out) as ds:
        return tuple(float(ds[f"phase_{name}"][0]) for name in ("Z", "L_eq", "steady"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--set", action="append", default=[], metavar="KEY=V1,V2,...")
    ap.add_argument("-j", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--nx", type=int, default=4096)
    ap.add_argument("--out", default="")
    args = ap.parse_args()
    axes = []
    for item in args.set:
        key, _, values = item.partition("=")
        axes.append([(key, v) for v in values.split(",")])
    combos = list(itertools.product(*axes)) if axes else [()]
    cases = read_cases()
    rows = []
    with tempfile.TemporaryDirectory() as work, futures.ThreadPoolExecutor(args.j) as pool:
        jobs = {pool.submit(develop, c, cases[c], combo, args.nx, work): (combo, c)
                for combo in combos for c in HEAPS}
        results = {}
        for job in futures.as_completed(jobs):
            combo, c = jobs[job]
            results[(combo, c)] = job.result()
    for combo in combos:
        row = {k: v for k, v in combo}
        score = 0.0
        for c, dev in HEAPS.items():
            Z, L, steady = results[(combo, c)]
            rZ = Z / (float(cases[dev]["Z_mm"]) / 1000) - 1
            rL = L / (float(cases[dev]["L_mm"]) / 1000) - 1
            row.update({f"Z_{dev}_mm": round(Z * 1000, 2), f"L_{dev}_mm": round(L * 1000, 1),
                        f"resZ_{dev}": round(rZ, 4), f"resL_{dev}": round(rL, 4),
                        f"steady_{c}": int(steady)})
            score += rZ * rZ + rL * rL
        row["score"] = round(score, 5)
        rows.append(row)
    rows.sort(key=lambda r: r["score"])
    writer = csv.DictWriter(sys.stdout, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    if args.out:
        with open(args.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
