#!/usr/bin/env bash
# A sweep of four tiny members (one of them fails) run on two worker processes and under
# `mpirun -n 2`: the two indexes must be equal, every number bitwise, the wall times aside.
# Usage: tests/sweep_mpi.sh DUNES_CLI MPIRUN SOURCE_DIR
set -euo pipefail
dunes="$1"
mpirun="$2"
src="$3"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sweep="$src/tests/sweeps/mpi_check.toml"

status=0
"$dunes" sweep "$sweep" -j 2 -o "$dir/workers" >"$dir/workers.log" 2>&1 || status=$?
[ "$status" -eq 3 ] || { cat "$dir/workers.log"; echo "workers: exit $status, expected 3"; exit 1; }

mkdir "$dir/mpi"
flags=(--oversubscribe)
[ "$(id -u)" -ne 0 ] || flags+=(--allow-run-as-root)
status=0
"$mpirun" "${flags[@]}" -n 2 "$dunes" sweep "$sweep" -o "$dir/mpi" >"$dir/mpi.log" 2>&1 ||
  status=$?
[ "$status" -ne 0 ] || { cat "$dir/mpi.log"; echo "mpi: exit 0, expected a failed member"; exit 1; }
grep -q "to run on 2 MPI ranks" "$dir/mpi.log" || { cat "$dir/mpi.log"; exit 1; }
grep -q "rank 1: member" "$dir/mpi.log" || { cat "$dir/mpi.log"; exit 1; }

/usr/bin/python3 - "$dir/workers/index.nc" "$dir/mpi/index.nc" <<'PY'
import sys
import numpy as np
import xarray as xr
a, b = (xr.open_dataset(p) for p in sys.argv[1:3])
names = sorted(set(a.variables) | set(b.variables))
assert names == sorted(a.variables) == sorted(b.variables), names
assert a.sizes["member"] == 4, a.sizes
assert list(a["status"].values) == ["done", "failed", "done", "failed"], a["status"].values
compared = 0
for name in names:
    if name == "wall_seconds":
        continue
    x, y = a[name].values, b[name].values
    if x.dtype.kind == "f":
        same = np.array_equal(x.view(np.int64), y.view(np.int64))
    else:
        same = list(x) == list(y)
    assert same, f"{name}: {x} != {y}"
    compared += 1
assert np.isfinite(a["T_dev_over_tc"].values[[0, 2]]).all()
print(f"indexes equal: {compared} variables over {a.sizes['member']} members")
PY
