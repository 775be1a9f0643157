#!/usr/bin/python3
"""Maps of a sweep's index: T_dev/t_c and T_rev/T_dev over two swept parameters.

    /usr/bin/python3 scripts/plot_sweep.py OUT/index.nc --x flow.u_star --y initial.mass \
        --out PREFIX

Reads the netCDF index that `dunes sweep` writes (dimension `member`, the swept parameters as
coordinates) and draws PREFIX_map.png: one panel per quantity, a cell per (x, y) pair, the value
written in it; members that failed or are pending are left blank and marked. Also prints the
table it draws. --x and --y default to the first two numeric swept parameters; members that
share an (x, y) pair (a third swept parameter) must not exist.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

QUANTITIES = [("T_dev_over_tc", "$T_{dev}/t_c$"), ("T_rev_over_T_dev", "$T_{rev}/T_{dev}$")]


def fail(message):
    print(f"plot_sweep.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def swept(ds):
    """The swept parameters: coordinates along `member` that carry a `parameter` attribute."""
    return [n for n, v in ds.coords.items() if "parameter" in v.attrs and v.dtype.kind == "f"]


def grid_of(ds, x, y, name):
    """The quantity on the (y, x) grid of the swept values; NaN where no member is done."""
    xs, ys = np.unique(ds[x].values), np.unique(ds[y].values)
    table = np.full((ys.size, xs.size), np.nan)
    seen = np.zeros(table.shape, dtype=bool)
    for m in range(ds.sizes["member"]):
        i = np.searchsorted(ys, ds[y].values[m])
        j = np.searchsorted(xs, ds[x].values[m])
        if seen[i, j]:
            fail(f"members share {x} = {xs[j]}, {y} = {ys[i]}: choose --x and --y that tell "
                 "every member apart")
        seen[i, j] = True
        if ds["status"].values[m] == "done":
            table[i, j] = ds[name].values[m]
    return xs, ys, table


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("index", help="index.nc of a sweep")
    parser.add_argument("--x", help="swept parameter along x (default: the first)")
    parser.add_argument("--y", help="swept parameter along y (default: the second)")
    parser.add_argument("--out", required=True, help="prefix of the figure")
    args = parser.parse_args()
    try:
        ds = xr.open_dataset(args.index)
    except (OSError, ValueError) as e:
        fail(f"{args.index}: cannot be read as netCDF ({e})")
    if "member" not in ds.dims or "status" not in ds:
        fail(f"{args.index}: not a dunes sweep index (no member dimension or status)")
    params = swept(ds)
    x = args.x or (params[0] if params else None)
    y = args.y or (params[1] if len(params) > 1 else None)
    for key, value in (("--x", x), ("--y", y)):
        if value not in params:
            fail(f"{key} {value}: allowed: the numeric swept parameters {', '.join(params)}")

    fig = figure(ds, x, y, args.index)
    path = f"{args.out}_map.png"
    fig.savefig(path, dpi=120)
    print(f"figure: {path}")


def figure(ds, x, y, index):
    """The map of every quantity over (x, y), its table printed."""
    columns, rows = np.unique(ds[x].values).size, np.unique(ds[y].values).size
    cell = max(0.55, min(1.1, 6.0 / max(columns, rows)))  # inches per cell: numbers stay legible
    fig, axes = plt.subplots(1, len(QUANTITIES), squeeze=False, layout="constrained",
                             figsize=(len(QUANTITIES) * (1.8 + cell * columns), 1.6 + cell * rows))
    for ax, (name, label) in zip(axes[0], QUANTITIES):
        xs, ys, table = grid_of(ds, x, y, name)
        print(f"{name} (rows {y} = {', '.join(f'{v:g}' for v in ys)}; "
              f"columns {x} = {', '.join(f'{v:g}' for v in xs)})")
        for row in table:
            print("  " + " ".join(f"{v:8.3f}" for v in row))
        image = ax.imshow(np.ma.masked_invalid(table), origin="lower", cmap="viridis",
                          aspect="auto")
        image.cmap.set_bad("0.92")  # failed or pending members: light grey, marked n/a
        for (i, j), v in np.ndenumerate(table):
            # dark text on the light end of the colour map, light text on the dark end
            light = not np.isnan(v) and image.norm(v) < 0.6
            ax.text(j, i, "n/a" if np.isnan(v) else f"{v:.2f}", ha="center", va="center",
                    color="white" if light else "black", fontsize=8 if cell < 0.8 else 10)
        ax.set_xticks(range(xs.size), [f"{v:g}" for v in xs], rotation=45 if xs.size > 6 else 0)
        ax.set_yticks(range(ys.size), [f"{v:g}" for v in ys])
        ax.set_xlabel(f"{x} ({ds[x].attrs.get('units', '')})")
        ax.set_ylabel(f"{y} ({ds[y].attrs.get('units', '')})")
        ax.set_title(label)
        fig.colorbar(image, ax=ax, shrink=0.85)
    fig.suptitle(os.path.basename(ds.attrs.get("sweep_file", index)), fontsize=9)
    return fig


if __name__ == "__main__":
    main()
