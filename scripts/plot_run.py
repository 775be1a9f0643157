#!/usr/bin/python3
"""Plot a dunes run as the reference study does (dunes under flow reversal in a water flume).

Usage: /usr/bin/python3 scripts/plot_run.py OUT.nc [--out PREFIX]

Reads the netCDF output of `dunes run` (h, h_floor, flow_direction, sand_volume over time, x;
optionally the diagnostics phase, t_over_tc, Z_over_L, Lstoss_over_L, crest_position, ... and
the phases' summaries phase_* along flow_phase) and writes, each only if its inputs are there:

  Units follow the scene: a flume's (flow.fluid = "water") heights in mm and times in s, a
  desert's (air) heights in m and times in days. Titles name the scene file, not its path.

  PREFIX_profiles.png  h - h_floor against x (m), a panel per moving flow phase (at most 4; a
      stopped phase has none): ~7 snapshots coloured by t/t_c since the phase began (t - t_start
      without t_over_tc), the first being the last record of the previous phase. With a known
      development time T (phase_development_time) they span [start, min(end, start + 1.5 T)]
      (and at least the record after T), the one nearest T drawn thick black and labelled with
      the summary's T (the value every figure and the run's summary give); else the whole phase. If the crest
      moves more than a dune length over the span, the frame moves with the crest,
      x - X(t) + X(0). x is zoomed to the sand; a ring is unwrapped, x = 0 = L dotted.
  PREFIX_overlap.png   per moving phase with a known T: its initial profile shifted so that its
      crest lies on that of the developed profile (the record nearest start + T), the developed
      profile, their overlap min(both) shaded, and the static fractions (overlap, never eroded).
  PREFIX_series.png    Z/L, L_stoss/L and X (crest displacement since the phase start, over
      L_eq when known) against t/t_c, a curve per moving phase, each from 0; dashed: T/t_c.
      Below, a table of phase, direction, T/t_c, L_eq and Z/L.

PREFIX defaults to OUT without .nc. The files written are printed on stdout, skipped ones
noted on stderr. Errors (missing file, not a dunes output) go to stderr with exit status 2.
Needs Debian's python3-numpy, -xarray, -netcdf4, -matplotlib only.
"""
import argparse
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

REQUIRED = ("x", "time", "h", "h_floor", "flow_direction", "sand_volume")
MAX_PANELS, N_SNAPSHOTS, SAND_FRACTION, SPAN_T = 4, 7, 0.02, 1.5
CMAP = matplotlib.colors.ListedColormap(plt.cm.viridis(np.linspace(0.0, 0.9, 256)))
DIRECTIONS = {1: "flow +x", -1: "flow -x", 0: "stopped"}


class PlotError(Exception):
    """A problem with the input that is reported to the user (exit status 2)."""


def note(msg):  # a skipped figure or a remark, on stderr
    print(f"plot_run: {msg}", file=sys.stderr)


def load(path):
    """Open a dunes output file, checking it has the variables we need."""
    if not os.path.isfile(path):
        raise PlotError(f"no such file: {path}" + (" (a directory)" if os.path.isdir(path) else ""))
    try:
        ds = xr.open_dataset(path, decode_times=False)
    except Exception as err:  # netCDF4/xarray raise many types
        msg = str(err).split(". ")[0].splitlines()[0]
        raise PlotError(f"cannot read {path} as netCDF ({type(err).__name__}: {msg})") from None
    missing = [v for v in REQUIRED if v not in ds.variables]
    if missing or ds["h"].dims != ("time", "x"):
        raise PlotError(f"{path} is not a dunes output (missing: {', '.join(missing) or 'h(time, x)'})")
    if ds.sizes["time"] == 0:
        raise PlotError(f"{path} has no time records")
    return ds


def parameter(ds, key, default=None):
    """The run's effective parameter `section.key` (the global attribute param_section_key)."""
    return ds.attrs.get("param_" + key.replace(".", "_"), default)


def units(ds):
    """(height factor, unit, time factor, unit) of the scene: mm and s for a flume, m and days
    for a desert (flow.fluid = "air")."""
    if parameter(ds, "flow.fluid") == "air":
        return 1.0, "m", 1.0 / 86400.0, "days"
    return 1e3, "mm", 1.0, "s"


def title_of(ds, path):
    """The run's title, naming its scene file and not the folders it lies in."""
    title = ds.attrs.get("title", os.path.basename(path))
    head, _, scene = title.rpartition(" of ")
    return f"{head} of {os.path.basename(scene)}" if head else os.path.basename(title)


def domain(ds):
    """(length L, periodic?) of the grid."""
    if parameter(ds, "grid.length") is not None:
        length = float(parameter(ds, "grid.length"))
    elif "x_face" in ds.variables:
        length = float(ds.x_face[-1] - ds.x_face[0])
    else:
        length = float(ds.sizes["x"] * (ds.x[1] - ds.x[0]))
    periodic = parameter(ds, "grid.boundary", "periodic") == "periodic"
    return length, periodic


def var(ds, name):
    return ds[name].values.astype(float) if name in ds.variables else None


def attr(ds, k, key):
    """Phase k's summary `key` (the variable phase_KEY along flow_phase) as a float; NaN when the
    file has none or the phase has not ended."""
    try:
        return float(ds[f"phase_{key}"].values[k - 1])
    except (KeyError, IndexError, TypeError, ValueError):
        return np.nan


def phases(ds, t):
    """One dict per flow phase: its records (recs[0] = the record at its start), times, labels."""
    tag, flow = var(ds, "phase"), ds.flow_direction.values.astype(float)
    cuts = np.flatnonzero(np.diff(flow if tag is None else tag) != 0) + 1  # by phase, else by flow
    ttc, tcv, out, moving = var(ds, "t_over_tc"), var(ds, "t_c"), [], 0
    for n, idx in enumerate(np.split(np.arange(len(t)), cuts), 1):
        k = int(tag[idx[0]]) if tag is not None and np.isfinite(tag[idx[0]]) else n
        recs = np.r_[idx[0] - 1, idx] if idx[0] > 0 else idx
        a = {q: attr(ds, k, q) for q in ("direction", "start", "end", "development_time", "L_eq",
                                         "t_c", "Z_over_L", "static_fraction_overlap",
                                         "static_fraction_never_eroded")}
        d = float(np.nan_to_num(a["direction"] if np.isfinite(a["direction"]) else flow[idx[-1]]))
        t0 = a["start"] if np.isfinite(a["start"]) else t[recs[0]]
        t1 = a["end"] if np.isfinite(a["end"]) else t[idx[-1]]
        tc = a["t_c"] if np.isfinite(a["t_c"]) or tcv is None else tcv[idx[-1]]
        tau = (t[recs] - t0) / tc if np.isfinite(tc) else None  # t/t_c since the phase start
        tau = tau if ttc is None else (np.r_[0.0, ttc[idx]] if len(recs) > len(idx) else ttc[idx])
        kind = ("reversal" if moving == -d else "development") if d else ""
        moving, flow_name = d if d else moving, DIRECTIONS.get(int(d), f"direction {d:g}")
        out.append(dict(k=k, d=d, recs=recs, t0=t0, t1=t1, tau=tau, T=a["development_time"], tc=tc,
                        a=a, kind=kind, flow=flow_name, sym="T_rev" if kind == "reversal" else "T_dev",
                        name=f"phase {k}: {flow_name}" + (f" ({kind})" if d else "")))
    return out


def dev_record(ph, t):
    """The record of the phase nearest start + T (None if T is unknown)."""
    recs = ph["recs"]
    return recs[np.argmin(np.abs(t[recs] - ph["t0"] - ph["T"]))] if np.isfinite(ph["T"]) else None


def snapshots(ph, t):
    """Up to N_SNAPSHOTS records spread over the phase's transient, and its development record."""
    recs, dev = ph["recs"], dev_record(ph, t)
    if dev is not None:
        end = min(ph["t1"], ph["t0"] + SPAN_T * ph["T"])
        last = max(np.searchsorted(t[recs], end, side="right"), np.flatnonzero(recs == dev)[0] + 2)
        recs = recs[:last]
    targets = np.linspace(t[recs[0]], t[recs[-1]], min(N_SNAPSHOTS, len(recs)))
    pick = {recs[np.argmin(np.abs(t[recs] - s))] for s in targets}
    return np.array(sorted(pick | ({dev} if dev is not None else set()))), dev


def window(mask, periodic):
    """Cell indices (possibly < 0 or >= n on a ring) spanning the True cells, padded by 10%."""
    n, occ = len(mask), np.flatnonzero(mask)
    if occ.size == 0:
        return np.arange(n)
    if periodic:  # the occupied arc is the complement of the largest empty gap
        k = np.argmax(np.diff(np.r_[occ, occ[0] + n]))
        start, stop = occ[(k + 1) % occ.size], occ[k]
        stop += n if stop < start else 0
    else:
        start, stop = occ[0], occ[-1]
    pad = max(2, int(0.1 * (stop - start + 1)))
    if stop - start + 1 + 2 * pad >= n:
        return np.arange(n)
    lo, hi = start - pad, stop + pad
    if not periodic:
        lo, hi = max(lo, 0), min(hi, n - 1)
    elif lo + hi >= 2 * n:  # keep the window centre inside [0, L)
        lo, hi = lo - n, hi - n
    return np.arange(lo, hi + 1)


def shifted(x, y, shift, length, periodic):
    """y(x) moved by `shift` (m) downstream: y(x - shift), wrapped on a ring."""
    if periodic:
        return np.interp(x - shift, x, y, period=length)
    return np.interp(x - shift, x, y, left=0.0, right=0.0)


def draw_profiles(ax, x, win, length, ys, styles, xlabel="x (m)", unit="mm"):
    """Plot profiles ys (full grid) over the window `win`; return the x values used."""
    n = len(x)
    xw = x[win % n] + length * np.floor_divide(win, n)
    for y, style in zip(ys, styles):
        ax.plot(xw, y[win % n], **style)
    for b in (0.0, length):
        if xw[0] < b < xw[-1]:  # periodic boundary in view
            ax.axvline(b, color="0.6", ls=":", lw=1)
    ring = f"; ring unwrapped at x = 0 = L = {length:g} m (dotted)" if xw[0] < 0 or xw[-1] > length else ""
    ax.set(xlim=(xw[0], xw[-1]), xlabel=xlabel + ring, ylabel=f"h - h_floor ({unit})")
    ax.grid(alpha=0.3)
    return xw


def plot_profiles(ds, t, plist, title):
    """Profile snapshots through each moving phase's transient, one panel per phase (a stopped
    phase changes nothing)."""
    (hf, hu, tf, tu), x = units(ds), ds.x.values
    sand = (ds.h - ds.h_floor).values * hf
    (length, periodic), crest, dune_len = domain(ds), var(ds, "crest_position"), var(ds, "dune_length")
    plist = [ph for ph in plist if ph["d"]]
    if not plist:
        note("no moving phase: no profiles figure")
        return None
    if len(plist) > MAX_PANELS:
        note(f"{len(plist)} flow phases, showing the first {MAX_PANELS}")
        plist = plist[:MAX_PANELS]
    use_tc = all(ph["tau"] is not None for ph in plist)
    panels = []
    for ph in plist:
        snaps, dev = snapshots(ph, t)
        when = (ph["tau"] if use_tc else (t[ph["recs"]] - ph["t0"]) * tf)[np.searchsorted(ph["recs"], snaps)]
        moves = np.zeros(len(snaps))
        if crest is not None:
            size = ph["a"]["L_eq"] if dune_len is None else dune_len[snaps[-1]]
            if abs(crest[snaps[-1]] - crest[snaps[0]]) > size:
                moves = crest[snaps] - crest[snaps[0]]
        profiles = [shifted(x, sand[i], -m, length, periodic) for i, m in zip(snaps, moves)]
        panels.append((ph, snaps, dev, when, moves.any(), profiles))
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 1.2 + 2.4 * len(panels)), squeeze=False,
                             layout="constrained")
    norm = matplotlib.colors.Normalize(0.0, max(max(p[3].max() for p in panels), 1e-9))
    symbol, fmt = ("t/t_c", ".3f") if use_tc else (f"t - t_start ({tu})", ".3g")
    least = SAND_FRACTION * max(float(np.max(sand)), 1e-30)
    for ax, (ph, snaps, dev, when, moving, profiles) in zip(axes[:, 0], panels):
        win = window((np.array(profiles) > least).any(axis=0), periodic)  # each panel its own x
        styles = [dict(color="k", lw=2.4, zorder=3, label=development_label(ph, use_tc, tf, tu))
                  if i == dev else dict(color=CMAP(norm(w)), lw=1.3, label=f"{w:{fmt}}")
                  for i, w in zip(snaps, when)]
        draw_profiles(ax, x, win, length, profiles, styles,
                      "x - X(t) + X(0) (m), frame moving with the crest X" if moving else "x (m)", hu)
        ax.set_ylim(0, 1.1 * max(max(p[win % len(x)].max() for p in profiles), least))
        span = (f", {ph['sym']} = {ph['T'] * tf:.3g} {tu}, shown to {t[snaps[-1]] * tf:.4g} {tu}"
                if dev is not None else "")
        ax.set_title(f"{ph['name']}; t = {ph['t0'] * tf:.4g} to {ph['t1'] * tf:.4g} {tu}{span}",
                     fontsize=9, loc="left")
        ax.legend(title=symbol, fontsize=7, title_fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.suptitle(title, fontsize=10)
    return fig


def development_label(ph, use_tc, tf, tu):
    """The development time as the phase's summary gives it (not the time of the record drawn)."""
    if use_tc:
        return f"{ph['sym']}/t_c = {ph['T'] / ph['tc']:.3f}"
    return f"{ph['sym']} = {ph['T'] * tf:.3g} {tu}"


def plot_overlap(ds, t, plist, title):
    """Initial (crest-aligned) and developed profiles with their overlap, per moving phase."""
    chosen = [(ph, dev_record(ph, t)) for ph in plist if ph["d"] and dev_record(ph, t) is not None]
    if not chosen:
        note("no moving phase with a known development time: no overlap figure")
        return None
    (hf, hu, tf, tu), never = units(ds), var(ds, "static_fraction_never_eroded")
    x, sand = ds.x.values, (ds.h - ds.h_floor).values * hf
    least = SAND_FRACTION * max(float(np.max(sand)), 1e-30)
    (length, periodic), crest = domain(ds), var(ds, "crest_position")
    fig, axes = plt.subplots(len(chosen), 1, figsize=(8, 0.8 + 2.6 * len(chosen)), squeeze=False,
                             layout="constrained")
    for ax, (ph, dev) in zip(axes[:, 0], chosen):
        i0 = ph["recs"][0]
        if crest is not None:
            move = crest[dev] - crest[i0]
        else:
            move = x[np.argmax(sand[dev])] - x[np.argmax(sand[i0])]
        init, now = shifted(x, sand[i0], move, length, periodic), sand[dev]
        both = np.minimum(init, now)
        computed = both.sum() / sand[i0].sum() if sand[i0].sum() > 0 else np.nan
        ovl, nev = ph["a"]["static_fraction_overlap"], ph["a"]["static_fraction_never_eroded"]
        if np.isfinite(ovl) and abs(ovl - computed) > 0.02:
            note(f"phase {ph['k']}: overlap {ovl:.3f} in the file, {computed:.3f} recomputed here")
        ovl = ovl if np.isfinite(ovl) else computed
        nev = nev if np.isfinite(nev) else (never[dev] if never is not None else np.nan)
        win = window((init > least) | (now > least), periodic)
        xw = draw_profiles(ax, x, win, length, [init, now], [
            dict(color="C0", ls="--", lw=1.5, label=f"initial (t = {t[i0] * tf:.4g} {tu}), crest-aligned"),
            dict(color="k", lw=1.8, label=f"developed (t = {t[dev] * tf:.4g} {tu})")], unit=hu)
        ax.fill_between(xw, both[win % len(x)], color="C1", alpha=0.35, lw=0, label="overlap (static)")
        text = f"overlap: {ovl:.2f}" + (f"\nnever eroded: {max(nev, 0.0):.2f}" if np.isfinite(nev) else "")
        ax.text(0.02, 0.95, text, transform=ax.transAxes, va="top", fontsize=9,
                bbox=dict(fc="w", ec="0.7", alpha=0.9))
        ax.set_ylim(0, 1.15 * max(init.max(), now.max(), least))
        ax.set_title(f"{ph['kind']}: static (overlap) = {ovl:.2f}    [phase {ph['k']}, {ph['flow']}, "
                     f"{development_label(ph, False, tf, tu)}]", fontsize=9, loc="left")
        ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(title, fontsize=10)
    return fig


def plot_series(ds, t, plist, title):
    """Z/L, L_stoss/L and crest displacement against t/t_c, one curve per moving phase."""
    moving = [ph for ph in plist if ph["d"]]
    crest, disp = var(ds, "crest_position"), var(ds, "displacement")
    scale = all(np.isfinite(ph["a"]["L_eq"]) for ph in moving)
    panels = [(lab, y) for lab, y in (("Z / L", var(ds, "Z_over_L")),
                                      ("L_stoss / L", var(ds, "Lstoss_over_L")),
                                      ("X / L_eq" if scale else "X (m)", disp if crest is None else crest))
              if y is not None]
    if not panels or not moving:
        note("no shape diagnostics or no moving phase: no series figure")
        return None
    use_tc = all(ph["tau"] is not None for ph in moving)
    tf, tu = units(ds)[2:]
    fig = plt.figure(figsize=(8, 1.6 + 2.1 * len(panels)), layout="constrained")
    axes = fig.subplots(len(panels) + 1, 1, squeeze=False, height_ratios=[3] * len(panels) + [1.1])
    for j, (ax, (lab, y)) in enumerate(zip(axes[:-1, 0], panels)):
        for c, ph in enumerate(moving):
            r = ph["recs"]
            s = ph["tau"] if use_tc else (t[r] - ph["t0"]) * tf
            v = y[r]
            if lab.startswith("X"):  # since the phase start, also where displacement is per phase
                v = y[r] - y[r[0]] if crest is not None else np.r_[0.0, y[r[1:]]]
                v = v / ph["a"]["L_eq"] if scale else v
            ax.plot(s, v, color=f"C{c}", marker="." if len(r) < 60 else None, ms=4, label=ph["name"])
            tt = ph["T"] / ph["tc"] if use_tc else ph["T"] * tf
            if np.isfinite(tt):
                ax.axvline(tt, color=f"C{c}", ls=(4 * c, (4, 4 * max(len(moving) - 1, 1))), lw=1.2,
                           label=development_label(ph, use_tc, tf, tu) if j == 0 else None)
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        if j:
            ax.sharex(axes[0, 0])
        ax.tick_params(labelbottom=ax is axes[-2, 0])
    axes[-2, 0].set_xlabel("t / t_c since the phase start" if use_tc else f"t - t_start ({tu})")
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_title(title, fontsize=10)
    axes[-1, 0].axis("off")
    num = lambda v, spec: format(v, spec) if np.isfinite(v) else "-"  # noqa: E731
    rows = [[str(ph["k"]), ph["flow"], num(ph["T"] / ph["tc"], ".3f"), num(ph["a"]["L_eq"], ".4f"),
             num(ph["a"]["Z_over_L"], ".4f")] for ph in plist]
    columns = ["phase", "direction", "T / t_c", "L_eq (m)", "Z/L (end)"]
    table = axes[-1, 0].table(cellText=rows, colLabels=columns, loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", help="netCDF output of `dunes run`")
    parser.add_argument("--out", help="prefix of the PNG files (default: FILE without .nc)")
    args = parser.parse_args(argv)
    prefix = args.out or (args.file[:-3] if args.file.endswith(".nc") else args.file)
    try:
        ds = load(args.file)
        t = ds.time.values.astype(float)  # s since the run began, as the phase attributes
        plist, title = phases(ds, t), title_of(ds, args.file)
        figures = {name: plot(ds, t, plist, title) for name, plot in
                   (("profiles", plot_profiles), ("overlap", plot_overlap), ("series", plot_series))}
        for name, fig in figures.items():
            if fig is None:
                continue
            out = f"{prefix}_{name}.png"
            try:
                fig.savefig(out, dpi=130)
            except OSError as err:
                raise PlotError(f"cannot write {out}: {err}") from None
            plt.close(fig)
            print(out)
    except PlotError as err:
        print(f"plot_run: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
