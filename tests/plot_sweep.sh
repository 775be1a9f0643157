#!/usr/bin/env bash
# scripts/plot_sweep.py draws the map of a small sweep's index (four tiny members, one failed)
# and refuses a file that is not an index, or a parameter that was not swept, with exit status 2.
# Usage: tests/plot_sweep.sh DUNES_CLI SOURCE_DIR
set -euo pipefail
dunes="$1"
src="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$dunes" sweep "$src/tests/sweeps/mpi_check.toml" -j 2 -o "$dir/sweep" >/dev/null || [ $? -eq 3 ]
/usr/bin/python3 "$src/scripts/plot_sweep.py" "$dir/sweep/index.nc" --x flow.u_star \
  --y initial.height --out "$dir/map" >"$dir/table.txt"
[ -s "$dir/map_map.png" ] || { echo "no figure"; exit 1; }
/usr/bin/python3 "$src/tests/plot_checks.py" sweep "$src" "$dir/sweep/index.nc" flow.u_star \
  initial.height
# The failed members (max_steps = 3) are blank; the done ones have a development time.
grep -q "nan" "$dir/table.txt" || { cat "$dir/table.txt"; exit 1; }
for bad in "$dir/sweep/member_0000.nc --out $dir/x" "$dir/sweep/index.nc --x grid.nx --out $dir/x"; do
  status=0
  /usr/bin/python3 "$src/scripts/plot_sweep.py" $bad 2>"$dir/err.txt" || status=$?
  [ "$status" -eq 2 ] || { echo "plot_sweep.py $bad: exit $status, expected 2"; exit 1; }
  grep -q "plot_sweep.py: error:" "$dir/err.txt" || { cat "$dir/err.txt"; exit 1; }
done
