#!/usr/bin/python3
"""Calibrate the flume's transport rate on one time: case c's heap is developed 76 s after the
flow starts (Assis, Franklin & Vriend). Two hypotheses side by side, one number each:

  mpm     the rate prefactor, transport.mpm_coefficient C (default 8): q_s = C f(u*), so every
          flux scales with C and, the relaxation being spatial, the whole evolution is the
          uncalibrated one with time stretched by 8/C. One run calibrates it,
          C = 8 T_dev(8) / 76 s; a second run at that C verifies it.
  ushear  the bed's shear velocity, u*_bed = r u*_channel: the study's u* comes from a channel
          correlation, not from the bed. The transport threshold (theta_t = 0.047, u_t = 0.028 m/s)
          stays, so r changes the transport stage u*_bed/u_t, hence the shapes (the slope term
          1/(mu (u*/u_t)^2)) and the relative rates of the cases. r is found by bracketing and
          bisection (log-log interpolation inside the bracket) on case c's T_dev = 76 s.

Nothing else is fitted to a time. The other five heaps (a, b, d, e, f) and the reversals g, h, i
are then predictions of each hypothesis. Everything runs at 4096 cells (the reference resolution)
through validation/flume.py (run_case, run_campaign, summarise).

What is scaled with the rate, and why. Let S be the flat-bed slow-down of a case, the MPM flux of
the uncalibrated model over the calibrated one at the case's channel u* (flume.bedload_flux):
S = 8/C for every case under mpm, S = q(u*)/q(r u*) under ushear (infinite below threshold).
  - the plateau window of the steady criterion is one t_c of the study (flume.flume_tc, channel
    u*) times S: a window of one turnover of the calibrated transport, as one t_c is for the
    uncalibrated model (physics.md §8.1). The model's window is steady_window_tc times its own
    t_c, which uses the model's u* (r u* under ushear), so steady_window_tc is set to
    S t_c(channel u*) / t_c(model u*); under mpm that is 8/C. Kept at 1 t_c, the window would
    shrink relative to the slowed evolution and the criterion would call the heap steady early
    (the one run with --window-check measures by how much on case c).
  - diagnostics.every = S T_ref/200, T_ref the case's uncalibrated development (or reversal)
    time at 4096 cells (validation/reference/flume_nx4096.csv, the shorter of the two), so that
    T is sampled about 200 times whatever the rate (exactly T/200 under mpm), and output.every =
    S t_c(0.5 m)/50 (flume.output_every scaled). The plateau search still looks at every window
    of the phase at every sample (the window follows the dune's t_c), though each look now costs
    the same whatever the window's length (src/diagnostics/steady.cpp);
  - every steady phase's max_duration guard (12 t_c of the study in the scenes) is the scene's
    times S.
Below threshold (S infinite) S is capped at SLOW_CAP, enough to see whether the heap moves.

The uncalibrated model is run with the same sampling (S = 1) for T_dev(8) and for the comparison.
The study's t_c (physics.md §8.1) is recomputed here with the channel u* and the model's L_eq
(columns t_c_channel_s, T_dev_over_tc_channel, T_rev_over_tc_channel); the model's own t_c
attribute uses the model's u*, which under ushear is r u*.

Usage:
  nice -n 10 /usr/bin/python3 validation/calibrate_rate.py [--dunes PATH] [-j 2] [--nx 4096]
      [--hypotheses mpm,ushear] [--skip-runs | --reuse] [--window-check] [--out DIR]
      [--tables DIR]
  /usr/bin/python3 validation/calibrate_rate.py --write-configs mpm   # configs/flume/calibrated/
Outputs go to out/calibrate_rate/{uncalibrated,mpm,ushear,ushear_search/r*}/case_X.nc; the tables
to validation/calibration/rate_{uncalibrated,mpm,ushear}.csv (one row per case), the search of r
to validation/calibration/rate_ushear_search.csv, and a markdown summary to stdout.
--skip-runs tabulates existing outputs (the calibrated values are read back from the CSVs);
--reuse runs only what has no finished output yet.

Reproduce (2 cores shared, about 40 min):
  nice -n 10 /usr/bin/python3 validation/calibrate_rate.py --dunes /work/calib-bin/dunes -j 2 \\
      --window-check
"""
import argparse
import concurrent.futures as futures
import csv
import datetime
import math
import os
import subprocess
import sys
import textwrap
import tomllib

import netCDF4

import flume

TARGET_CASE = "c"
TARGET_T_DEV = 76.0  # s: case c's heap is developed 76 s after the flow starts (the study)
TOLERANCE = 0.005  # relative: |T_dev/76 s - 1| accepted in the search of r (T sampled S T_ref/200)
GUARD_FACTOR = 1.0  # steady phases' max_duration: the scene's (12 t_c of the study) times S
SLOW_CAP = 100.0  # S below threshold (no flat-bed transport): window 100 t_c, guard 1200 t_c
SAMPLES_PER_T = 200  # diagnostic samples per S T_ref
REFERENCE = os.path.join(flume.ROOT, "validation", "reference", "flume_nx4096.csv")
DEFAULT_C = 8.0
CASES = "abcdefghi"
MEASURED_OF = {"a": "g", "b": "h", "c": "i"}  # heap -> its measured developed dune
OUT_ROOT = os.path.join(flume.ROOT, "out", "calibrate_rate")
TABLES = os.path.join(flume.ROOT, "validation", "calibration")


class Hypothesis:
    """One number that sets the transport rate: its --set and the model's u* and flux per case."""

    def __init__(self, name, value):
        self.name, self.value = name, value

    def model_u_star(self, u_channel):
        return self.value * u_channel if self.name == "ushear" else u_channel

    def coefficient(self):
        return self.value if self.name == "mpm" else DEFAULT_C

    def slowdown(self, u_channel):
        """S: uncalibrated over calibrated flat-bed flux at this channel u* (inf below u_t)."""
        q = flume.bedload_flux(self.model_u_star(u_channel), self.coefficient())
        return flume.bedload_flux(u_channel) / q if q > 0 else math.inf

    def below_threshold(self, u_channel):
        return math.isinf(self.slowdown(u_channel))

    def key_setting(self, u_channel):
        if self.name == "mpm":
            return [f"transport.mpm_coefficient={self.value:.6g}"]
        if self.name == "ushear":
            return [f"flow.u_star={self.model_u_star(u_channel):.6g}"]
        return []

    def settings(self, case):
        """The --set overrides of a case: the number, then what scales with S (module doc)."""
        u = flume.study_cases()[case]["ustar_m_s"]
        slow = min(self.slowdown(u), SLOW_CAP)
        tc_nominal = flume.flume_tc(flume.NOMINAL_DUNE_LENGTH, u)
        window_tc = slow * tc_nominal / flume.flume_tc(flume.NOMINAL_DUNE_LENGTH,
                                                       self.model_u_star(u))
        out = self.key_setting(u) + [
            f"diagnostics.steady_window_tc={window_tc:.6g}",
            f"diagnostics.every={slow * reference_time(case) / SAMPLES_PER_T:.6g}",
            f"output.every={slow * flume.output_every(u):.6g}"]
        for k, guard in steady_guards(case):
            out.append(f"flow.phase[{k}].max_duration={GUARD_FACTOR * slow * guard:.6g}")
        return out


def reference_time(case):
    """T_ref (s): the uncalibrated T_dev or T_rev of the case, the shorter, at 4096 cells."""
    row = flume.read_table(REFERENCE)[case]
    return min(t for t in (row.get("T_dev_s", math.nan), row["T_rev_s"]) if math.isfinite(t))


def steady_guards(case):
    """(K, max_duration) of the scene's steady phases, K from 1."""
    with open(os.path.join(flume.ROOT, "configs", "flume", f"case_{case}.toml"), "rb") as f:
        phases = tomllib.load(f)["flow"]["phase"]
    return [(k, p["max_duration"]) for k, p in enumerate(phases, 1) if p.get("steady")]


def add_channel_columns(rows, hyp):
    """The study's t_c (channel u*, the model's L_eq) and what depends on it; the hypothesis."""
    cases = flume.study_cases()
    for case, row in rows.items():
        u = cases[case]["ustar_m_s"]
        # the model's t_c (its own u*) to the study's (channel u*), at the same L_eq
        to_channel = flume.flume_tc(1.0, u) / flume.flume_tc(1.0, hyp.model_u_star(u))
        row.update({"hypothesis": hyp.name, "value": hyp.value, "u_star_channel": u,
                    "u_star_model": hyp.model_u_star(u), "slowdown": hyp.slowdown(u),
                    "below_threshold": hyp.below_threshold(u)})
        if "t_c_rev_s" in row:
            row["t_c_rev_channel_s"] = row["t_c_rev_s"] * to_channel
            row["T_rev_over_tc_channel"] = row["T_rev_s"] / row["t_c_rev_channel_s"]
        if case in flume.REVERSAL_OF:
            continue
        row["t_c_channel_s"] = row["t_c_s"] * to_channel
        row.update({"T_dev_over_tc_channel": row["T_dev_s"] / row["t_c_channel_s"],
                    "dev_distance_over_L": row["dev_speed_mm_s"] * row["T_dev_s"] /
                    row["L_eq_mm"]})
        if case in MEASURED_OF:
            m = cases[MEASURED_OF[case]]
            row.update({"measured": MEASURED_OF[case], "measured_Z_mm": m["Z_mm"],
                        "measured_L_mm": m["L_mm"], "measured_Z_over_L": m["Z_mm"] / m["L_mm"]})
    return rows


def complete(path, case):
    """Whether path is a finished run of the case's scene (every phase has ended)."""
    if not os.path.exists(path):
        return False
    with open(os.path.join(flume.ROOT, "configs", "flume", f"case_{case}.toml"), "rb") as f:
        phases = len(tomllib.load(f)["flow"]["phase"])
    try:
        with netCDF4.Dataset(path) as ds:
            return math.isfinite(flume.phase_value(ds, phases, "end"))
    except OSError:
        return False


def campaign(hyp, label, nx, jobs, dunes, skip_runs, reuse=False, cases=CASES):
    out_dir = os.path.join(OUT_ROOT, label)
    path = lambda c: os.path.join(out_dir, f"case_{c}.nc")
    todo = "" if skip_runs else "".join(c for c in cases if not (reuse and complete(path(c), c)))
    if todo:
        print(f"# {label}: {hyp.name} = {hyp.value:.6g}, cases {todo}", file=sys.stderr)
    rows = flume.run_campaign(todo, nx, out_dir, jobs, dunes, hyp.settings) if todo else {}
    rows.update({c: flume.summarise(c, path(c), nx) for c in cases if c not in rows})
    return add_channel_columns(dict(sorted(rows.items())), hyp)


def development_time(hyp, nx, out_dir, dunes, skip_runs):
    """Case c's T_dev (s) under hyp, from out_dir/case_c.nc (run unless skip_runs)."""
    if not skip_runs:
        flume.run_case(TARGET_CASE, nx, out_dir, dunes, hyp.settings(TARGET_CASE))
    return flume.summarise(TARGET_CASE, os.path.join(out_dir, f"case_{TARGET_CASE}.nc"),
                           nx)["T_dev_s"]


def search_ratio(t_dev_uncalibrated, nx, jobs, dunes, skip_runs, reuse=False):
    """r with case c's T_dev = 76 s: bracket, then bisection steered by log-log interpolation,
    `jobs` runs at a time. Returns r and the evaluations [(r, T_dev)]."""
    search_csv = os.path.join(TABLES, "rate_ushear_search.csv")
    if skip_runs:
        rows = list(csv.DictReader(open(search_csv)))
        evals = [(float(r["r"]), float(r["T_dev_s"])) for r in rows]
        return min(evals, key=lambda e: abs(e[1] / TARGET_T_DEV - 1))[0], evals
    u = flume.study_cases()[TARGET_CASE]["ustar_m_s"]
    # First guess: the flat-bed flux lowered by T_dev(8)/76 s.
    u_t2 = flume.THRESHOLD_SHIELDS * (flume.DENSITY_RATIO - 1) * flume.GRAVITY * flume.DIAMETER
    excess = (u**2 - u_t2) * (t_dev_uncalibrated / TARGET_T_DEV) ** (2 / 3)
    guess = math.sqrt(u_t2 + excess) / u
    evals = []

    def evaluate(ratios):
        ratios = [round(r, 5) for r in ratios]
        dirs = [os.path.join(OUT_ROOT, "ushear_search", f"r{r:.5f}") for r in ratios]
        for d in dirs:
            os.makedirs(d, exist_ok=True)
        todo = [(r, d) for r, d in zip(ratios, dirs) if not (
            reuse and complete(os.path.join(d, f"case_{TARGET_CASE}.nc"), TARGET_CASE))]
        with futures.ThreadPoolExecutor(jobs) as pool:
            list(pool.map(lambda rd: flume.run_case(TARGET_CASE, nx, rd[1], dunes,
                                                    Hypothesis("ushear", rd[0]).settings(
                                                        TARGET_CASE)), todo))
        for r, d in zip(ratios, dirs):  # read in the main thread (flume.run_campaign)
            t = flume.summarise(TARGET_CASE, os.path.join(d, f"case_{TARGET_CASE}.nc"),
                                nx)["T_dev_s"]
            evals.append((r, t))
            print(f"#   r = {r:.5f}: T_dev = {t:.2f} s", file=sys.stderr)

    def bracket():
        low = [e for e in evals if e[1] > TARGET_T_DEV]  # too slow: r too low
        high = [e for e in evals if e[1] <= TARGET_T_DEV]
        return (max(low) if low else None), (min(high) if high else None)

    def done():
        best = min(evals, key=lambda e: abs(e[1] / TARGET_T_DEV - 1))
        lo, hi = bracket()
        return abs(best[1] / TARGET_T_DEV - 1) < TOLERANCE or (
            lo and hi and hi[0] - lo[0] < 2e-4 * guess)

    # the slope term flattens the dunes at the lower stage and slows them further: start above
    evaluate([guess * (1 + 0.1 * (k + 1)) for k in range(jobs)])
    step = 0.04
    while None in bracket():  # widen until 76 s is bracketed
        lo, hi = bracket()
        edge = (hi or lo)[0] if lo is None else lo[0]
        sign = -1 if lo is None else 1
        evaluate([edge * (1 + sign * step * (k + 1)) for k in range(jobs)])
        step *= 2
    while not done():
        (r0, t0), (r1, t1) = bracket()
        # log T against log r is nearly straight: interpolate, then space the runs around it
        x = math.log(r0) + (math.log(TARGET_T_DEV) - math.log(t0)) * (
            math.log(r1) - math.log(r0)) / (math.log(t1) - math.log(t0))
        root = min(max(math.exp(x), r0 + 0.05 * (r1 - r0)), r1 - 0.05 * (r1 - r0))
        width = (r1 - r0) / (2 * jobs + 2)
        points = [root + width * (k - (jobs - 1) / 2) for k in range(jobs)] if jobs > 1 \
            else [root]
        points = [p for p in points if r0 < p < r1 and all(abs(p - e[0]) > 1e-6 for e in evals)]
        if not points:
            break
        evaluate(points)
    with open(search_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["r", "u_star_bed_c", "T_dev_s"])
        for r, t in sorted(evals):
            w.writerow([r, r * u, t])
    best = min(evals, key=lambda e: abs(e[1] / TARGET_T_DEV - 1))
    return best[0], evals


HEADER = (
    "Calibrated transport rate: configs/flume/case_{case}.toml with one number calibrated on case "
    "c's development time of 76 s (Assis, Franklin & Vriend), {what}; everything else as there "
    "(configs/flume/README.md, \"Calibrating the transport rate\"). A scene cannot include "
    "another, so this is a full copy. What differs, and why: {key} (the calibrated number); and, "
    "because transport is S = {slow} times slower than uncalibrated at this u* (S = {s_def}), "
    "diagnostics.steady_window_tc (the plateau window is one t_c of the study times S: one "
    "turnover of the calibrated transport, as one t_c is of the uncalibrated), diagnostics.every "
    "(S T/200 of the uncalibrated T), output.every (S t_c/50) and every max_duration guard (12 S "
    "t_c of the study); output to out/flume_calibrated/. Written by validation/calibrate_rate.py "
    "--write-configs with the settings of its runs: running this scene reproduces the case's row "
    "of validation/calibration/rate_{name}.csv.")


def write_configs(hyp, directory):
    """configs/flume/calibrated/case_X.toml: the scenes with hyp's settings written in."""
    os.makedirs(directory, exist_ok=True)
    what = {"mpm": f"the Meyer-Peter & Mueller coefficient C = {hyp.value:.6g} instead of 8",
            "ushear": f"the bed's shear velocity {hyp.value:.6g} times the study's u*"}[hyp.name]
    s_def = {"mpm": "8/C", "ushear": "q_s(u*)/q_s(r u*) on the flat bed"}[hyp.name]
    for case in CASES:
        with open(os.path.join(flume.ROOT, "configs", "flume", f"case_{case}.toml")) as f:
            lines = f.read().splitlines()
        sets = dict(x.split("=", 1) for x in hyp.settings(case))
        u = flume.study_cases()[case]["ustar_m_s"]
        key = hyp.key_setting(u)[0].split("=", 1)[0]
        note = "  # calibrated on case c's development time of 76 s (Assis, Franklin & Vriend)"
        slow = hyp.slowdown(u)
        slow = f"{slow:.4g}" if math.isfinite(slow) else f"{SLOW_CAP:g} (capped: below threshold)"
        text = HEADER.format(case=case, what=what, key=key, slow=slow, s_def=s_def, name=hyp.name)
        out = textwrap.wrap(text, 98, initial_indent="# ", subsequent_indent="# ") + [""]
        section, phase = "", 0
        for line in lines:
            bare = line.split("#")[0].strip()
            if bare.startswith("["):
                if bare == "[output]":
                    out += ["[diagnostics]",
                            f"steady_window_tc = {sets['diagnostics.steady_window_tc']}"
                            f"  # 1 t_c of the study times S, in the model's t_c",
                            f"every = {sets['diagnostics.every']}  # s", ""]
                section = bare
                phase += bare == "[[flow.phase]]"
                out.append(line)
                if bare == "[transport]" and key == "transport.mpm_coefficient":
                    out.append(f"mpm_coefficient = {sets[key]}" + note)
                continue
            name = bare.split("=")[0].strip()
            if section == "[flow]" and name == "u_star" and key == "flow.u_star":
                line = (f"u_star = {sets[key]}  # m/s, {hyp.value:.6g} x the study's {u},"
                        + note.split("#")[1])
            elif section == "[[flow.phase]]" and name == "max_duration":
                line = f"max_duration = {sets[f'flow.phase[{phase}].max_duration']}"
            elif section == "[output]" and name == "file":
                line = f'file = "out/flume_calibrated/case_{case}.nc"'
            elif section == "[output]" and name == "every":
                line = f"every = {sets['output.every']}  # s"
            elif section == "[initial]" and name == "file":
                line = (f'file = "../../../out/flume_calibrated/case_{flume.REVERSAL_OF[case]}.nc"'
                        " # relative to this file")
            out.append(line)
        with open(os.path.join(directory, f"case_{case}.toml"), "w") as f:
            f.write("\n".join(out) + "\n")


def fmt(v, spec):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else \
        format(v, spec)


def plateau_time(t):
    return fmt(t, ".4g") if math.isfinite(t) else "no plateau"


def markdown(rows, title):
    """One hypothesis: a-f developments (and reversals), g, h, i reversals, the CV."""
    lines = [f"### {title}", "",
             "| case | u* bed (m/s) | T_dev (s) | T_dev/t_c | Z (mm) | L (mm) | Z/L | measured "
             "Z, L, Z/L | speed (mm/s) | distance in T_dev / L | T_rev/T_dev | T_rev/t_c |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in "abcdef":
        r = rows[c]
        meas = (f"{MEASURED_OF[c]}: {r['measured_Z_mm']:.0f}, {r['measured_L_mm']:.0f}, "
                f"{r['measured_Z_over_L']:.3f}") if c in MEASURED_OF else "(blind)"
        below = " (below u_t)" if r["below_threshold"] in (True, "True") else ""
        lines.append(
            f"| {c} | {r['u_star_model']:.4f}{below} | {plateau_time(r['T_dev_s'])} | "
            f"{fmt(r['T_dev_over_tc_channel'], '.3f')} | {fmt(r['Z_mm'], '.1f')} | "
            f"{fmt(r['L_eq_mm'], '.0f')} | {fmt(r['Z_over_L'], '.3f')} | {meas} | "
            f"{fmt(r['dev_speed_mm_s'], '.2f')} | {fmt(r['dev_distance_over_L'], '.2f')} | "
            f"{fmt(r.get('T_rev_over_T_dev'), '.2f')} | "
            f"{fmt(r.get('T_rev_over_tc_channel'), '.3f')} |")
    for c in "ghi":
        if c in rows:
            r = rows[c]
            lines.append(f"| {c} (reversal of {flume.REVERSAL_OF[c]}) | {r['u_star_model']:.4f} | "
                         f"T_rev {plateau_time(r['T_rev_s'])}"
                         " | - | - | - | - | - | "
                         f"{fmt(r['rev_speed_mm_s'], '.2f')} | - | - | "
                         f"{fmt(r['T_rev_over_tc_channel'], '.3f')} |")
    def cv(key):
        cases = [c for c in "abcdef" if math.isfinite(rows[c].get(key, math.nan))]
        value = flume.coefficient_of_variation([rows[c][key] for c in cases])
        return f"{fmt(value, '.3f')} ({''.join(cases)})"
    lines += ["", "no plateau: the phase ended on its guard, not steady (Z, L, Z/L, speed: the "
              "state there); below u_t: no transport on the flat bed.",
              f"CV(T_dev/t_c) = {cv('T_dev_over_tc_channel')}; "
              f"CV(T_rev/t_c) = {cv('T_rev_over_tc_channel')} (over the cases in brackets; t_c "
              "of the study: channel u*, the model's L_eq)", ""]
    return "\n".join(lines)


SECTION = os.path.join(flume.ROOT, "validation", "calibration.md")


def table_commit(name):
    """The commit that last wrote validation/calibration/rate_NAME.csv (its provenance), and
    whether the file has changed since."""
    path = os.path.join(TABLES, f"rate_{name}.csv")
    git = lambda *a: subprocess.run(["git", *a], cwd=flume.ROOT, capture_output=True,
                                    text=True).stdout.strip()
    commit = git("log", "-1", "--format=%h %cs", "--", path) or "not committed"
    return commit + (", changed since" if git("status", "--porcelain", "--", path) else "")


def threshold_verdict(hyp):
    """Which heaps hyp leaves below the transport threshold, against the flume's record."""
    u_t = math.sqrt(flume.THRESHOLD_SHIELDS * (flume.DENSITY_RATIO - 1) * flume.GRAVITY *
                    flume.DIAMETER)
    cases = flume.study_cases()
    still = [c for c in "abcdef" if hyp.below_threshold(cases[c]["ustar_m_s"])]
    if not still:
        return f"Under {hyp.name}, every heap's flat-bed u* is above u_t = {u_t:.4f} m/s."
    moved = [c for c in still if c in MEASURED_OF]
    return (f"Under {hyp.name}, heaps {', '.join(still)} have u*_bed = "
            + ", ".join(f"{hyp.model_u_star(cases[c]['ustar_m_s']):.4f}" for c in still)
            + f" m/s, below the beads' threshold u_t = {u_t:.4f} m/s (theta_t = "
            f"{flume.THRESHOLD_SHIELDS}): nothing moves on a flat bed, so such a heap can at most "
            "flatten where its crest's speed-up lifts the stress above the threshold, and cannot "
            "migrate."
            + (f" The flume's heap{'s' if len(moved) > 1 else ''} {', '.join(moved)} did "
               f"develop (measured as {', '.join(MEASURED_OF[c] for c in moved)})."
               if moved else ""))


def contradicted(hyp):
    """The heaps the flume saw develop (a, b, c: their dunes are g, h, i) that hyp leaves below
    the transport threshold."""
    return [c for c in MEASURED_OF if hyp.below_threshold(flume.study_cases()[c]["ustar_m_s"])]


def shape_residuals(rows):
    """Developed Z/L of a, b, c over the measured g, h, i, minus 1 (%), as text."""
    return ", ".join(f"{c} {100 * (rows[c]['Z_over_L'] / rows[c]['measured_Z_over_L'] - 1):+.0f} %"
                     for c in MEASURED_OF if c in rows and math.isfinite(rows[c]["Z_over_L"]))


def write_section():
    """validation/calibration.md (section 13 of the report) from the CSV tables alone."""
    path = lambda name: os.path.join(TABLES, f"rate_{name}.csv")
    if not os.path.exists(path("uncalibrated")):
        raise SystemExit(f"calibrate_rate: no {path('uncalibrated')}: `nice -n 10 "
                         "/usr/bin/python3 validation/calibrate_rate.py -j 2` makes the tables")
    rows0 = flume.read_table(path("uncalibrated"))
    names = [n for n in ("uncalibrated", "mpm", "ushear_search", "ushear")
             if os.path.exists(path(n))]
    text = ["## 13. One calibration of the transport rate\n",
            f"Written by `validation/calibrate_rate.py` on {datetime.date.today().isoformat()} "
            "from the tables in validation/calibration/ (the runs at 4096 cells that wrote them: "
            "`nice -n 10 /usr/bin/python3 validation/calibrate_rate.py -j 2`, about 40 minutes "
            "for (a) and 25 for (b) on two cores here); regenerate it, do not edit it. Tables: "
            + "; ".join(f"rate_{n}.csv ({table_commit(n)})" for n in names) + ".\n",
            "The model's transport is too fast for this flume: uncalibrated, case c's heap "
            f"develops in {rows0[TARGET_CASE]['T_dev_s']:.2f} s, the flume's in "
            f"{TARGET_T_DEV:g} s. One number is calibrated on that one time; everything else "
            "below is a prediction. Two hypotheses, each one number: (a) the rate prefactor, "
            f"the Meyer-Peter & Mueller coefficient C (physics.md §4.2, {DEFAULT_C:g} in the "
            "scenes; the flux scales with C, the shapes do not change and time stretches by "
            f"{DEFAULT_C:g}/C); (b) an effective bed shear velocity u*_bed = r u* (the study's "
            "u* is a channel correlation's, not the bed's; the threshold stays, so r changes the "
            "transport stage and with it the shapes). The plateau window, sampling and guards "
            "scale with the slow-down S of each case (module docstring of calibrate_rate.py). "
            "The calibrated scenes of (a) are configs/flume/calibrated/.\n",
            markdown(rows0, f"Uncalibrated (C = {DEFAULT_C:g}, u*_bed = u*)")]
    verdicts, shapes = {}, {}
    if os.path.exists(path("mpm")):
        rows = flume.read_table(path("mpm"))
        hyp = Hypothesis("mpm", rows[TARGET_CASE]["value"])
        text.append(markdown(rows, f"(a) C = {hyp.value:.4g} (case c: T_dev = "
                                   f"{rows[TARGET_CASE]['T_dev_s']:.2f} s)"))
        shapes["(a)"] = shape_residuals(rows)
        text.append(threshold_verdict(hyp) + f" Developed Z/L against g, h, i: "
                    f"{shapes['(a)']}.\n")
        verdicts["(a)"] = contradicted(hyp)
    if os.path.exists(path("ushear_search")):
        with open(path("ushear_search")) as f:
            evals = [(float(r["r"]), float(r["T_dev_s"])) for r in csv.DictReader(f)]
        hyp = Hypothesis("ushear", min(evals, key=lambda e: abs(e[1] / TARGET_T_DEV - 1))[0])
        text += [f"### (b) r = {hyp.value:.5g}\n",
                 "The search of r on case c (bisection, log-log interpolation): "
                 + ", ".join(f"r = {r:.5f}: {t:.2f} s" for r, t in sorted(evals)) + ".\n",
                 threshold_verdict(hyp) + "\n"]
        if os.path.exists(path("ushear")):
            rows = flume.read_table(path("ushear"))
            text.append(markdown(rows, f"(b) predictions, r = {hyp.value:.5g}"))
            shapes["(b)"] = shape_residuals(rows)
            text.append(f"Developed Z/L against g, h, i: {shapes['(b)']}.\n")
        else:
            text.append("The other cases under (b) are not tabulated in this report: "
                        "`validation/calibrate_rate.py --hypotheses ushear --reuse` runs them "
                        "(the search's runs are kept in out/calibrate_rate/) and writes "
                        "rate_ushear.csv.\n")
        verdicts["(b)"] = contradicted(hyp)
    if len(verdicts) == 2:
        standing = [name for name, against in verdicts.items() if not against]
        text.append("**Which hypothesis the data favour.** " + " ".join(
            f"{name} leaves heap{'s' if len(against) > 1 else ''} {', '.join(against)} below "
            "the transport threshold, though in the flume "
            f"{'they' if len(against) > 1 else 'it'} developed." if against else
            f"{name} moves every heap the flume saw develop."
            for name, against in verdicts.items())
            + "".join(f" Developed Z/L against g, h, i under {name}: {shape}."
                      for name, shape in shapes.items())
            + (f" The data favour {standing[0]}." if len(standing) == 1 else
               " The threshold alone does not decide between them.") + "\n")
    with open(SECTION, "w") as f:
        f.write("\n".join(text))
    print(f"calibrate_rate: wrote {SECTION}")


def read_value(name):
    rows = flume.read_table(os.path.join(TABLES, f"rate_{name}.csv"))
    return rows[TARGET_CASE]["value"]


def main(argv=None):
    global OUT_ROOT, TABLES
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES)
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--nx", type=int, default=4096)
    ap.add_argument("--hypotheses", default="mpm,ushear")
    ap.add_argument("--skip-runs", action="store_true")
    ap.add_argument("--reuse", action="store_true",
                    help="do not run again a case whose output is a finished run")
    ap.add_argument("--out", default=OUT_ROOT, help="directory of the runs")
    ap.add_argument("--tables", default=TABLES, help="directory of the CSV tables")
    ap.add_argument("--write-configs", choices=("mpm", "ushear"),
                    help="only write configs/flume/calibrated/ for this hypothesis, with its "
                    "value from validation/calibration/rate_HYP.csv")
    ap.add_argument("--window-check", action="store_true",
                    help="also run case c at the calibrated C with the window kept at 1 t_c")
    ap.add_argument("--section-only", action="store_true",
                    help="only write validation/calibration.md from the CSV tables")
    args = ap.parse_args(argv)
    OUT_ROOT, TABLES = args.out, args.tables
    os.makedirs(TABLES, exist_ok=True)
    if args.write_configs:
        write_configs(Hypothesis(args.write_configs, read_value(args.write_configs)),
                      os.path.join(flume.ROOT, "configs", "flume", "calibrated"))
        return
    if args.section_only:
        write_section()
        return
    wanted = args.hypotheses.split(",")

    base = Hypothesis("uncalibrated", DEFAULT_C)
    rows0 = campaign(base, "uncalibrated", args.nx, args.j, args.dunes, args.skip_runs,
                     args.reuse)
    flume.write_table(rows0, os.path.join(TABLES, "rate_uncalibrated.csv"))
    t8 = rows0[TARGET_CASE]["T_dev_s"]
    print(f"## Uncalibrated: case c T_dev = {t8:.2f} s\n")
    print(markdown(rows0, "Uncalibrated (C = 8, u*_bed = u*)"))

    if "mpm" in wanted:
        c_cal = float(f"{DEFAULT_C * t8 / TARGET_T_DEV:.4g}") if not args.skip_runs \
            else read_value("mpm")
        hyp = Hypothesis("mpm", c_cal)
        rows = campaign(hyp, "mpm", args.nx, args.j, args.dunes, args.skip_runs, args.reuse)
        flume.write_table(rows, os.path.join(TABLES, "rate_mpm.csv"))
        print(f"## (a) mpm_coefficient C = 8 x {t8:.2f} s / 76 s = {c_cal:.4g}: case c T_dev = "
              f"{rows[TARGET_CASE]['T_dev_s']:.2f} s (target 76 s)\n")
        ratio = [rows[c]["T_dev_over_tc_channel"] / rows0[c]["T_dev_over_tc_channel"]
                 for c in "abcdef"]
        print("T_dev/t_c over uncalibrated, a-f: " + ", ".join(f"{x:.4f}" for x in ratio) +
              f" (8/C = {8 / c_cal:.4f})\n")
        print(markdown(rows, f"(a) C = {c_cal:.4g}"))
        if args.window_check:
            out_dir = os.path.join(OUT_ROOT, "mpm_window1")
            check = Hypothesis("mpm", c_cal)
            settings = [s for s in check.settings(TARGET_CASE) if "steady_window_tc" not in s]
            if not args.skip_runs and not (args.reuse and complete(
                    os.path.join(out_dir, "case_c.nc"), TARGET_CASE)):
                os.makedirs(out_dir, exist_ok=True)
                flume.run_case(TARGET_CASE, args.nx, out_dir, args.dunes, settings)
            r = flume.summarise(TARGET_CASE, os.path.join(out_dir, "case_c.nc"), args.nx)
            print(f"Window kept at 1 t_c (not scaled by 8/C): case c T_dev = {r['T_dev_s']:.2f} s, "
                  f"Z/L = {r['Z_over_L']:.4f}, L_eq = {r['L_eq_mm']:.0f} mm\n")

    if "ushear" in wanted:
        r_cal, evals = search_ratio(t8, args.nx, args.j, args.dunes, args.skip_runs,
                                     args.reuse)
        hyp = Hypothesis("ushear", r_cal)
        rows = campaign(hyp, "ushear", args.nx, args.j, args.dunes, args.skip_runs, args.reuse)
        flume.write_table(rows, os.path.join(TABLES, "rate_ushear.csv"))
        u_bed = hyp.model_u_star(flume.study_cases()[TARGET_CASE]["ustar_m_s"])
        print(f"## (b) u*_bed = r u*: r = {r_cal:.5g} (case c u*_bed = {u_bed:.4f} m/s): case c "
              f"T_dev = {rows[TARGET_CASE]['T_dev_s']:.2f} s (target 76 s)\n")
        print("search: " + ", ".join(f"r={r:.5f}: {t:.2f} s" for r, t in sorted(evals)) + "\n")
        print(markdown(rows, f"(b) r = {r_cal:.5g}"))
    write_section()


if __name__ == "__main__":
    main()
