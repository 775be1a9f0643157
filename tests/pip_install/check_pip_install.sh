#!/bin/sh
# pip builds and installs the package into a fresh virtual environment, offline, against the
# system's libraries (pyproject.toml), and the installed package runs a tiny model.
#   check_pip_install.sh SOURCE_DIR WORK_DIR
set -eu
source_dir=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
# A copy of the tree, so that the build's files (build/, *.egg-info) stay out of the sources.
tar -C "$source_dir" --exclude=./build --exclude=./.git --exclude='./out' -cf - . | \
  (mkdir -p "$work/src" && tar -C "$work/src" -xf -)
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_ARGS="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
  export CCACHE_BASEDIR="$work"
fi
"$work/venv/bin/python" -m pip install --no-build-isolation --no-index --quiet "$work/src"
cd "$work"
"$work/venv/bin/python" - "$source_dir/tests/small_heap.toml" <<'PY'
import sys

import dunes

assert "/venv/" in dunes.__file__, dunes.__file__  # the installed package, not a build tree
m = dunes.Model(sys.argv[1], set={"time.duration": 1.0})
h0 = m.get_value("h").copy()
m.update_until(0.5)
assert m.time == 0.5 and not (m.get_value("h") == h0).all()
print("installed", dunes.__file__, dunes.version())
PY
