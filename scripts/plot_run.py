#!/usr/bin/python3
"""Plot a dunes run: bed-profile snapshots per flow phase and time series.

Usage:
    /usr/bin/python3 scripts/plot_run.py OUT.nc [--out PREFIX]

Reads the netCDF output of `dunes run` (variables h, h_floor, flow_direction,
sand_volume, ... over dims time, x, x_face) and writes PNG figures:

  PREFIX_profiles.png  side view of h - h_floor (mm) against x (m). Records are
                       split into flow phases where flow_direction changes (one
                       panel per phase, at most 4). Each panel shows ~7 evenly
                       spaced snapshots coloured by time; the first snapshot of a
                       phase is the last record of the previous one (its initial
                       bed). x is zoomed to the sand (h - h_floor > 0.5 mm, padded
                       by 10%); on a periodic domain a dune crossing x = 0 is
                       shown contiguous, with x unwrapped (values < 0 or > L) and
                       the boundary x = 0 = L drawn as a dotted line. Panels share
                       the x axis unless the sand covers far more ground over the
                       whole run than in any one phase.
  PREFIX_series.png    crest height, Z/L and L_stoss/L, dune and stoss length,
                       crest position and displacement (each if present), and
                       the relative sand volume change (V - V0)/V0 against t/t_c
                       (if t_over_tc exists) or t in s; dashed lines mark phase
                       changes.
  PREFIX_overlap.png   static_fraction_overlap (and static_fraction_never_eroded)
                       against time, only if static_fraction_overlap exists.

PREFIX defaults to OUT without its .nc suffix. The names of the files written are
printed on stdout. Errors (missing file, not a dunes output) go to stderr with
exit status 2. Needs only Debian's python3-numpy, -xarray, -netcdf4, -matplotlib.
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
MAX_PANELS, N_SNAPSHOTS, SAND_MM = 4, 7, 0.5
CMAP = matplotlib.colors.ListedColormap(plt.cm.viridis(np.linspace(0.0, 0.9, 256)))
PHASE_NAMES = {1: "flow +x", -1: "flow -x", 0: "stopped"}


class PlotError(Exception):
    """A problem with the input that is reported to the user (exit status 2)."""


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


def domain(ds):
    """(length L, periodic?) of the grid."""
    if "param:grid.length" in ds.attrs:
        length = float(ds.attrs["param:grid.length"])
    elif "x_face" in ds.variables:
        length = float(ds.x_face[-1] - ds.x_face[0])
    else:
        length = float(ds.sizes["x"] * (ds.x[1] - ds.x[0]))
    periodic = ds.attrs.get("param:grid.boundary", "periodic").strip('"') == "periodic"
    return length, periodic


def phases(direction):
    """List of (direction, record indices) for each run of equal flow_direction."""
    cuts = np.flatnonzero(np.diff(direction) != 0) + 1
    return [(direction[idx[0]], idx) for idx in np.split(np.arange(len(direction)), cuts)]


def phase_name(d):
    return PHASE_NAMES.get(int(d), f"flow_direction = {d:g}") if np.isfinite(d) else "direction unknown"


def window(mask, periodic):
    """Cell indices (possibly < 0 or >= n on a ring) spanning the True cells, padded by 10%."""
    n = len(mask)
    occ = np.flatnonzero(mask)
    if occ.size == 0:
        return np.arange(n)
    if periodic:  # the occupied arc is the complement of the largest empty gap
        gaps = np.diff(np.r_[occ, occ[0] + n])
        k = np.argmax(gaps)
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


def snapshots(idx):
    """Up to N_SNAPSHOTS evenly spaced entries of idx (always the first and last)."""
    return idx[np.unique(np.linspace(0, len(idx) - 1, min(N_SNAPSHOTS, len(idx))).round().astype(int))]


def plot_profiles(ds, t, tc, path):
    """Profile snapshots, one panel per flow phase."""
    x, sand = ds.x.values, (ds.h - ds.h_floor).values * 1e3  # mm
    n, (length, periodic) = len(x), domain(ds)
    plist = phases(ds.flow_direction.values)
    if len(plist) > MAX_PANELS:
        print(f"plot_run: {len(plist)} flow phases, showing the first {MAX_PANELS}", file=sys.stderr)
        plist = plist[:MAX_PANELS]
    shown = [snapshots(np.r_[idx[0] - 1, idx] if idx[0] > 0 else idx) for _, idx in plist]
    wins = [window((sand[s] > SAND_MM).any(axis=0), periodic) for s in shown]
    union = window((sand[np.concatenate(shown)] > SAND_MM).any(axis=0), periodic)
    share = len(union) <= 2 * max(len(w) for w in wins)
    if share:
        wins = [union] * len(wins)
    fig, axes = plt.subplots(len(plist), 1, figsize=(9, 1.2 + 2.4 * len(plist)), sharex=share,
                             squeeze=False, layout="constrained")
    norm = matplotlib.colors.Normalize(t[0], t[-1] if t[-1] > t[0] else t[0] + 1)
    for k, (ax, (d, idx), snaps, win) in enumerate(zip(axes[:, 0], plist, shown, wins)):
        xw = x[win % n] + length * np.floor_divide(win, n)
        for i in snaps:
            ax.plot(xw, sand[i, win % n], color=CMAP(norm(t[i])), lw=1.3)
        bounds = [b for b in (0.0, length) if xw[0] < b < xw[-1]]  # periodic boundary in view
        for b in bounds:
            ax.axvline(b, color="0.6", ls=":", lw=1)
        if not share or k == len(plist) - 1:
            ax.set_xlabel("x (m)" + (f"; periodic, unwrapped across x = 0 = L = {length:g} m (dotted)"
                                     if bounds else ""))
        ax.set_xlim(xw[0], xw[-1])
        ax.set_ylim(0, 1.1 * max(sand[snaps][:, win % n].max(), SAND_MM))
        span = f"t = {t[idx[0]]:.4g} to {t[idx[-1]]:.4g} s"
        if tc is not None:
            span += f"  (t/t_c = {tc[idx[0]]:.3g} to {tc[idx[-1]]:.3g})"
        ax.set_title(f"{phase_name(d)}: {span}", fontsize=10, loc="left")
        ax.set_ylabel("h - h_floor (mm)")
        ax.grid(alpha=0.3)
    fig.suptitle(ds.attrs.get("title", os.path.basename(path)), fontsize=10)
    cbar = fig.colorbar(matplotlib.cm.ScalarMappable(norm, CMAP), ax=axes[:, 0], pad=0.02, aspect=30)
    cbar.set_label("t (s)")
    if tc is not None and np.all(np.diff(tc) > 0):
        to_tc, from_tc = (lambda s: np.interp(s, t, tc)), (lambda r: np.interp(r, tc, t))
        sec = cbar.ax.secondary_yaxis("left", functions=(to_tc, from_tc))
        sec.set_ylabel("t / t_c")
    return fig


def series_axes(ds, t, tc, panels, title):
    """Stack one axis per panel against time; mark phase changes; return the figure."""
    tx = tc if tc is not None else t
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 0.8 + 1.9 * len(panels)), sharex=True, squeeze=False)
    for ax, (ylabel, lines) in zip(axes[:, 0], panels):
        for label, y in lines:
            ax.plot(tx, y, marker="." if len(t) < 60 else None, label=label)
        for _, idx in phases(ds.flow_direction.values)[1:]:
            ax.axvline(tx[idx[0]], color="k", ls="--", lw=0.8)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if len(lines) > 1:
            ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("t / t_c" if tc is not None else "t (s)")
    axes[0, 0].set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def plot_series(ds, t, tc):
    """Crest height, shape ratios, lengths, positions and sand volume change against time."""
    def have(*names):
        return [(n, ds[n].values) for n in names if n in ds.variables]
    if "crest_height" in ds.variables:
        crest = [("crest_height", ds.crest_height.values * 1e3)]
    else:
        crest = [("max(h - h_floor)", (ds.h - ds.h_floor).max("x").values * 1e3)]
    vol = ds.sand_volume.values
    panels = [("crest height (mm)", crest),
              ("ratio", have("Z_over_L", "Lstoss_over_L")),
              ("length (m)", have("dune_length", "stoss_length")),
              ("position (m)", have("crest_position", "displacement")),
              ("(V - V0) / V0", [("sand volume", (vol - vol[0]) / vol[0] if vol[0] else vol * np.nan)])]
    panels = [p for p in panels if p[1]]
    title = f"{ds.attrs.get('title', '')}; dashed: flow direction changes"
    return series_axes(ds, t, tc, panels, title)


def plot_overlap(ds, t, tc):
    """Static (never-eroded / overlapping) sand fractions against time."""
    lines = [(n, ds[n].values) for n in ("static_fraction_overlap", "static_fraction_never_eroded")
             if n in ds.variables]
    return series_axes(ds, t, tc, [("static fraction", lines)], ds.attrs.get("title", ""))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file", help="netCDF output of `dunes run`")
    parser.add_argument("--out", help="prefix of the PNG files (default: FILE without .nc)")
    args = parser.parse_args(argv)
    prefix = args.out or (args.file[:-3] if args.file.endswith(".nc") else args.file)
    try:
        ds = load(args.file)
        t = ds.time.values.astype(float)
        t = t - t[0]  # seconds since the first record
        tc = ds.t_over_tc.values if "t_over_tc" in ds.variables else None
        figures = {"profiles": plot_profiles(ds, t, tc, args.file), "series": plot_series(ds, t, tc)}
        if "static_fraction_overlap" in ds.variables:
            figures["overlap"] = plot_overlap(ds, t, tc)
        for name, fig in figures.items():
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
