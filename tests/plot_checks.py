#!/usr/bin/python3
"""What the figures of scripts/plot_run.py, plot_planform.py and plot_sweep.py show, checked on
real outputs (tests/plot_scripts.sh and plot_sweep.sh run it):

    plot_checks.py run SOURCE_DIR FLUME.nc DESERT.nc CONE.nc
    plot_checks.py sweep SOURCE_DIR INDEX.nc X Y

run: titles name the scene file, not its path; a flume's heights are in mm and its times in s,
a desert's in m and days; the development time in a legend is the phase summary's; a stopped
phase has no panel; the planform is cropped to the dune and says what its frame does.
sweep: the title is the sweep file's name; every number in a cell contrasts with the cell.
Prints what failed and exits 1, or prints "plot checks: ..." and exits 0.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

FAILURES = []


def check(ok, what):
    if not ok:
        FAILURES.append(what)


def texts(fig):
    """Every title, label and legend text of a figure."""
    out = [fig._suptitle.get_text()] if fig._suptitle else []
    for ax in fig.axes:
        out += [ax.get_title(loc) for loc in ("left", "center", "right")]
        out += [ax.get_xlabel(), ax.get_ylabel()]
        if ax.get_legend():
            out += [t.get_text() for t in ax.get_legend().get_texts()]
    return [t for t in out if t]


def legend_texts(fig):
    return [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]


def check_run(plot_run, plot_planform, flume, desert, cone):
    for path, height, time in ((flume, "(mm)", " s"), (desert, "(m)", " days")):
        ds = plot_run.load(path)
        t = ds.time.values.astype(float)
        plist, title = plot_run.phases(ds, t), plot_run.title_of(ds, path)
        fig = plot_run.plot_profiles(ds, t, plist, title)
        name = os.path.basename(path)
        check(fig is not None, f"{name}: no profiles figure")
        if fig is None:
            continue
        words = texts(fig)
        check(all("/" not in w.split(" of ")[-1] for w in words if " of " in w),
              f"{name}: a title names a path: {words}")
        check(fig._suptitle.get_text() == f"dunes run of {os.path.basename(ds.scene_file)}",
              f"{name}: title {fig._suptitle.get_text()!r}")
        check(any(height in w for w in words), f"{name}: no height in {height}: {words}")
        check(any(time in w for w in words), f"{name}: no time in{time}: {words}")
        moving = [k for k, d in enumerate(ds.phase_direction.values, 1) if d]
        panels = [ax for ax in fig.axes if ax.get_title(loc="left")]
        check(len(panels) == min(len(moving), plot_run.MAX_PANELS),
              f"{name}: {len(panels)} panels for the moving phases {moving}")
        check(not any("stopped" in ax.get_title(loc="left") for ax in panels),
              f"{name}: a panel for a stopped phase")
        # One development time: the summary's, in the profiles' legend and the series'.
        series = plot_run.plot_series(ds, t, plist, title)
        for k in moving:
            T, t_c = (float(ds[f"phase_{q}"].values[k - 1]) for q in ("development_time", "t_c"))
            if not np.isfinite(T):
                continue
            shown = f"/t_c = {T / t_c:.3f}"
            check(any(s.endswith(shown) for s in legend_texts(fig)),
                  f"{name}: phase {k}'s T/t_c {shown} not in the legend {legend_texts(fig)}")
            check(series is None or any(s.endswith(shown) for s in legend_texts(series)),
                  f"{name}: phase {k}'s T/t_c {shown} not in the series' legend")
    ds = plot_planform.load(cone)
    t = ds.time.values.astype(float)
    plist = plot_run.phases(ds, t)
    records = plot_planform.chosen_records(ds, t, plist, None)
    check(all(ds.flow_direction.values[r] != 0 for r in records),
          "cone: a planform map of a stopped phase")
    path = plot_planform.plot_planform(ds, t, plist, records, os.path.splitext(cone)[0])
    fig = plot_planform.LAST_FIGURE
    length = float(ds.x_face.values[-1] - ds.x_face.values[0])
    x0, x1 = fig.axes[0].get_xlim()
    check(x1 - x0 < 0.8 * length, f"cone: the planform shows {x1 - x0:.3g} m of {length:.3g} m")
    check("frame" in fig._suptitle.get_text(), f"cone: no frame in {fig._suptitle.get_text()!r}")
    check(os.path.isfile(path), "cone: no planform file")


def check_sweep(plot_sweep, index, x, y):
    ds = xr.open_dataset(index)
    fig = plot_sweep.figure(ds, x, y, index)
    check("/" not in fig._suptitle.get_text(), f"sweep: title {fig._suptitle.get_text()!r}")
    for ax in fig.axes:
        if not ax.images:
            continue
        image = ax.images[0]
        for text in ax.texts:
            if text.get_text() == "n/a":
                continue
            j, i = (int(round(c)) for c in text.get_position())
            cell = image.cmap(image.norm(image.get_array()[i, j]))
            luminance = lambda c: float(np.dot(matplotlib.colors.to_rgb(c), [0.299, 0.587, 0.114]))  # noqa: E731
            check(abs(luminance(cell) - luminance(text.get_color())) > 0.4,
                  f"sweep: {text.get_text()} hard to read on its cell")


def main():
    mode, src = sys.argv[1], sys.argv[2]
    sys.path.insert(0, os.path.join(src, "scripts"))
    if mode == "run":
        import plot_planform
        import plot_run
        check_run(plot_run, plot_planform, *sys.argv[3:6])
    else:
        import plot_sweep
        check_sweep(plot_sweep, *sys.argv[3:6])
    for f in FAILURES:
        print(f"plot_checks: {f}", file=sys.stderr)
    if FAILURES:
        return 1
    print(f"plot checks ({mode}): titles, units, development times, panels and views as stated")
    return 0


if __name__ == "__main__":
    sys.exit(main())
