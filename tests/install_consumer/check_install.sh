#!/usr/bin/env bash
# Installs a dunes build tree into a temporary prefix, checks the installed CLI, then configures
# and builds tests/install_consumer against that prefix with find_package(dunes) and runs it.
# Usage: check_install.sh CMAKE BUILD_DIR CXX_COMPILER GENERATOR BUILD_TYPE CXX_FLAGS [PYTHON]
# (the consumer is built like the library, e.g. with its sanitizers; PYTHON = 1: the build has
# the Python package, which must then run from the prefix too)
set -euo pipefail
cmake="$1" build="$2" cxx="$3" generator="$4" build_type="$5" cxx_flags="$6" python="${7:-0}"
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$cmake" --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
"$tmp/prefix/bin/dunes" --version
# The figure scripts and the scenes under share/dunes: a scene checks, a script runs.
share="$tmp/prefix/share/dunes"
"$tmp/prefix/bin/dunes" check "$share/configs/flume/case_c.toml" >/dev/null
for script in plot_run plot_planform plot_sweep; do
  /usr/bin/python3 "$share/scripts/$script.py" --help >/dev/null
done
test -f "$share/examples/reversing_flow.py"
"$cmake" -S "$here" -B "$tmp/consumer" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE="$build_type" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >"$tmp/configure.log" || {
  cat "$tmp/configure.log"
  exit 1
}
"$cmake" --build "$tmp/consumer" -j 2
"$tmp/consumer/consumer" "$here/scene.toml"
# The Python package, where the build has one: importable from the prefix alone.
python_dir="$tmp/prefix/lib/python3/dist-packages"
if [ "$python" = 1 ]; then
  PYTHONPATH="$python_dir" /usr/bin/python3 -c "import sys, dunes; m = dunes.Model(sys.argv[1]); \
m.update(); assert m.time > 0 and dunes.__file__.startswith(sys.argv[2]); print('python', m.time)" \
    "$here/scene.toml" "$python_dir"
fi
