#!/usr/bin/python3
"""Plot a sliced or full 3D dunes run (h over x and y): planform maps, central slice, horns.

Usage: /usr/bin/python3 scripts/plot_planform.py OUT.nc [--out PREFIX] [--times T1,T2,...]

Writes, each only if its inputs are in the file:
  PREFIX_planform.png  top views of the sand thickness h - h_floor (colour) with contours, at the
      times given by --times (s since the run began) or at the start, the middle and the end of
      every moving flow phase (a stopped phase has none); the flow direction of each is noted in
      its title. The view is cropped to the dune (where any map has sand), and the figure says
      whether the frame is the lab's or moves with the dune (grid.follow_dune; x + frame_offset
      is then the lab position).
  Units follow the scene as in plot_run.py: mm and s for a flume, m and days for a desert.
  PREFIX_central.png   the central slice's profile (the mean over the rows within
      diagnostics.central_slice_diameters grain diameters of the centre line) through time, a
      panel per flow phase, coloured by t/t_c since the phase began.
  PREFIX_horns.png     horn length (over L_drag) and footprint width against t/t_c, a curve per
      moving phase; dashed: the phase's development time when one was found.
PREFIX defaults to OUT without .nc. Errors (missing file, not a 3D dunes output) go to stderr
with exit status 2. Needs Debian's python3-numpy, -xarray, -netcdf4, -matplotlib only.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402  (phase bookkeeping shared with the 2D figures)


def load(path):
    if not os.path.isfile(path):
        raise plot_run.PlotError(f"no such file: {path}")
    try:
        ds = xr.open_dataset(path, decode_times=False)
    except Exception as err:  # netCDF4/xarray raise many types
        raise plot_run.PlotError(f"cannot read {path} as netCDF ({type(err).__name__})") from None
    if "h" not in ds.variables or ds["h"].dims != ("time", "y", "x"):
        raise plot_run.PlotError(f"{path} is not a 3D dunes output (needs h(time, y, x))")
    if ds.sizes["time"] == 0:
        raise plot_run.PlotError(f"{path} has no time records")
    return ds


def thickness(ds, rec):
    """h - h_floor of record `rec` in the scene's height unit (plot_run.units)."""
    return plot_run.units(ds)[0] * (ds.h.values[rec] - ds.h_floor.values)


def chosen_records(ds, t, plist, times):
    if times:
        return [int(np.argmin(np.abs(t - s))) for s in times]
    recs = []
    flow = ds.flow_direction.values
    for ph in [ph for ph in plist if ph["d"]] or plist:
        r = [i for i in ph["recs"] if flow[i] != 0] or ph["recs"]  # not the stopped state before
        recs += [r[0], r[len(r) // 2], r[-1]]
    return list(dict.fromkeys(recs))[:9]  # in order, at most a 3 x 3 page


def dune_box(ds, records, top):
    """(x range, y range) of the sand over the maps, padded by 15 % (the whole bed if none)."""
    x, y = ds.x.values, ds.y.values
    sand = np.any([thickness(ds, r) > 0.02 * top for r in records], axis=0)
    if not sand.any():
        return (x[0], x[-1]), (y[0], y[-1])
    cols, rows = np.flatnonzero(sand.any(axis=0)), np.flatnonzero(sand.any(axis=1))
    pad_x = 0.15 * (x[cols[-1]] - x[cols[0]]) + (x[1] - x[0])
    pad_y = 0.15 * (y[rows[-1]] - y[rows[0]]) + (y[1] - y[0] if len(y) > 1 else 0.0)
    return ((max(x[0], x[cols[0]] - pad_x), min(x[-1], x[cols[-1]] + pad_x)),
            (max(y[0], y[rows[0]] - pad_y), min(y[-1], y[rows[-1]] + pad_y)))


def frame_note(ds):
    """What the frame of the maps does: fixed in the lab, or moving with the dune."""
    if int(plot_run.parameter(ds, "grid.follow_dune", 0)):
        return "frame moving with the dune (lab position = x + frame_offset)"
    return "lab frame (fixed)"


def plot_planform(ds, t, plist, records, prefix):
    x, y = ds.x.values, ds.y.values
    flow = ds.flow_direction.values
    _, unit, tf, tu = plot_run.units(ds)
    n = len(records)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    top = max(float(np.max(thickness(ds, r))) for r in records) or 1.0
    (x0, x1), (y0, y1) = dune_box(ds, records, top)
    aspect = (y1 - y0) / (x1 - x0)
    fig, axes = plt.subplots(rows, cols, figsize=(4.5 * cols, 1.4 + 4.5 * rows * max(aspect, 0.2)),
                             squeeze=False, sharex=True, sharey=True, constrained_layout=True)
    offset = plot_run.var(ds, "frame_offset")
    moving_frame = int(plot_run.parameter(ds, "grid.follow_dune", 0))
    for ax, rec in zip(axes.flat, records):
        e = thickness(ds, rec)
        im = ax.pcolormesh(x, y, e, vmin=0.0, vmax=top, cmap="YlOrBr", shading="auto")
        if np.max(e) > 0.05 * top:
            ax.contour(x, y, e, levels=np.linspace(0.1, 0.9, 5) * top, colors="k", linewidths=0.5)
        shift = f", frame at {offset[rec]:+.3g} m" if moving_frame and offset is not None else ""
        ax.set_title(f"t = {t[rec] * tf:.4g} {tu}, {plot_run.DIRECTIONS.get(int(flow[rec]), '')}"
                     f"{shift}", fontsize=9)
        ax.set_aspect("equal")
        ax.set(xlim=(x0, x1), ylim=(y0, y1))
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("x (m)")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (m)")
    fig.colorbar(im, ax=axes, label=f"sand thickness ({unit})", shrink=0.8)
    fig.suptitle(f"{plot_run.title_of(ds, prefix)}: {frame_note(ds)}", fontsize=9)
    return save(fig, prefix + "_planform.png")


def central_rows(ds):
    y = ds.y.values
    width = float(plot_run.parameter(ds, "diagnostics.central_slice_diameters", 10.0)) * float(
        plot_run.parameter(ds, "grains.diameter", 0.0))
    centre = 0.5 * (y[0] + y[-1])
    rows = np.flatnonzero(np.abs(y - centre) <= 0.5 * width + 1e-12)
    return rows if len(rows) else np.array([int(np.argmin(np.abs(y - centre)))])


def plot_central(ds, t, plist, prefix):
    rows, x = central_rows(ds), ds.x.values
    moving = [ph for ph in plist if ph["d"]] or plist
    _, unit, tf, tu = plot_run.units(ds)
    fig, axes = plt.subplots(len(moving), 1, figsize=(8, 2.6 * len(moving)), squeeze=False)
    for ax, ph in zip(axes[:, 0], moving):
        recs = ph["recs"][:: max(1, len(ph["recs"]) // 8)]
        tau = ph["tau"] if ph["tau"] is not None else (t[ph["recs"]] - ph["t0"]) * tf
        for i, rec in enumerate(recs):
            prof = np.mean(thickness(ds, rec)[rows], axis=0)
            c = plot_run.CMAP(i / max(1, len(recs) - 1))
            label = f"{tau[list(ph['recs']).index(rec)]:.2f}" + (" t_c" if ph["tau"] is not None else f" {tu}")
            ax.plot(x, prof, color=c, lw=1.2, label=label)
        ax.set_title(ph["name"] + f" (central slice, {len(rows)} rows)", fontsize=9)
        ax.set_ylabel(f"h - h_floor ({unit})")
        ax.legend(fontsize=7, ncol=4)
    axes[-1, 0].set_xlabel("x (m)")
    return save(fig, prefix + "_central.png")


def plot_horns(ds, t, plist, prefix):
    horns = plot_run.var(ds, "horn_length_over_Ldrag")
    width = plot_run.var(ds, "dune_width")
    if horns is None or width is None:
        plot_run.note("no horn_length_over_Ldrag or dune_width: skipped the horn figure")
        return None
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for ph in plist:
        if not ph["d"] or ph["tau"] is None:
            continue
        recs, tau = ph["recs"], ph["tau"]
        a1.plot(tau, horns[recs], label=ph["name"])
        a2.plot(tau, width[recs], label=ph["name"])
        if np.isfinite(ph["T"]) and np.isfinite(ph["tc"]):
            for ax in (a1, a2):
                ax.axvline(ph["T"] / ph["tc"], ls="--", lw=0.8, color=ax.lines[-1].get_color())
    a1.set_ylabel("horn length / L_drag")
    a2.set_ylabel("footprint width (m)")
    a2.set_xlabel("t / t_c since the phase began")
    a1.legend(fontsize=8)
    return save(fig, prefix + "_horns.png")


LAST_FIGURE = None  # the last figure drawn (tests/plot_checks.py reads what it shows)


def save(fig, path):
    global LAST_FIGURE
    LAST_FIGURE = fig
    if not fig.get_constrained_layout():
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(path)
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", help="netCDF output of a 3D `dunes run`")
    parser.add_argument("--out", help="prefix of the PNG files (default: FILE without .nc)")
    parser.add_argument("--times", help="comma-separated times (s) of the planform maps")
    args = parser.parse_args(argv)
    try:
        times = [float(s) for s in args.times.split(",")] if args.times else None
    except ValueError:
        print(f"plot_planform: --times must be numbers separated by commas, not {args.times!r}",
              file=sys.stderr)
        return 2
    try:
        ds = load(args.file)
    except plot_run.PlotError as err:
        print(f"plot_planform: {err}", file=sys.stderr)
        return 2
    prefix = args.out or os.path.splitext(args.file)[0]
    t = ds.time.values.astype(float)
    plist = plot_run.phases(ds, t)
    plot_planform(ds, t, plist, chosen_records(ds, t, plist, times), prefix)
    plot_central(ds, t, plist, prefix)
    plot_horns(ds, t, plist, prefix)
    return 0


if __name__ == "__main__":
    sys.exit(main())
