#!/usr/bin/python3
"""Speed against accuracy on flume case c (heap -> steady -> stop -> reversed -> steady).

Runs a converged reference (8192 cells, SSP-RK3 at a quarter of its stability limit), then a grid
of resolutions and integrators (the grid.accuracy presets are SSP-RK3 at 1024, 2048 and 4096
cells here, marked on the figure), and for each prints the wall time, steps, flux evaluations and
the error against the reference in: the final profile (L2 over the reference's sand, after
putting both crests at the same place), T_dev/t_c, T_rev/t_c and the developed Z/L. Writes the
table (CSV) and the Pareto figure (error against wall time).

Usage: /usr/bin/python3 bench/accuracy_trade.py [--out DIR] [--nx 1024,2048,4096]
       [--reference-nx 8192] [-j 1]
The runs are serial by default so that wall times compare; -j 2 halves the time on two idle
cores at the price of noisier timings.
"""
import argparse
import concurrent.futures as futures
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import netCDF4  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "validation"))
import flume  # noqa: E402  (running a case and reading its summary)

REFERENCE = ("reference", ["time.cfl=0.25"])
# grid.accuracy presets (SSP-RK3 at time.cfl 0.8): the nx they give on case c's 6 m ring.
PRESETS = {1024: "fast", 2048: "balanced", 4096: "accurate"}
INTEGRATORS = {  # label -> --set overrides
    "ssp_rk3 cfl 0.8": [],
    "ssp_rk3 cfl 0.4": ["time.cfl=0.4"],
    "heun_euler 1e-3": ['time.integrator="heun_euler"', "time.relative_tolerance=1e-3"],
    "bogacki_shampine 1e-3": ['time.integrator="bogacki_shampine"',
                              "time.relative_tolerance=1e-3"],
    "bogacki_shampine 1e-5": ['time.integrator="bogacki_shampine"',
                              "time.relative_tolerance=1e-5", "time.absolute_tolerance=1e-8"],
}


def final_profile(path):
    with netCDF4.Dataset(path) as ds:
        x = ds["x"][:].astype(float)
        e = (ds["h"][-1] - ds["h_floor"][:]).astype(float)
        steps = int(ds["steps"][-1])
    return x, e, steps


def profile_error(run, ref):
    """L2 difference of the final sand thickness, crests superposed, over the reference's L2."""
    (x, e, _), (xr, er, _) = run, ref
    length = xr[-1] - xr[0] + (xr[1] - xr[0])
    shift = x[np.argmax(e)] - xr[np.argmax(er)]
    moved = np.interp((x - shift - xr[0]) % length + xr[0], xr, er, period=length)
    return float(np.sqrt(np.mean((e - moved) ** 2) / np.mean(moved ** 2)))


def relative(a, b):
    return abs(a / b - 1.0) if all(map(math.isfinite, (a, b))) and b else math.nan


def run(label, nx, settings, out_dir):
    name = f"{label.replace(' ', '_')}_nx{nx}"
    path, wall = flume.run_case("c", nx, out_dir, settings=settings, name=name)
    row = flume.summarise("c", path, nx)
    row.update({"label": label, "path": path, "wall_s": wall})
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "accuracy_trade"))
    ap.add_argument("--nx", default="1024,2048,4096")
    ap.add_argument("--reference-nx", type=int, default=8192)
    ap.add_argument("-j", type=int, default=1)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    grid = [(label, int(nx), s) for nx in args.nx.split(",") for label, s in INTEGRATORS.items()]
    ref = run(REFERENCE[0], args.reference_nx, REFERENCE[1], args.out)
    with futures.ThreadPoolExecutor(args.j) as pool:
        rows = list(pool.map(lambda g: run(g[0], g[1], g[2], args.out), grid))
    ref_profile = final_profile(ref["path"])
    table = []
    for r in rows:
        prof = final_profile(r["path"])
        table.append({
            "integrator": r["label"], "nx": r["nx"], "wall_s": round(r["wall_s"], 2),
            "steps": prof[2],
            "profile_L2": profile_error(prof, ref_profile),
            "T_dev_over_tc": r.get("T_dev_over_tc", math.nan),
            "err_T_dev": relative(r.get("T_dev_over_tc", math.nan), ref["T_dev_over_tc"]),
            "err_T_rev": relative(r.get("T_rev_over_tc", math.nan), ref["T_rev_over_tc"]),
            "err_Z_over_L": relative(r.get("Z_over_L", math.nan), ref["Z_over_L"]),
            "mass_error": r["mass_error"]})
    keys = list(table[0])
    with open(os.path.join(args.out, "trade.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(table)
    print(f"reference: nx {args.reference_nx}, {' '.join(REFERENCE[1])}: T_dev/t_c "
          f"{ref['T_dev_over_tc']:.4f}, T_rev/t_c {ref['T_rev_over_tc']:.4f}, Z/L "
          f"{ref['Z_over_L']:.4f}, wall {ref['wall_s']:.1f} s")
    print("| integrator | nx | wall (s) | steps | profile L2 | err T_dev/t_c | err T_rev/t_c "
          "| err Z/L |")
    print("|---|---|---|---|---|---|---|---|")
    for t in table:
        print(f"| {t['integrator']} | {t['nx']} | {t['wall_s']:.1f} | {t['steps']} | "
              f"{t['profile_L2']:.2e} | {t['err_T_dev']:.2e} | {t['err_T_rev']:.2e} | "
              f"{t['err_Z_over_L']:.2e} |")
    fig, ax = plt.subplots(figsize=(7, 5))
    for label in INTEGRATORS:
        pts = [t for t in table if t["integrator"] == label]
        ax.loglog([t["wall_s"] for t in pts], [t["profile_L2"] for t in pts], "o-", label=label)
        for t in pts:
            ax.annotate(str(t["nx"]), (t["wall_s"], t["profile_L2"]), fontsize=7)
    front, best = [], math.inf
    for t in sorted(table, key=lambda t: t["wall_s"]):
        if t["profile_L2"] < best:
            best = t["profile_L2"]
            front.append(t)
    ax.loglog([t["wall_s"] for t in front], [t["profile_L2"] for t in front], "k--", lw=0.8,
              label="Pareto front")
    for t in table:
        if t["integrator"] == "ssp_rk3 cfl 0.8" and t["nx"] in PRESETS:
            ax.plot(t["wall_s"], t["profile_L2"], "ks", mfc="none", ms=11)
            ax.annotate(f'preset "{PRESETS[t["nx"]]}"', (t["wall_s"], t["profile_L2"]),
                        xytext=(6, -12), textcoords="offset points", fontsize=8)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("final profile L2 error (relative)")
    ax.set_title("flume case c, full cycle: error against cost")
    ax.legend(fontsize=8)
    fig.tight_layout()
    figure = os.path.join(args.out, "pareto.png")
    fig.savefig(figure, dpi=110)
    print(f"table: {os.path.join(args.out, 'trade.csv')}\nfigure: {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
