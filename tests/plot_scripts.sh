#!/usr/bin/env bash
# The plotting scripts draw every figure of a short 2D flume run, a short desert run and a short
# sliced run, show what tests/plot_checks.py checks (titles, units, development times, panels,
# views), and refuse a file that is not a dunes output with exit status 2.
# Usage: tests/plot_scripts.sh DUNES_CLI SOURCE_DIR
set -euo pipefail
dunes="$1"
src="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$dunes" run "$src/configs/flume/case_c.toml" -q -o "$dir/profile.nc" --set grid.nx=256 \
  --set initial.length=1.0 --set output.every=1.0 >/dev/null
/usr/bin/python3 "$src/scripts/plot_run.py" "$dir/profile.nc" --out "$dir/profile"
"$dunes" run "$src/configs/aeolian/gaussian_hill.toml" -q -o "$dir/desert.nc" --set grid.nx=128 \
  --set flow.phase[1].max_duration=2.0e6 --set flow.phase[2].max_duration=1.0e6 \
  --set output.every=2.0e5 >/dev/null
cat >"$dir/cone.toml" <<'SCENE'
[grid]
nx = 128
length = 0.4
boundary = "open"
[slices]
ny = 16
width = 0.1
[grains]
diameter = 0.2e-3
[flow]
u_star = 0.016
[[flow.phase]]
direction = 1
duration = 4.0
[[flow.phase]]
direction = 0
duration = 1.0
[[flow.phase]]
direction = -1
duration = 4.0
[initial]
shape = "cone"
volume = 7.0e-7
height = 5.4e-3
centre = 0.15
[output]
every = 1.0
SCENE
"$dunes" run "$dir/cone.toml" -q -o "$dir/cone.nc" >/dev/null
/usr/bin/python3 "$src/scripts/plot_planform.py" "$dir/cone.nc" --out "$dir/cone"
/usr/bin/python3 "$src/tests/plot_checks.py" run "$src" "$dir/profile.nc" "$dir/desert.nc" \
  "$dir/cone.nc"
for f in profile_profiles profile_series cone_planform cone_central cone_horns; do
  test -s "$dir/$f.png" || { echo "missing figure $f.png"; exit 1; }
done
if /usr/bin/python3 "$src/scripts/plot_planform.py" "$dir/profile.nc" 2>/dev/null; then
  echo "a 2D output was not refused"; exit 1
fi
status=0
/usr/bin/python3 "$src/scripts/plot_planform.py" "$dir/none.nc" 2>/dev/null || status=$?
test "$status" -eq 2 || { echo "missing file: exit $status, expected 2"; exit 1; }
echo "plot scripts: all figures drawn"
