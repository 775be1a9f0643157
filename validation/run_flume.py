#!/usr/bin/python3
"""Run the flume cases a to i of the reference study and tabulate what the model predicts.

Runs configs/flume/case_{a..i}.toml (a to f: heap -> steady -> stop -> reversed -> steady; g, h, i:
the reversal of the dune developed by a, b, c) at a chosen resolution and writes one row per case
with T_dev/t_c, T_rev/t_c, T_rev/T_dev, the developed Z, L and Z/L, both static fractions of
development and of reversal, and the mass error, read from the outputs' phase attributes.

Usage: /usr/bin/python3 validation/run_flume.py [--nx 4096] [--out DIR] [-j 2] [--cases abc]
Outputs go to DIR/case_X.nc (default out/flume_nx{nx}); the table to DIR/summary.csv and stdout.
"""
import argparse
import concurrent.futures as futures
import csv
import math
import os
import subprocess
import sys

import netCDF4

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DUNES = os.path.join(ROOT, "build", "release", "dunes")
REVERSAL_OF = {"g": "a", "h": "b", "i": "c"}


def run_case(case, nx, out_dir):
    out = os.path.join(out_dir, f"case_{case}.nc")
    cmd = [DUNES, "run", os.path.join(ROOT, "configs", "flume", f"case_{case}.toml"), "-q",
           "--overwrite", "-o", out, "--set", f"grid.nx={nx}"]
    if case in REVERSAL_OF:
        source = os.path.abspath(os.path.join(out_dir, f"case_{REVERSAL_OF[case]}.nc"))
        cmd += ["--set", f'initial.file="{source}"']
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"case {case}: {done.stderr.strip()}")
    mass_error = float("nan")
    for line in done.stdout.splitlines():
        if line.startswith("mass balance error"):
            mass_error = float(line.split(":")[1])
    return out, mass_error


def phase(ds, k, name):
    key = f"phase{k}_{name}"
    return float(ds.getncattr(key)) if key in ds.ncattrs() else math.nan


def summarise(case, path, mass_error, nx):
    with netCDF4.Dataset(path) as ds:
        moving = [k for k in range(1, 10) if f"phase{k}_direction" in ds.ncattrs()
                  and phase(ds, k, "direction") != 0]
        row = {"case": case, "nx": nx, "mass_error": mass_error}
        dev = moving[0]
        T = lambda k: phase(ds, k, "development_time") / phase(ds, k, "t_c")
        if case in REVERSAL_OF:  # a reversal alone: what it starts from is the developed dune
            h0 = ds["h"][0, :] - ds["h_floor"][:]
            row.update({"start_Z_mm": 1000 * float(ds["crest_height"][0]),
                        "start_L_mm": 1000 * float(ds["dune_length"][0]),
                        "T_rev_over_tc": T(dev), "L_eq_rev_mm": 1000 * phase(ds, dev, "L_eq"),
                        "static_rev_never_eroded": phase(ds, dev, "static_fraction_never_eroded"),
                        "static_rev_overlap": phase(ds, dev, "static_fraction_overlap")})
            row["start_Z_over_L"] = row["start_Z_mm"] / row["start_L_mm"]
            return row
        rev = moving[1] if len(moving) > 1 else None
        row.update({"T_dev_over_tc": T(dev), "t_c_s": phase(ds, dev, "t_c"),
                    "L_eq_mm": 1000 * phase(ds, dev, "L_eq"), "Z_mm": 1000 * phase(ds, dev, "Z"),
                    "Z_over_L": phase(ds, dev, "Z_over_L"),
                    "Lstoss_over_L": phase(ds, dev, "Lstoss_over_L"),
                    "static_dev_never_eroded": phase(ds, dev, "static_fraction_never_eroded"),
                    "static_dev_overlap": phase(ds, dev, "static_fraction_overlap")})
        if rev:
            row.update({"T_rev_over_tc": T(rev),
                        "T_rev_over_T_dev": phase(ds, rev, "development_time") /
                        phase(ds, dev, "development_time"),
                        "static_rev_never_eroded": phase(ds, rev, "static_fraction_never_eroded"),
                        "static_rev_overlap": phase(ds, rev, "static_fraction_overlap")})
        return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=4096)
    ap.add_argument("--out", default="")
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--cases", default="abcdefghi")
    args = ap.parse_args()
    out_dir = args.out or os.path.join(ROOT, "out", f"flume_nx{args.nx}")
    os.makedirs(out_dir, exist_ok=True)
    first = [c for c in args.cases if c not in REVERSAL_OF]
    second = [c for c in args.cases if c in REVERSAL_OF]
    rows = {}
    with futures.ThreadPoolExecutor(args.j) as pool:
        for batch in (first, second):  # g, h, i read what a, b, c wrote
            jobs = {pool.submit(run_case, c, args.nx, out_dir): c for c in batch}
            for job in futures.as_completed(jobs):
                c = jobs[job]
                path, err = job.result()
                rows[c] = summarise(c, path, err, args.nx)
    fields = []
    for c in sorted(rows):
        fields += [k for k in rows[c] if k not in fields]
    with open(os.path.join(out_dir, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for c in sorted(rows):
            w.writerow(rows[c])
    w = csv.DictWriter(sys.stdout, fieldnames=fields)
    w.writeheader()
    for c in sorted(rows):
        w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in rows[c].items()})


if __name__ == "__main__":
    main()
