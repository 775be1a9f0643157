#!/usr/bin/python3
"""The study of reversal mechanisms: the heap cases a-f through their whole cycle (heap ->
steady -> 5 s stopped -> reversed -> steady) under each mechanism configuration of
CONFIGURATIONS, all at one transport rate; writes validation/mechanisms.md (section 9 of the
report) and validation/figures/mechanisms_*.png.

Every configuration shares transport.mpm_coefficient = --mpm-coefficient, by default the rate
calibrated so that case c's heap develops in 76 s, read from configs/flume/calibrated/case_c.toml
(validation/calibrate_rate.py). Transport is then S = 8/C times slower than in the scenes, so the
steady criterion's plateau window is S of the model's t_c (diagnostics.steady_window_tc, as in the
calibrated scenes: one turnover of the calibrated transport). The steady phases are much longer
than the scenes' guards expect, so each run sets its steady phases' max_duration to
GUARD_FACTOR times the scene's, diagnostics.every to t_c/DIAGNOSTICS_PER_TC and output.every
to t_c/RECORDS_PER_TC (t_c of a nominal 0.5 m dune at the case's u*, flume.output_every's), so
that the stages of the reversal are resolved. The stages: the significant rises and falls of
Z/L (and of L_stoss/L) in the reversed phase, found by hysteresis (turning_points).

Needs a dunes executable that knows flow.spin_up_time and transport.deposition_length_drag
(physics.md §2.5, §4.5). Outputs: out/mechanisms_nx{nx}/{configuration}/case_X.nc and
out/mechanisms_nx{nx}/summary.csv. Two runs at a time by default; on a shared machine run it
under `nice -n 10`.

Usage: /usr/bin/python3 validation/mechanisms.py [--nx 2048] [--configs plain,history]
           [--cases abcdef] [--mpm-coefficient C] [--stage-tolerance 0.01] [-j 2]
           [--dunes PATH] [--skip-runs]
  --configs    the configurations to run (default: all); the report covers every
               configuration whose outputs exist
  --skip-runs  only rewrite mechanisms.md and the figures from the existing outputs
"""
import argparse
import concurrent.futures as futures
import datetime
import math
import os
import subprocess
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import netCDF4  # noqa: E402
import numpy as np  # noqa: E402

import flume  # noqa: E402
import report  # noqa: E402

SCENE_MPM_COEFFICIENT = 8.0  # transport.mpm_coefficient of configs/flume (physics.md §4.2)
CALIBRATED_SCENE = os.path.join(flume.ROOT, "configs", "flume", "calibrated", "case_c.toml")
GUARD_FACTOR = 40  # steady phases' max_duration: this times the scene's (12 t_c of the study)
DIAGNOSTICS_PER_TC = 70  # diagnostics.every = t_c / this (about T_dev / 300)
RECORDS_PER_TC = 100  # output.every = t_c / this
STAGE_TOLERANCE = 0.01  # a turning point: a move of this fraction of the last extremum's value
FINE_TOLERANCE_FACTOR = 5  # the stages are also counted at a tolerance this much finer
PROFILE_CASE = "c"
PROFILE_TIMES = (0.0, 0.25, 0.5, 1.0, 2.0, 4.0)  # t/t_c of the reversal's profiles (and its end)

# The flume's spin-up time at each u* from its geometry (physics.md §2.5).
SPIN_UP_TIME_S = {0.050: 13.3, 0.077: 7.0, 0.103: 4.7}


def spin_up(case):
    return f"flow.spin_up_time={SPIN_UP_TIME_S[round(u_star(case), 3)]}"


# name -> (what it is, its overrides: `--set` strings, or functions of the case giving one).
# A new mechanism is a new row; its runs go to out/mechanisms_nx{nx}/{name}/.
CONFIGURATIONS = {
    "plain": ("no mechanism", []),
    "history": ("the flow's history: spin-up from still water, free spin-down while stopped, "
                "reversal through zero, with the flume's spin-up time (physics.md §2.5)",
                [spin_up]),
    "deposition2": ("a deposition length twice L_sat: 8.8 L_drag (physics.md §4.5; a "
                    "sensitivity)", ["transport.deposition_length_drag=8.8"]),
    "deposition_half": ("a deposition length half L_sat: 2.2 L_drag",
                        ["transport.deposition_length_drag=2.2"]),
    "history+deposition2": ("history and deposition2 together",
                            [spin_up, "transport.deposition_length_drag=8.8"]),
    "hysteresis": ("hysteresis of separation: a bubble forms at the scene's 20 degrees and persists "
                   "down to 10 degrees, the attached end of the intermittent band over dune lees "
                   "(physics.md §3.1)", ["shear.persistence_angle_deg=10"]),
    "history+hysteresis": ("history and hysteresis together",
                           [spin_up, "shear.persistence_angle_deg=10"]),
}
MECHANISM_KEYS = ("flow.spin_up_time", "transport.deposition_length_drag",
                  "shear.persistence_angle_deg")

VALIDATION = os.path.join(flume.ROOT, "validation")
FIGURES = os.path.join(VALIDATION, "figures")
SECTION = os.path.join(VALIDATION, "mechanisms.md")


def u_star(case):
    return flume.study_cases()[case]["ustar_m_s"]


def nominal_tc(case):
    """t_c (s) of a nominal 0.5 m dune at the case's u*: sets the sampling intervals."""
    return flume.flume_tc(flume.NOMINAL_DUNE_LENGTH, u_star(case))


def out_root(nx):
    return os.path.join(flume.ROOT, "out", f"mechanisms_nx{nx}")


def run_path(nx, config, case):
    return os.path.join(out_root(nx), config, f"case_{case}.nc")


def slug(config):
    return config.replace("+", "_and_")


def calibrated_coefficient():
    """The transport rate calibrated on case c's 76 s, as the calibrated scene states it."""
    with open(CALIBRATED_SCENE, "rb") as f:
        return tomllib.load(f)["transport"]["mpm_coefficient"]


def case_settings(config, case, mpm_coefficient):
    """The `--set` overrides of one run: the shared rate, window, guards and intervals, then the
    configuration's own."""
    slow_down = SCENE_MPM_COEFFICIENT / mpm_coefficient
    settings = [f"transport.mpm_coefficient={mpm_coefficient:.6g}",
                f"diagnostics.steady_window_tc={slow_down:.6g}",
                f"diagnostics.every={nominal_tc(case) / DIAGNOSTICS_PER_TC:.6g}"]
    for k, phase in enumerate(flume.scene(case)["flow"]["phase"], start=1):
        if phase.get("steady"):
            settings.append(f"flow.phase[{k}].max_duration="
                            f"{GUARD_FACTOR * phase['max_duration']:.6g}")
    settings += [s(case) if callable(s) else s for s in CONFIGURATIONS[config][1]]
    return settings


def check_executable(dunes):
    """Stops with a message if the executable does not know the mechanisms' keys."""
    done = subprocess.run([dunes, "config", "--markdown"], capture_output=True, text=True)
    missing = [k for k in MECHANISM_KEYS if f"`{k.split('.')[1]}`" not in done.stdout]
    if done.returncode != 0 or missing:
        raise SystemExit(f"mechanisms: {dunes} does not know {', '.join(missing) or 'config'}; "
                         "pass --dunes with a build that has them")


def run_configurations(configs, cases, nx, mpm_coefficient, jobs, dunes):
    """Runs every (configuration, case); (configuration, case) -> wall time (s) of those that
    finished. A failed run is reported and left out."""
    todo = [(config, case) for config in configs for case in cases]
    for config in configs:
        os.makedirs(os.path.join(out_root(nx), config), exist_ok=True)

    def one(job):
        config, case = job
        return flume.run_case(case, nx, os.path.join(out_root(nx), config), dunes,
                              case_settings(config, case, mpm_coefficient),
                              every=nominal_tc(case) / RECORDS_PER_TC)

    walls = {}
    with futures.ThreadPoolExecutor(jobs) as pool:
        running = {pool.submit(one, job): job for job in todo}
        for done in futures.as_completed(running):
            config, case = running[done]
            try:
                walls[(config, case)] = done.result()[1]
                print(f"mechanisms: {config} case {case} done "
                      f"({walls[(config, case)]:.0f} s)", flush=True)
            except RuntimeError as error:
                print(f"mechanisms: {config} case {case} FAILED: {error}", flush=True)
    return walls


def turning_points(y, tolerance=STAGE_TOLERANCE):
    """Indices of the significant extrema of the series y, by hysteresis: after a minimum, a
    maximum is confirmed once y has fallen from it by more than `tolerance` times its value
    (and the other way round), so that moves smaller than that, noise, make no stage. The first
    move away from y[0] sets the first stage's sense. Returns [(index, +1 max / -1 min)]."""
    points = []
    trend, hi, lo = 0, 0, 0  # sense of the stage under way; running max and min since the last
    for i in range(1, len(y)):
        if y[i] > y[hi]:
            hi = i
        if y[i] < y[lo]:
            lo = i
        if trend <= 0 and y[i] > y[lo] + tolerance * abs(y[lo]):
            if trend < 0:
                points.append((lo, -1))
            trend, hi = 1, i
        elif trend >= 0 and y[i] < y[hi] - tolerance * abs(y[hi]):
            if trend > 0:
                points.append((hi, 1))
            trend, lo = -1, i
    if trend == 0:
        return [], 0
    return points, (points[0][1] if points else trend)


def stages(t_over_tc, y, tolerance=STAGE_TOLERANCE):
    """The stages of a series: senses ('rise'/'fall') in order, and the turning points
    between them as (t/t_c, value, 'max'/'min')."""
    points, first = turning_points(y, tolerance)
    if first == 0:
        return {"senses": [], "points": []}
    senses = ["rise" if (first if i % 2 == 0 else -first) > 0 else "fall"
              for i in range(len(points) + 1)]
    return {"senses": senses,
            "points": [(float(t_over_tc[i]), float(y[i]), "max" if s > 0 else "min")
                       for i, s in points]}


def second_rise(stage):
    return stage["senses"].count("rise") >= 2


def stage_text(stage):
    return ", ".join(stage["senses"]) or "flat"


def points_text(stage, digits=3):
    return "; ".join(f"{kind} {value:.{digits}g} @ {t:.2g}"
                     for t, value, kind in stage["points"]) or "–"


def phase_duration_and_guard(ds, k):
    """Phase k's duration (s) and whether it ended on its guard rather than on the plateau."""
    duration = flume.phase_value(ds, k, "end") - flume.phase_value(ds, k, "start")
    return duration, flume.phase_value(ds, k, "steady") != 1


def summarise_run(config, case, nx, tolerance):
    path = run_path(nx, config, case)
    row = flume.summarise(case, path, nx)
    row["config"] = config
    with netCDF4.Dataset(path) as ds:
        dev, rev = flume.moving_phases(ds)[:2]
        row["mechanisms"] = "; ".join(f"{k}={flume.parameter(ds, k):g}"
                                      for k in MECHANISM_KEYS)
        for name, k in (("dev", dev), ("rev", rev)):
            row[f"{name}_duration_s"], row[f"{name}_on_guard"] = phase_duration_and_guard(ds, k)
    series = report.phase_series(path, rev)
    for key in ("Z_over_L", "Lstoss_over_L"):
        row[f"stages_{key}"] = stages(series["t_over_tc"], series[key], tolerance)
    row["second_rise"] = second_rise(row["stages_Z_over_L"])
    fine = stages(series["t_over_tc"], series["Z_over_L"], tolerance / FINE_TOLERANCE_FACTOR)
    row["Z_stages_fine"], row["second_rise_fine"] = len(fine["senses"]), second_rise(fine)
    row["rev_peak_Z_over_L"] = float(np.max(series["Z_over_L"]))
    return row


def load_rows(nx, tolerance):
    """(configuration, case) -> row for every output that exists at nx."""
    return {(config, case): summarise_run(config, case, nx, tolerance)
            for config in CONFIGURATIONS for case in flume.HEAP_CASES
            if os.path.exists(run_path(nx, config, case))}


def write_summary(rows, walls, nx):
    """out/mechanisms_nx{nx}/summary.csv, one row a run; wall times kept from the last one."""
    path = os.path.join(out_root(nx), "summary.csv")
    old = {}
    if os.path.exists(path):
        old = {k: r.get("wall_s", math.nan)
               for k, r in flume.read_table(path, key=("config", "case")).items()}
    table = {}
    for key, row in rows.items():
        flat = {k: v for k, v in row.items() if not k.startswith("stages_")}
        for name in ("Z_over_L", "Lstoss_over_L"):
            flat[f"rev_stages_{name}"] = stage_text(row[f"stages_{name}"])
            flat[f"rev_turning_points_{name}"] = points_text(row[f"stages_{name}"], 4)
        flat["wall_s"] = walls.get(key, old.get(key, math.nan))
        row["wall_s"] = flat["wall_s"]
        table[f"{key[0]}/{key[1]}"] = flat
    flume.write_table(table, path)


# Figures.

def case_style(case, u):
    return dict(color=report.COLOURS.get(round(u, 3)), ls="-" if case in "abc" else "--")


def figure_configuration(config, rows, nx):
    """Z/L and L_stoss/L of a-f against t/t_c (log axis), development and reversal, with T
    (vertical lines) and the reversal's turning points (dots)."""
    keys = [("Z_over_L", "Z/L"), ("Lstoss_over_L", "L_stoss/L")]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for case in flume.HEAP_CASES:
        if (config, case) not in rows:
            continue
        path = run_path(nx, config, case)
        with netCDF4.Dataset(path) as ds:
            phases = flume.moving_phases(ds)[:2]
        for r, k in enumerate(phases):
            s = report.phase_series(path, k)
            style = case_style(case, s["u_star"])
            for c, (key, ylabel) in enumerate(keys):
                ax = axes[r, c]
                ax.plot(s["t_over_tc"][1:], s[key][1:], lw=1.1,
                        label=f"{case} (u* = {s['u_star']:.3f} m/s)", **style)
                ax.axvline(s["T"] / s["t_c"], lw=0.5, **style)
                if r == 1:
                    points = rows[(config, case)][f"stages_{key}"]["points"]
                    ax.plot([p[0] for p in points], [p[1] for p in points], "o", ms=4,
                            color=style["color"])
                ax.set_ylabel(f"{ylabel} ({'development' if r == 0 else 'reversal'})")
    for ax in axes.flat:
        ax.set_xscale("log")
        ax.set_xlim(left=1e-2)
    for ax in axes[1]:
        ax.set_xlabel("t / t_c (from the phase's start)")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{config} at nx = {nx} (solid 2 kg, dashed 1 kg; vertical lines T_dev, "
                 "T_rev; dots: the reversal's turning points)", fontsize=10)
    fig.tight_layout()
    name = f"mechanisms_{slug(config)}.png"
    fig.savefig(os.path.join(FIGURES, name), dpi=110)
    plt.close(fig)
    return name


def figure_compare(configs, rows, nx):
    """The reversal's Z/L and L_stoss/L of every configuration, one column a case."""
    cases = [c for c in flume.HEAP_CASES if any((k, c) in rows for k in configs)]
    fig, axes = plt.subplots(2, len(cases), figsize=(2.6 * len(cases), 5.6), squeeze=False)
    colours = dict(zip(configs, plt.cm.tab10.colors))
    for col, case in enumerate(cases):
        for config in configs:
            if (config, case) not in rows:
                continue
            path = run_path(nx, config, case)
            with netCDF4.Dataset(path) as ds:
                rev = flume.moving_phases(ds)[1]
            s = report.phase_series(path, rev)
            for r, key in enumerate(("Z_over_L", "Lstoss_over_L")):
                axes[r, col].plot(s["t_over_tc"][1:], s[key][1:], lw=1, color=colours[config],
                                  label=config)
        axes[0, col].set_title(f"case {case} (u* = {u_star(case):.3f} m/s)", fontsize=9)
        axes[1, col].set_xlabel("t / t_c (reversal)")
    for ax in axes.flat:
        ax.set_xscale("log")
        ax.set_xlim(left=1e-2)
        ax.tick_params(labelsize=7)
    axes[0, 0].set_ylabel("Z/L")
    axes[1, 0].set_ylabel("L_stoss/L")
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(f"Reversal of each case under each configuration, nx = {nx}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(FIGURES, "mechanisms_compare.png"), dpi=110)
    plt.close(fig)
    return "mechanisms_compare.png"


def reversal_profiles(path):
    """Case profiles through the reversal in the lab frame: [(t/t_c, x (m), h (m))] at
    PROFILE_TIMES (the nearest record) and at the reversal's end."""
    with netCDF4.Dataset(path) as ds:
        rev = flume.moving_phases(ds)[1]
        idx = flume.phase_records(ds, rev)
        t = (np.asarray(ds["time"][idx]) - flume.phase_value(ds, rev, "start")) / \
            flume.phase_value(ds, rev, "t_c")
        chosen = [idx[np.argmin(abs(t - wanted))] for wanted in PROFILE_TIMES if wanted <= t[-1]]
        chosen.append(idx[-1])
        x = np.asarray(ds["x"][:])
        t_all = np.asarray(ds["time"][:]) - flume.phase_value(ds, rev, "start")
        t_c = flume.phase_value(ds, rev, "t_c")
        return [(t_all[i] / t_c, x + float(ds["frame_offset"][i]), np.asarray(ds["h"][i]))
                for i in dict.fromkeys(chosen)]


def figure_profiles(configs, nx, case=PROFILE_CASE):
    present = [c for c in configs if os.path.exists(run_path(nx, c, case))]
    if not present:
        return None
    fig, axes = plt.subplots(len(present), 1, figsize=(9, 2.3 * len(present)), sharex=True,
                             squeeze=False)
    lo, hi = math.inf, -math.inf
    for ax, config in zip(axes[:, 0], present):
        profiles = reversal_profiles(run_path(nx, config, case))
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(profiles)))
        for (t, x, h), colour in zip(profiles, colours):
            ax.plot(x, 1000 * h, color=colour, lw=1, label=f"t/t_c = {t:.2f}")
            sand = x[h > 1e-3]
            if sand.size:
                lo, hi = min(lo, sand.min()), max(hi, sand.max())
        ax.set_ylabel("h (mm)")
        ax.set_title(config, fontsize=9)
        ax.legend(fontsize=6, ncol=4, loc="upper left")
    axes[-1, 0].set_xlim(lo - 0.05, hi + 0.05)
    axes[-1, 0].set_xlabel("x (m, lab frame; the reversed flow runs towards -x)")
    fig.suptitle(f"Case {case} through the reversal, nx = {nx}", fontsize=10)
    fig.tight_layout()
    name = f"mechanisms_profiles_{case}.png"
    fig.savefig(os.path.join(FIGURES, name), dpi=110)
    plt.close(fig)
    return name


def flow_history(path):
    """The signed u* series and the times that tell the flow's history: u* at the end of the
    stop over the drive's, the reversed flow's zero crossing and the time it reaches 90 % of
    its drive (both after the reversal began, s)."""
    with netCDF4.Dataset(path) as ds:
        t = np.asarray(ds["time"][:])
        u = np.asarray(ds["u_star"][:]) * np.asarray(ds["flow_direction"][:])
        stop = flume.phase_value(ds, 2, "start")
        rev = flume.phase_value(ds, 3, "start")
        drive = flume.phase_value(ds, 3, "u_star")
        T = flume.parameter(ds, "flow.spin_up_time")
        t_c = flume.phase_end_value(ds, 3, "t_c")
        # the undisturbed flow's threshold u* of the bedload law (its Shields threshold)
        u_threshold = math.sqrt(flume.parameter(ds, "transport.threshold_shields") *
                                (flume.parameter(ds, "grains.density") /
                                 flume.parameter(ds, "flow.density") - 1) *
                                flume.GRAVITY * flume.parameter(ds, "grains.diameter"))
    after = t >= rev
    crossing = np.flatnonzero(after & (u < 0))
    i = crossing[0]
    zero = t[i - 1] + (t[i] - t[i - 1]) * u[i - 1] / (u[i - 1] - u[i]) - rev
    ninety = t[np.flatnonzero(after & (u <= -0.9 * drive))[0]] - rev
    end_of_stop = np.interp(rev, t, u)
    fine = np.linspace(rev, rev + 5 * T, 20001)
    below = fine[abs(np.interp(fine, t, u)) < u_threshold]
    below_s = below[-1] - below[0] if below.size else 0.0
    # closed form of physics.md §2.5: free spin-down over the stop, then through zero
    l_over_u = T  # l / u* = T with the drive's u*
    u_stop = drive / (1 + (rev - stop) / T)
    zero_closed = l_over_u * math.atan(u_stop / drive)
    return {"t": t, "u": u, "stop": stop, "rev": rev, "drive": drive, "T": T, "t_c": t_c,
            "end_of_stop": end_of_stop / drive, "zero_s": zero, "zero_closed_s": zero_closed,
            "ninety_s": ninety, "u_threshold": u_threshold, "below_threshold_s": below_s}


def history_config(configs, nx):
    """The first configuration with a flow history whose runs exist (its flow is that of every
    configuration with the same spin-up: the bed does not feed back on it)."""
    for config in configs:
        settings = CONFIGURATIONS[config][1]
        if spin_up in settings and any(os.path.exists(run_path(nx, config, c))
                                       for c in flume.HEAP_CASES):
            return config
    return None


def figure_u_star(config, nx):
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    histories = {}
    for case in flume.HEAP_CASES:
        if not os.path.exists(run_path(nx, config, case)):
            continue
        h = histories[case] = flow_history(run_path(nx, config, case))
        style = case_style(case, h["drive"])
        start = h["t"] <= 5 * h["T"]
        axes[0].plot(h["t"][start], h["u"][start], label=f"{case} (T = {h['T']:g} s)", **style)
        near = (h["t"] >= h["stop"] - 5) & (h["t"] <= h["rev"] + 5 * h["T"])
        axes[1].plot(h["t"][near] - h["stop"], h["u"][near], **style)
    for ax in axes:
        ax.axhline(0, color="k", lw=0.5)
        for sign in (1, -1):
            ax.axhline(sign * h["u_threshold"], color="grey", lw=0.5, ls="--")
        ax.set_ylabel("u* along +x (m/s)")
    axes[0].set_xlabel("t (s, from the start of the run)")
    axes[0].set_title("spin-up from still water", fontsize=9)
    axes[1].axvline(0, color="k", lw=0.5, ls=":")
    axes[1].axvline(5, color="k", lw=0.5, ls=":")
    axes[1].set_xlabel("t (s) from the stop (dotted: the drive stops, then reverses)")
    axes[1].set_title("free spin-down while stopped, reversal through zero", fontsize=9)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"The flow's u* in the {config} runs, nx = {nx} (grey dashed: the "
                 "threshold u* of the bedload law on a flat bed)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(FIGURES, "mechanisms_u_star.png"), dpi=110)
    plt.close(fig)
    return "mechanisms_u_star.png", histories


# The section.

def command(nx, *options):
    return " ".join(["/usr/bin/python3 validation/mechanisms.py", f"--nx {nx}"] + list(options))


def cases_list(cases):
    return ", ".join(cases) if cases else "none"


def summary_table(configs, rows):
    fmt = report.fmt
    out = []
    for config in configs:
        cases = [c for c in flume.HEAP_CASES if (config, c) in rows]
        r = [rows[(config, c)] for c in cases]
        cv = flume.coefficient_of_variation
        guard = [f"{c} {'dev' if rows[(config, c)]['dev_on_guard'] else ''}"
                 f"{'rev' if rows[(config, c)]['rev_on_guard'] else ''}".strip()
                 for c in cases if rows[(config, c)]["dev_on_guard"] or
                 rows[(config, c)]["rev_on_guard"]]
        out.append([config, "".join(cases),
                    " / ".join(fmt(x["T_dev_over_tc"]) for x in r),
                    cv([x["T_dev_over_tc"] for x in r]) if len(r) > 1 else math.nan,
                    " / ".join(fmt(x["T_rev_over_tc"]) for x in r),
                    cv([x["T_rev_over_tc"] for x in r]) if len(r) > 1 else math.nan,
                    " / ".join(fmt(x["T_rev_over_T_dev"]) for x in r),
                    " / ".join(str(len(x["stages_Z_over_L"]["senses"])) for x in r),
                    cases_list([c for c, x in zip(cases, r) if x["second_rise"]]),
                    cases_list(guard)])
    return report.table(["configuration", "cases", "T_dev/t_c", "CV T_dev/t_c", "T_rev/t_c",
                         "CV T_rev/t_c", "T_rev/T_dev", "Z/L stages (count)",
                         "second rise of Z/L in", "phases on their guard"], out)


def case_table(configs, rows):
    out = []
    for config in configs:
        for case in flume.HEAP_CASES:
            if (config, case) not in rows:
                continue
            r = rows[(config, case)]
            z, ls = r["stages_Z_over_L"], r["stages_Lstoss_over_L"]
            out.append([config, case, r["T_dev_over_tc"], r["T_rev_over_tc"],
                        r["T_rev_over_T_dev"], r["Z_over_L"], r["Lstoss_over_L"],
                        f"{r['static_dev_never_eroded']:.2f} / {r['static_dev_overlap']:.2f}",
                        f"{r['static_rev_never_eroded']:.2f} / {r['static_rev_overlap']:.2f}",
                        f"{len(z['senses'])}: {stage_text(z)}", points_text(z),
                        "yes" if r["second_rise"] else "no",
                        f"{len(ls['senses'])}: {stage_text(ls)}", points_text(ls)])
    return report.table(["configuration", "case", "T_dev/t_c", "T_rev/t_c", "T_rev/T_dev",
                         "Z/L dev.", "L_stoss/L dev.", "static dev. (never eroded / overlap)",
                         "static rev.", "Z/L stages (reversal)",
                         "Z/L turning points (value @ t/t_c)", "second rise",
                         "L_stoss/L stages", "L_stoss/L turning points"], out)


AGAINST_PLAIN = [("T_dev_over_tc", "T_dev/t_c"), ("T_rev_over_tc", "T_rev/t_c"),
                 ("T_rev_over_T_dev", "T_rev/T_dev"), ("L_eq_mm", "L_eq"),
                 ("Z_over_L", "Z/L dev."), ("Lstoss_over_L", "L_stoss/L dev."),
                 ("rev_peak_Z_over_L", "peak Z/L of the reversal")]


def against_plain_table(configs, rows):
    """Per configuration, the smallest and largest relative change over a-f against plain."""
    out = []
    for config in [c for c in configs if c != "plain"]:
        cases = [c for c in flume.HEAP_CASES if (config, c) in rows and ("plain", c) in rows]
        if not cases:
            continue
        line = [config]
        for key, _ in AGAINST_PLAIN:
            changes = [report.pct(rows[(config, c)][key], rows[("plain", c)][key])
                       for c in cases]
            low, high = min(changes), max(changes)
            line.append(f"{low:+.1f} to {high:+.1f} "
                        f"({cases[int(np.argmax(np.abs(changes)))]})")
        out.append(line)
    if not out:
        return ""
    return ("Each configuration against `plain`, case by case: the smallest and largest "
            "relative change (%) over the cases, and the case of the largest in size.\n\n" +
            report.table(["configuration"] + [name for _, name in AGAINST_PLAIN], out))


# Mechanisms the literature suggests that are not options of the model, and why (issue text of
# the reversal study; physics.md §3.1, §4.5 for those that are).
NOT_BUILT = (
    "Not built, for want of an independent parameter for these beads: a threshold that rises "
    "with the time a bed has rested under a subcritical flow (consolidation and armouring: "
    "Allen & Kudrolli 2018, arXiv:1805.00838; Charru, Mouilleron & Eiff 2004, J. Fluid Mech. "
    "519, 55), which could keep the long-resting parts of the old dune (its interior and toe, "
    "static in the flume's reversals) from eroding, and a nonlinear cap on the "
    "crest's speed-up, for which no law with a measured coefficient was found. Grain-scale "
    "simulations of beds conditioned by a subcritical flow (arXiv:2604.14936, 2026) find them "
    "stronger along that flow and weaker against it, for a time set by the Shields number: that "
    "would make a reversed flow erode the old dune sooner, not delay its new slip face.")


def findings(configs, rows):
    """What the table says about the flume's four stages, sentence by sentence from the rows."""
    runs = [(c, k) for c in configs for k in flume.HEAP_CASES if (c, k) in rows]
    second = [f"{c} {k}" for c, k in runs if rows[(c, k)]["second_rise"]]
    lines = [f"- **Stage (iii), a second rise of Z/L:** in "
             + (", ".join(second) if second else f"none of the {len(runs)} runs") + "."]
    for config in configs:
        cases = [k for k in flume.HEAP_CASES if (config, k) in rows]
        # the largest Z/L of the first rise: the first turning point where the reversal rises
        peaks = [p for k in cases for p in rows[(config, k)]["stages_Z_over_L"]["points"][:1]
                 if p[2] == "max"]
        ratio = [x for x in (rows[(config, k)]["T_rev_over_T_dev"] for k in cases)
                 if math.isfinite(x)]
        senses = sorted({stage_text(rows[(config, k)]["stages_Z_over_L"]) for k in cases})
        text = f"- **{config}:** Z/L in reversal {' or '.join(senses)}"
        if ratio:
            text += f"; T_rev/T_dev {min(ratio):.2f} to {max(ratio):.2f}"
        if len(ratio) < len(cases):
            text += f" ({len(cases) - len(ratio)} of {len(cases)} without a reversal time)"
        if peaks:
            text += (f"; where it rises first, its peak {min(p[1] for p in peaks):.3f} to "
                     f"{max(p[1] for p in peaks):.3f} at t/t_c {min(p[0] for p in peaks):.2g} "
                     f"to {max(p[0] for p in peaks):.2g} ({len(peaks)} of {len(cases)} cases)")
        lines.append(text + ".")
    return "### What the study shows\n\n" + "\n".join(lines) + "\n\n" + NOT_BUILT + "\n"


def fine_line(configs, rows, tolerance):
    fine = tolerance / FINE_TOLERANCE_FACTOR
    counts = sorted({r["Z_stages_fine"] for r in rows.values()})
    rises = [f"{config} {case}" for (config, case), r in rows.items() if r["second_rise_fine"]]
    stages = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]} to {counts[-1]}"
    return (f"At a tolerance {FINE_TOLERANCE_FACTOR} times finer ({100 * fine:g} %) the reversal "
            f"of Z/L has {stages} stages; a second rise in "
            + (f"{len(rises)} runs ({', '.join(rises)}), made of moves of Z/L between "
               f"{100 * fine:g} % and {100 * tolerance:g} % of its value, which the "
               f"{100 * tolerance:g} % tolerance takes for noise"
               if rises else "no run") + ".\n")


def guard_lines(configs, rows):
    lines = []
    for config in configs:
        for case in flume.HEAP_CASES:
            r = rows.get((config, case))
            for name, k in (("dev", 1), ("rev", 3)):
                if r and r[f"{name}_on_guard"]:
                    lines.append(f"{config} case {case}, phase {k}: ended on its guard after "
                                 f"{r[f'{name}_duration_s']:.0f} s")
    return lines


def history_table(histories):
    rows = [[c, h["drive"], h["T"], h["end_of_stop"], h["end_of_stop"] * h["drive"] /
             h["u_threshold"], h["zero_s"], h["zero_closed_s"], h["below_threshold_s"],
             h["ninety_s"], h["ninety_s"] / h["t_c"]] for c, h in histories.items()]
    return report.table(["case", "u* (m/s)", "spin-up T (s)", "u* at the end of the stop / u*",
                         "the same / threshold u*", "zero crossing after the reversal (s)",
                         "closed form (s)", "below the threshold (s)",
                         "90 % of the drive after the reversal (s)", "the same / t_c"], rows)


def write_section(configs, rows, nx, mpm_coefficient, tolerance, figures, histories):
    any_row = next(iter(rows.values()))
    with netCDF4.Dataset(run_path(nx, any_row["config"], any_row["case"])) as ds:
        model = ds.getncattr("source")
        mpm_used = flume.parameter(ds, "transport.mpm_coefficient")
        window_used = flume.parameter(ds, "diagnostics.steady_window_tc")
    git = lambda *a: subprocess.run(["git", *a], cwd=flume.ROOT, capture_output=True, text=True)
    # dirty: files changed other than what this writes (it names the commit, so always differs)
    changed = git("diff", "--quiet", "HEAD", "--", ".", ":(exclude)validation/mechanisms.md",
                  ":(exclude)validation/figures").returncode != 0
    scripts = git("describe", "--always", "--abbrev=12").stdout.strip() + \
        ("-dirty" if changed else "")
    wall = sum(r["wall_s"] for r in rows.values() if math.isfinite(r["wall_s"]))
    mass = max(r["mass_error"] for r in rows.values())
    text = [
        "## 9. Reversal mechanisms\n",
        f"Written by `validation/mechanisms.py` on {datetime.date.today().isoformat()} from "
        f"out/mechanisms_nx{nx}/; regenerate it, do not edit it. Model: {model}. Validation "
        f"scripts: {scripts}. nx = {nx} (dx = {6000 / nx:.2f} mm).\n",
        "Each heap case a-f runs its whole cycle (heap -> steady -> 5 s stopped -> reversed -> "
        "steady) under each configuration below. All share the calibrated transport rate "
        f"`transport.mpm_coefficient` = {mpm_used:g} (against the scenes' 8, so every phase "
        f"is S = {SCENE_MPM_COEFFICIENT / mpm_used:.1f} times slower in seconds); the "
        "steady criterion's plateau window is "
        f"`diagnostics.steady_window_tc` = {window_used:.4g} of the model's t_c (S: one turnover "
        "of the calibrated transport, as in configs/flume/calibrated/); the steady phases' guard "
        f"(`max_duration`) is {GUARD_FACTOR} times the scene's (216 s for c, so 8640 s); "
        f"`diagnostics.every` = t_c/{DIAGNOSTICS_PER_TC} and `output.every` = "
        f"t_c/{RECORDS_PER_TC}, t_c of a 0.5 m dune at the case's u* ({nominal_tc('c'):.1f} s "
        f"for c: {nominal_tc('c') / DIAGNOSTICS_PER_TC:.2f} s and "
        f"{nominal_tc('c') / RECORDS_PER_TC:.2f} s). Nothing else is changed from the scenes; "
        "no parameter was tuned to these runs.\n",
        report.table(["configuration", "what it is", "overrides"],
                     [[name, what, ", ".join(f"`{s(PROFILE_CASE)}` (c; by u*)" if callable(s)
                                             else f"`{s}`" for s in settings) or "–"]
                      for name, (what, settings) in CONFIGURATIONS.items()]),
        "Spin-up times by u*: " + ", ".join(f"{u:.3f} m/s: {T} s"
                                            for u, T in SPIN_UP_TIME_S.items()) + ".\n",
        "**Stages of the reversal.** From the reversed phase's Z/L records (every t_c/"
        f"{RECORDS_PER_TC}, starting with the developed dune), the significant rises and "
        "falls: an extremum counts once the series has moved away from it by more than "
        f"{100 * tolerance:g} % of its value (hysteresis; smaller moves are noise and make no "
        "stage). The stages are the monotone stretches between the turning points; the last "
        "ends on the plateau that ends the phase. A **second rise** is a second rising stage "
        "(rise, fall, rise: the flume's stage iii). The same for L_stoss/L. Turning points are "
        "given as value @ t/t_c (t from the reversed flow's start, over its phase's t_c).\n",
        "### Per configuration\n",
        "T/t_c and T_rev/T_dev listed for the cases in order; CV = sample std / mean over "
        "them.\n",
        summary_table(configs, rows),
        fine_line(configs, rows, tolerance),
        findings(configs, rows),
        against_plain_table(configs, rows),
        "### Per run\n",
        "Z/L and L_stoss/L of the developed dune (end of phase 1); static fractions (never "
        "eroded / overlap, REPORT.md §5) at the development time of each phase.\n",
        case_table(configs, rows),
    ]
    guards = guard_lines(configs, rows)
    text.append("Phases that ended on their guard, not on the plateau: " +
                ("; ".join(guards) if guards else "none") +
                f". Largest mass error of any run: {mass:.1e}. Wall time of the runs "
                f"(summed, on a shared machine): {wall:.0f} s.\n")
    if histories:
        text.append("### The flow's history\n")
        text.append("The flow of the history runs: u* at the end of the 5 s stop (free "
                    "spin-down), the time after the reversed drive began at which the flow "
                    "crosses zero (from the records, and the closed form T arctan(u_stop/u*) "
                    "of physics.md §2.5), how long |u*| stays below the bedload law's threshold "
                    "u* on a flat bed, √(θ_t (s − 1) g d) = "
                    f"{next(iter(histories.values()))['u_threshold']:.4f} m/s (no transport "
                    "on a flat bed; the crest's stress is higher), and when the flow reaches "
                    "90 % of its drive.\n")
        text.append(history_table(histories))
    text.append("### Figures\n")
    text.append("Every figure is redrawn by `" + command(nx, "--skip-runs") + "` from the "
                "outputs; the runs behind each are made by the command given with it (add "
                "`--dunes PATH` for an executable other than build/release/dunes, and run it "
                "under `nice -n 10` on a shared machine).\n")
    for kind, name, config in figures:
        if kind == "config":
            text.append(f"Z/L and L_stoss/L of a-f, `{config}`: `"
                        f"{command(nx, '--configs ' + config)}`\n\n![{config}](figures/{name})\n")
        elif kind == "compare":
            text.append("The reversal of each case under every configuration: `"
                        f"{command(nx, '--configs ' + ','.join(configs))}`\n\n"
                        f"![compare](figures/{name})\n")
        elif kind == "profiles":
            text.append(f"Case {PROFILE_CASE} through the reversal, profiles superposed in the "
                        f"lab frame at t/t_c = {', '.join(f'{t:g}' for t in PROFILE_TIMES)} "
                        "(the nearest record) and at the reversal's end: `"
                        f"{command(nx, '--configs ' + ','.join(configs), '--cases c')}`\n\n"
                        f"![profiles](figures/{name})\n")
        elif kind == "u_star":
            text.append(f"u* of the `{config}` runs: `{command(nx, '--configs ' + config)}`"
                        f"\n\n![u_star](figures/{name})\n")
    with open(SECTION, "w") as f:
        f.write("\n".join(text))
    print(f"mechanisms: wrote {SECTION}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=2048)
    ap.add_argument("--configs", default=",".join(CONFIGURATIONS))
    ap.add_argument("--cases", default=flume.HEAP_CASES)
    ap.add_argument("--mpm-coefficient", type=float, default=None)
    ap.add_argument("--stage-tolerance", type=float, default=STAGE_TOLERANCE)
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES)
    ap.add_argument("--skip-runs", action="store_true")
    args = ap.parse_args(argv)
    if args.mpm_coefficient is None:
        args.mpm_coefficient = calibrated_coefficient()
    configs = args.configs.split(",")
    unknown = [c for c in configs if c not in CONFIGURATIONS]
    if unknown:
        raise SystemExit(f"mechanisms: unknown configuration {', '.join(unknown)}; known: "
                         f"{', '.join(CONFIGURATIONS)}")
    walls = {}
    if not args.skip_runs:
        check_executable(args.dunes)
        walls = run_configurations(configs, args.cases, args.nx, args.mpm_coefficient, args.j,
                                   args.dunes)
    rows = load_rows(args.nx, args.stage_tolerance)
    if not rows:
        raise SystemExit(f"mechanisms: no outputs in {out_root(args.nx)}")
    write_summary(rows, walls, args.nx)
    present = [c for c in CONFIGURATIONS if any(k[0] == c for k in rows)]
    os.makedirs(FIGURES, exist_ok=True)
    figures = [("config", figure_configuration(c, rows, args.nx), c) for c in present]
    figures.append(("compare", figure_compare(present, rows, args.nx), None))
    profiles = figure_profiles(present, args.nx)
    if profiles:
        figures.append(("profiles", profiles, None))
    histories = {}
    history = history_config(present, args.nx)
    if history:
        name, histories = figure_u_star(history, args.nx)
        figures.append(("u_star", name, history))
    write_section(present, rows, args.nx, args.mpm_coefficient, args.stage_tolerance, figures,
                  histories)
    return 0


if __name__ == "__main__":
    sys.exit(main())
