#!/usr/bin/python3
"""Run the flume cases a to i of the reference study and tabulate what the model predicts.

Runs configs/flume/case_{a..i}.toml (a to f: heap -> steady -> stop -> reversed -> steady; g, h, i:
the reversal of the dune developed by a, b, c) at a chosen resolution and writes one row per case
with T_dev/t_c, T_rev/t_c, T_rev/T_dev, the developed Z, L and Z/L, both static fractions of
development and of reversal, the sand change of each phase and the mass error, read from the
outputs' phase attributes (validation/flume.py).

Usage: /usr/bin/python3 validation/run_flume.py [--nx 4096] [--out DIR] [-j 2] [--cases abc]
       [--dunes PATH]
Outputs go to DIR/case_X.nc (default out/flume_nx{nx}); the table to DIR/summary.csv and stdout.
"""
import argparse
import csv
import os
import sys

import flume


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=4096)
    ap.add_argument("--out", default="")
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--cases", default="abcdefghi")
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES, help="the dunes executable")
    args = ap.parse_args()
    out_dir = args.out or os.path.join(flume.ROOT, "out", f"flume_nx{args.nx}")
    rows = flume.run_campaign(args.cases, args.nx, out_dir, args.j, args.dunes)
    flume.write_table(rows, os.path.join(out_dir, "summary.csv"))
    fields = []
    for row in rows.values():
        fields += [k for k in row if k not in fields]
    w = csv.DictWriter(sys.stdout, fieldnames=fields)
    w.writeheader()
    for row in rows.values():
        w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in row.items()})


if __name__ == "__main__":
    main()
