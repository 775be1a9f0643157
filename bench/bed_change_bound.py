#!/usr/bin/python3
"""The bed-change bound of a step against accuracy, on flume case c and on the barchan scene.

Each scene runs its full cycle with the bound `time.max_dh_repose_fraction` = f, the largest bed
change of a step as a fraction of one cell's rise at the dynamic angle, dx tan(theta_dyn) (the
most a slope at repose changes from one cell to the next; physics.md §10.4), and every run is
compared with the one at the smallest f:
the final profile (L2, crests superposed; the barchan's central slice), T_dev/t_c, T_rev/t_c and
the developed Z/L, beside the steps and the wall time. Prints the table and writes it as CSV.

Usage: /usr/bin/python3 bench/bed_change_bound.py [--scene flume|barchan|both]
       [--fractions 0.04,0.1,0.25,1] [--out DIR] [--resume] [--dunes PATH]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tomllib


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import accuracy_trade as trade  # noqa: E402  (the runs, their numbers and profile errors)

flume = trade.flume
GRID = {"flume": 4096, "barchan": 512}  # the scenes' own resolutions


def cell_rise_in_diameters(scene, dunes):
    """One cell's rise at the dynamic angle, min(dx, dy) tan(theta_dyn), in grain diameters (the
    unit of the bound's earlier key), for the scene's grid, grains and angle at GRID cells."""
    scene_file = flume.scene_path("c") if scene == "flume" else trade.BARCHAN_SCENE
    text = subprocess.run([dunes, "check", scene_file, "--toml", "--set",
                           f"grid.nx={GRID[scene]}"], capture_output=True, text=True,
                          check=True).stdout
    p = tomllib.loads(text)
    cell = p["grid"]["length"] / p["grid"]["nx"]
    if p.get("slices", {}).get("ny", 1) > 1:
        cell = min(cell, p["slices"]["width"] / p["slices"]["ny"])
    slope = math.tan(math.radians(p["avalanche"]["dynamic_angle_deg"]))
    return cell * slope / p["grains"]["diameter"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", choices=["flume", "barchan", "both"], default="both")
    ap.add_argument("--fractions", default="0.04,0.1,0.25,1")
    ap.add_argument("--out", default="out/bed_change_bound")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES)
    a = ap.parse_args(argv)
    fractions = sorted(float(f) for f in a.fractions.split(","))
    scenes = ["flume", "barchan"] if a.scene == "both" else [a.scene]
    rows = []
    for scene in scenes:
        out_dir = os.path.join(a.out, scene)
        os.makedirs(out_dir, exist_ok=True)
        rise = cell_rise_in_diameters(scene, a.dunes)
        runs = []
        for f in fractions:
            run = trade.run(scene, f"f{f:g}", GRID[scene], [f"time.max_dh_repose_fraction={f:g}"],
                            out_dir, a.dunes, a.resume)
            run.update(fraction=f, diameters=f * rise)
            runs.append(run)
        ref = runs[0]
        ref_numbers, ref_profile = trade.phase_numbers(ref["path"]), trade.final_profile(ref["path"])
        for run in runs:
            numbers, profile = trade.phase_numbers(run["path"]), trade.final_profile(run["path"])
            rows.append({
                "scene": scene, "fraction": run["fraction"],
                "max_dh_diameters": round(run["diameters"], 3),
                "wall_s": round(run["wall_s"], 1), "steps": profile[3]["steps"],
                "profile_L2": trade.profile_error(profile, ref_profile),
                **{f"err_{k}": trade.relative(numbers[k], ref_numbers[k]) for k in numbers},
                **numbers})
    keys = list(rows[0])
    with open(os.path.join(a.out, "bed_change_bound.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)
    print("| scene | f | max_dh (d) | wall (s) | steps | profile L2 | err T_dev/t_c | "
          "err T_rev/t_c | err Z/L |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['scene']} | {r['fraction']:g} | {r['max_dh_diameters']:g} | {r['wall_s']:g} | "
              f"{r['steps']} | {r['profile_L2']:.1e} | {r['err_T_dev_over_tc']:.1e} | "
              f"{r['err_T_rev_over_tc']:.1e} | {r['err_Z_over_L']:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
