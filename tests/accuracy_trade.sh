#!/usr/bin/env bash
# bench/accuracy_trade.py end to end on tiny grids of both scenes: every grid point runs, the
# table has its rows with finite errors and counts, and the Pareto figure is drawn; --resume
# reuses the finished runs (no run is repeated: their files keep their times).
# Usage: tests/accuracy_trade.sh DUNES_CLI SOURCE_DIR
set -euo pipefail
dunes="$1"
src="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
check() { # DIR ROWS: the table's rows, each with finite L2 error, steps and flux evaluations
  /usr/bin/python3 - "$1/trade.csv" "$2" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == int(sys.argv[2]), f"{len(rows)} rows, expected {sys.argv[2]}"
for r in rows:
    assert math.isfinite(float(r["profile_L2"])), r
    assert int(r["steps"]) > 0 and int(r["flux_evaluations"]) >= int(r["steps"]), r
    # the flume's dune is steady at these cells; the tiny barchans are not (NaN)
    assert "flume" not in sys.argv[1] or math.isfinite(float(r["T_dev_over_tc"])), r
PY
  [ -s "$1/pareto.png" ] || { echo "no figure in $1"; exit 1; }
}
trade="/usr/bin/python3 $src/bench/accuracy_trade.py --dunes $dunes"
$trade --scene flume --nx 512 --reference-nx 1024 --out "$dir/flume" -j 2 >"$dir/flume.txt"
check "$dir/flume" 6
$trade --scene barchan --nx 24 --reference-nx 32 --out "$dir/barchan" -j 2 >"$dir/barchan.txt"
check "$dir/barchan" 2
before=$(stat -c %Y "$dir/barchan/reference_nx32.nc")
sleep 1
$trade --scene barchan --nx 24 --reference-nx 32 --out "$dir/barchan" --resume >"$dir/again.txt"
[ "$(stat -c %Y "$dir/barchan/reference_nx32.nc")" = "$before" ] || { echo "--resume re-ran"; exit 1; }
cmp <(grep -v "^table\|^figure" "$dir/barchan.txt") <(grep -v "^table\|^figure" "$dir/again.txt")
echo "accuracy_trade.py: flume and barchan tables and figures"
