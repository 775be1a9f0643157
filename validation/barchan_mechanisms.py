#!/usr/bin/python3
"""The reversal mechanisms of validation/mechanisms.py on a 3D bed: the aeolian barchan scene
(configs/barchan/aeolian_gaussian_hill.toml: hill -> barchan -> reversed flow) with each
mechanism, in the sliced and the full 3D fidelity. Writes validation/barchan_mechanisms.md with
the central slice's T_dev/t_c, T_rev/t_c, their ratio and developed Z/L, and the horns' own
development and reversal times and lengths.

The mechanisms' parameters are those of the flume study scaled to this scene where the flume's
value is a ratio: a deposition length twice and half L_sat (here L_sat = 2.2 L_drag), and
separation hysteresis with a persistence angle half the separation angle (the subaqueous bands
of physics.md §3.1 give 10 degrees against 20; the scene separates at 30). No source gives
either for wind, so both are sensitivities, as in the flume study. The flow's history (the
flume's spin-up) has no counterpart in a wind and is left out.

Usage: /usr/bin/python3 validation/barchan_mechanisms.py [--fidelities sliced,full]
           [--threads 2] [--out out/barchan_mechanisms] [--dunes PATH] [--skip-runs]
"""
import argparse
import math
import os
import subprocess
import sys
import time

import netCDF4

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import flume  # noqa: E402  (phase summaries, parameters, the default executable)

SCENE = os.path.join(os.path.dirname(HERE), "configs", "barchan", "aeolian_gaussian_hill.toml")
CONFIGURATIONS = {  # name -> (what it is, --set overrides)
    "plain": ("no mechanism", []),
    "deposition2": ("a deposition length twice L_sat (4.4 L_drag)",
                    ["transport.deposition_length_drag=4.4"]),
    "deposition_half": ("a deposition length half L_sat (1.1 L_drag)",
                        ["transport.deposition_length_drag=1.1"]),
    "hysteresis": ("separation at 30 degrees, persisting to 15", ["shear.persistence_angle_deg=15"]),
}
FIDELITY = {"sliced": [], "full": ['slices.shear="full"']}


def run(config, fidelity, out_dir, dunes, threads):
    out = os.path.join(out_dir, f"{fidelity}_{config}.nc")
    cmd = [dunes, "run", SCENE, "-q", "--overwrite", "--threads", str(threads), "-o", out]
    for s in FIDELITY[fidelity] + CONFIGURATIONS[config][1]:
        cmd += ["--set", s]
    start = time.monotonic()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{fidelity} {config}: {done.stderr.strip()}")
    return out, time.monotonic() - start


def numbers(path):
    """The phases' summaries of one run: central slice and horns, development and reversal."""
    with netCDF4.Dataset(path) as ds:
        dev, rev = (flume.moving_phases(ds) + [0, 0])[:2]
        v = lambda k, name: flume.phase_value(ds, k, name)
        over_tc = lambda k, name: v(k, name) / v(k, "t_c")
        row = {"T_dev": over_tc(dev, "development_time"), "T_rev": over_tc(rev, "development_time"),
               "horn_dev": over_tc(dev, "development_time_horns"),
               "horn_rev": over_tc(rev, "development_time_horns"),
               "Z_over_L": v(dev, "Z_over_L"), "horn_dev_m": v(dev, "horn_length"),
               "horn_rev_m": v(rev, "horn_length"),
               "steady": (v(dev, "steady"), v(rev, "steady")), "steps": int(ds["steps"][-1])}
    row["ratio"] = row["T_rev"] / row["T_dev"] if row["T_dev"] else math.nan
    return row


def fmt(x, digits=3):
    return "–" if not math.isfinite(x) else f"{x:.{digits}g}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fidelities", default="sliced,full")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default=os.path.join("out", "barchan_mechanisms"))
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES)
    ap.add_argument("--skip-runs", action="store_true")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for fidelity in a.fidelities.split(","):
        for config in CONFIGURATIONS:
            path = os.path.join(a.out, f"{fidelity}_{config}.nc")
            wall = math.nan
            if not a.skip_runs:
                path, wall = run(config, fidelity, a.out, a.dunes, a.threads)
            if os.path.exists(path):
                rows.append({"fidelity": fidelity, "config": config, "wall": wall,
                             **numbers(path)})
    lines = [
        "## 12. The reversal mechanisms on the aeolian barchan",
        "",
        "The mechanisms of section 9 on a 3D bed: configs/barchan/aeolian_gaussian_hill.toml "
        "(512 x 128 cells, hill -> barchan -> reversed flow) with each of them, sliced and full "
        "3D. T over t_c of its phase; the central slice's times from its Z/L and L_stoss/L "
        "plateau, the horns' from the horn length's (whose 2 % band makes them uncertain by "
        "about 0.2 t_c, docs/performance.md). No source gives the mechanisms' parameters for "
        "wind: both are sensitivities (validation/barchan_mechanisms.py says how they were "
        "scaled from the flume study's). Wall times are those of the runs as made, beside "
        "other jobs (`--skip-runs` leaves them out).",
        "",
        f"Reproduce: `/usr/bin/python3 validation/barchan_mechanisms.py --threads {a.threads}`",
        "",
        "| fidelity | mechanism | T_dev/t_c | T_rev/t_c | T_rev/T_dev | horns: T_dev/t_c | "
        "horns: T_rev/t_c | Z/L | horn length dev, rev (m) | steps | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['fidelity']} | {CONFIGURATIONS[r['config']][0]} | {fmt(r['T_dev'])} | "
            f"{fmt(r['T_rev'])} | {fmt(r['ratio'])} | {fmt(r['horn_dev'])} | "
            f"{fmt(r['horn_rev'])} | {fmt(r['Z_over_L'])} | {fmt(r['horn_dev_m'])}, "
            f"{fmt(r['horn_rev_m'])} | {r['steps']} | {fmt(r['wall'], 3)} |")
    lines.append("")
    with open(os.path.join(HERE, "barchan_mechanisms.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
