#!/usr/bin/env bash
# Installs a dunes build tree into a temporary prefix, checks the installed CLI, then configures
# and builds tests/install_consumer against that prefix with find_package(dunes) and runs it.
# Usage: check_install.sh CMAKE BUILD_DIR CXX_COMPILER GENERATOR BUILD_TYPE CXX_FLAGS
# (the consumer is built like the library, e.g. with its sanitizers)
set -euo pipefail
cmake="$1" build="$2" cxx="$3" generator="$4" build_type="$5" cxx_flags="$6"
here="$(cd "$(dirname "$0")" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$cmake" --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
"$tmp/prefix/bin/dunes" --version
"$cmake" -S "$here" -B "$tmp/consumer" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE="$build_type" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >"$tmp/configure.log" || {
  cat "$tmp/configure.log"
  exit 1
}
"$cmake" --build "$tmp/consumer" -j 2
"$tmp/consumer/consumer" "$here/scene.toml"
