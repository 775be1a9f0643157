#!/usr/bin/python3
"""Speed against accuracy on flume case c or on the barchan scene, each through its full cycle.

Runs a converged reference, then a grid of resolutions and integrators, and for each prints the
wall time, steps, flux evaluations (right-hand sides) and the error against the reference in:
the final profile (L2 over the reference's sand, after putting both crests at the same place),
T_dev/t_c, T_rev/t_c and the developed Z/L. Writes the table (CSV) and the Pareto figure (error
against wall time) with the grid.accuracy presets marked.

  --scene flume    case c (heap -> steady -> stop -> reversed -> steady) on its 6 m ring;
                   reference 8192 cells at a quarter of the stability limit; grid 1024, 2048,
                   4096 cells (the presets "fast", "balanced", "accurate" on this ring).
  --scene barchan  configs/barchan/aeolian_gaussian_hill.toml (hill -> barchan -> reversed),
                   the central slice's profile and times; reference 1024 x 256 cells (dx/2;
                   validation/run_all --barchan makes it as out/barchan/barchan_3d_fine.nc,
                   which --reference-file takes); grid 256 x 64 to 768 x 192, the scene's
                   512 x 128 among them (the "fast" preset there: presets set nx only).

Usage: /usr/bin/python3 bench/accuracy_trade.py [--scene flume|barchan] [--out DIR]
       [--nx LIST] [--reference-nx N] [--reference-file RUN.nc] [--integrators LABELS]
       [-j 1] [--resume] [--dunes PATH]
The runs are serial by default so that wall times compare; -j 2 halves the time on two idle
cores at the price of noisier timings. --resume keeps every run already finished in DIR.
"""
import argparse
import concurrent.futures as futures
import csv
import json
import math
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import netCDF4  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "validation"))
import flume  # noqa: E402  (running a flume case, phase attributes)

INTEGRATORS = {  # label -> --set overrides
    "ssp_rk3 cfl 0.8": [],
    "ssp_rk3 cfl 0.4": ["time.cfl=0.4"],
    "heun_euler 1e-3": ['time.integrator="heun_euler"', "time.relative_tolerance=1e-3"],
    "bogacki_shampine 1e-3": ['time.integrator="bogacki_shampine"',
                              "time.relative_tolerance=1e-3"],
    "bogacki_shampine 1e-5": ['time.integrator="bogacki_shampine"',
                              "time.relative_tolerance=1e-5", "time.absolute_tolerance=1e-8"],
    # ROS2 (physics.md §10.8) with its step left to the bed-change bound on the step's actual
    # change (f = time.max_dh_repose_fraction), and with its error control at 1e-3
    "ros2 f 0.25": ['time.integrator="ros2"', "time.relative_tolerance=0.9",
                    "time.absolute_tolerance=1"],
    "ros2 f 0.5": ['time.integrator="ros2"', "time.relative_tolerance=0.9",
                   "time.absolute_tolerance=1", "time.max_dh_repose_fraction=0.5"],
    "ros2 f 1": ['time.integrator="ros2"', "time.relative_tolerance=0.9",
                 "time.absolute_tolerance=1", "time.max_dh_repose_fraction=1"],
    "ros2 f 2": ['time.integrator="ros2"', "time.relative_tolerance=0.9",
                 "time.absolute_tolerance=1", "time.max_dh_repose_fraction=2"],
    "ros2 1e-3": ['time.integrator="ros2"', "time.relative_tolerance=1e-3",
                  "time.absolute_tolerance=1e-5", "time.max_dh_repose_fraction=1"],
    "ros2 defaults": ['time.integrator="ros2"'],  # 1e-4, 1e-6 m, f = 0.25
}
BARCHAN_SCENE = os.path.join(ROOT, "configs", "barchan", "aeolian_gaussian_hill.toml")
# What a scene runs by default: the explicit schemes and ROS2 at f = 0.5 (on the flume's front);
# the other ROS2 settings with --integrators.
ALL = [label for label in INTEGRATORS if not label.startswith("ros2")] + ["ros2 f 0.5"]
SCENES = {
    # reference (label, nx, overrides), default grid, presets by nx, and the integrators run
    # at a resolution (`at`: where not all of them are)
    "flume": {"reference": ("reference", 8192, ["time.cfl=0.25"]), "nx": "1024,2048,4096",
              "presets": {1024: "fast", 2048: "balanced", 4096: "accurate"}, "at": {}},
    # The adaptive integrators run on the coarsest grid only: there they take 3 to 5 times the
    # wall time of SSP-RK3 (their error control holds the step below the stability limit), and
    # Bogacki-Shampine at 1e-5 (and 1e-8 m) had not finished 32 x 8 cells after 7 minutes,
    # where the others take 36 s.
    "barchan": {"reference": ("reference", 1024, []), "nx": "256,384,512,768",
                "presets": {512: "fast"},
                "at": {256: [i for i in ALL if i != "bogacki_shampine 1e-5"],
                       "all": ["ssp_rk3 cfl 0.8", "ssp_rk3 cfl 0.4"],
                       512: ["ssp_rk3 cfl 0.8"], 768: ["ssp_rk3 cfl 0.8"]}},
}


def run_barchan(nx, settings, out, dunes):
    """The barchan scene at nx x nx/4 cells (the scene's aspect: dx = dy)."""
    cmd = [dunes, "run", BARCHAN_SCENE, "-q", "--overwrite", "-o", out,
           "--set", f"grid.nx={nx}", "--set", f"slices.ny={nx // 4}"]
    for setting in settings:
        cmd += ["--set", setting]
    start = time.monotonic()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"barchan at nx={nx}: {done.stderr.strip()}")
    return time.monotonic() - start


def run(scene, label, nx, settings, out_dir, dunes, resume):
    """One grid point: its output and wall time, reused with --resume when already finished."""
    name = f"{label.replace(' ', '_')}_nx{nx}"
    path, record = (os.path.join(out_dir, f"{name}.{ext}") for ext in ("nc", "json"))
    if resume and os.path.exists(record):
        with open(record) as f:
            return json.load(f)
    if scene == "flume":
        path, wall = flume.run_case("c", nx, out_dir, dunes, settings=settings, name=name)
    else:
        wall = run_barchan(nx, settings, path, dunes)
    row = {"label": label, "nx": nx, "path": path, "wall_s": wall}
    with open(record, "w") as f:
        json.dump(row, f)
    return row


def phase_numbers(path):
    """T_dev/t_c, T_rev/t_c and the developed Z/L of the followed profile (2D: the profile;
    sliced: the central slice), from the phase attributes."""
    with netCDF4.Dataset(path) as ds:
        phases = flume.moving_phases(ds)
        p = lambda k, name: flume.phase_value(ds, k, name)
        times = [p(k, "development_time") / p(k, "t_c") for k in phases] + [math.nan] * 2
        return {"T_dev_over_tc": times[0], "T_rev_over_tc": times[1],
                "Z_over_L": p(phases[0], "Z_over_L")}


def central_rows(ds):
    """The rows within diagnostics.central_slice_diameters grain diameters of the centre line
    (the tracker's central slice); the one profile of a 2D run."""
    if "y" not in ds.variables:
        return np.array([0])
    y = ds["y"][:].astype(float)
    half = 0.5 * flume.parameter(ds, "diagnostics.central_slice_diameters") * \
        flume.parameter(ds, "grains.diameter")
    rows = np.flatnonzero(np.abs(y - 0.5 * (y[0] + y[-1])) <= half + 1e-12)
    return rows if rows.size else np.array([int(np.argmin(np.abs(y - 0.5 * (y[0] + y[-1]))))])


def final_profile(path):
    """The final sand thickness of the followed profile against lab x, and the run's counts."""
    with netCDF4.Dataset(path) as ds:
        x = ds["x"][:].astype(float) + float(ds["frame_offset"][-1])
        sand = (ds["h"][-1] - ds["h_floor"][:]).astype(float)
        if sand.ndim == 2:
            sand = sand[central_rows(ds)].mean(axis=0)
        periodic = flume.parameter(ds, "grid.boundary") == "periodic"
        counts = {n: int(ds[n][-1]) if n in ds.variables else -1
                  for n in ("steps", "flux_evaluations")}
    return x, sand, periodic, counts


def profile_error(run, ref):
    """L2 difference of the final profiles, crests superposed, over the reference's L2."""
    (x, e, periodic, _), (xr, er, _, _) = run, ref
    shift = x[np.argmax(e)] - xr[np.argmax(er)]
    if periodic:
        length = xr[-1] - xr[0] + (xr[1] - xr[0])
        moved = np.interp((x - shift - xr[0]) % length + xr[0], xr, er, period=length)
    else:
        moved = np.interp(x - shift, xr, er, left=0.0, right=0.0)
    return float(np.sqrt(np.mean((e - moved) ** 2) / np.mean(moved ** 2)))


def relative(a, b):
    return abs(a / b - 1.0) if all(map(math.isfinite, (a, b))) and b else math.nan


def pareto_figure(table, scene, presets, path):
    fig, ax = plt.subplots(figsize=(7, 5))
    for label in INTEGRATORS:
        pts = [t for t in table if t["integrator"] == label]
        if not pts:
            continue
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
        if t["integrator"] == "ssp_rk3 cfl 0.8" and t["nx"] in presets:
            ax.plot(t["wall_s"], t["profile_L2"], "ks", mfc="none", ms=11)
            ax.annotate(f'preset "{presets[t["nx"]]}"', (t["wall_s"], t["profile_L2"]),
                        xytext=(6, -12), textcoords="offset points", fontsize=8)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("final profile L2 error (relative)")
    title = {"flume": "flume case c", "barchan": "barchan, central slice"}[scene]
    ax.set_title(f"{title}, full cycle: error against cost")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", choices=sorted(SCENES), default="flume")
    ap.add_argument("--out")
    ap.add_argument("--nx")
    ap.add_argument("--reference-nx", type=int)
    ap.add_argument("--reference-file", help="an existing run of the scene to use as the "
                    "reference (at --reference-nx cells) instead of running it")
    ap.add_argument("--integrators", help="comma-separated labels of INTEGRATORS to run at "
                    "every resolution instead of the scene's choice")
    ap.add_argument("-j", type=int, default=1)
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES)
    args = ap.parse_args(argv)
    scene = SCENES[args.scene]
    out_dir = args.out or os.path.join(ROOT, "out", f"accuracy_trade_{args.scene}")
    os.makedirs(out_dir, exist_ok=True)
    resolutions = [int(n) for n in (args.nx or scene["nx"]).split(",")]
    ref_label, ref_nx, ref_settings = scene["reference"]
    ref_nx = args.reference_nx or ref_nx
    at = scene["at"]
    chosen = args.integrators.split(",") if args.integrators else None
    unknown = [c for c in chosen or [] if c not in INTEGRATORS]
    if unknown:
        ap.error(f"--integrators: unknown {unknown}; known: {list(INTEGRATORS)}")
    grid = [(label, nx, INTEGRATORS[label]) for nx in resolutions
            for label in chosen or at.get(nx, at.get("all", ALL))]
    jobs = grid if args.reference_file else [(ref_label, ref_nx, ref_settings)] + grid
    with futures.ThreadPoolExecutor(args.j) as pool:
        rows = list(pool.map(lambda g: run(args.scene, *g, out_dir, args.dunes, args.resume),
                             jobs))
    if args.reference_file:  # a run made elsewhere (validation/run_all): its cost is not known
        rows.insert(0, {"label": ref_label, "nx": ref_nx, "path": args.reference_file,
                        "wall_s": math.nan})
    for r in rows:  # read here, not in the workers: HDF5 reports harmless lookups on threads
        r.update(phase_numbers(r["path"]))
    ref, rows = rows[0], rows[1:]
    ref_profile = final_profile(ref["path"])
    table = []
    for r in rows:
        prof = final_profile(r["path"])
        table.append({
            "integrator": r["label"], "nx": r["nx"], "wall_s": round(r["wall_s"], 2),
            "steps": prof[3]["steps"], "flux_evaluations": prof[3]["flux_evaluations"],
            "profile_L2": profile_error(prof, ref_profile),
            "T_dev_over_tc": r["T_dev_over_tc"], "T_rev_over_tc": r["T_rev_over_tc"],
            "Z_over_L": r["Z_over_L"],
            "err_T_dev": relative(r["T_dev_over_tc"], ref["T_dev_over_tc"]),
            "err_T_rev": relative(r["T_rev_over_tc"], ref["T_rev_over_tc"]),
            "err_Z_over_L": relative(r["Z_over_L"], ref["Z_over_L"])})
    with open(os.path.join(out_dir, "trade.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, list(table[0]))
        w.writeheader()
        w.writerows(table)
    ref_counts = final_profile(ref["path"])[3]
    print(f"reference: nx {ref_nx}, {' '.join(ref_settings) or 'scene settings'}: T_dev/t_c "
          f"{ref['T_dev_over_tc']:.4f}, T_rev/t_c {ref['T_rev_over_tc']:.4f}, Z/L "
          f"{ref['Z_over_L']:.4f}, steps {ref_counts['steps']}, wall {ref['wall_s']:.1f} s")
    print("| integrator | nx | wall (s) | steps | flux evals | profile L2 | T_dev/t_c (err) "
          "| T_rev/t_c (err) | Z/L (err) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for t in table:
        print(f"| {t['integrator']} | {t['nx']} | {t['wall_s']:.1f} | {t['steps']} | "
              f"{t['flux_evaluations']} | {t['profile_L2']:.2e} | "
              f"{t['T_dev_over_tc']:.4f} ({t['err_T_dev']:.1e}) | "
              f"{t['T_rev_over_tc']:.4f} ({t['err_T_rev']:.1e}) | "
              f"{t['Z_over_L']:.4f} ({t['err_Z_over_L']:.1e}) |")
    figure = os.path.join(out_dir, "pareto.png")
    pareto_figure(table, args.scene, scene["presets"], figure)
    print(f"table: {os.path.join(out_dir, 'trade.csv')}\nfigure: {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
