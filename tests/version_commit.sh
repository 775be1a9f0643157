#!/usr/bin/env bash
# `dunes --version` (and so every output's `source`) names the commit the sources are at, as
# git describes it now: version.cpp is rewritten at every build, not only at configure.
# Usage: tests/version_commit.sh DUNES_CLI SOURCE_DIR
set -euo pipefail
commit=$(git -C "$2" describe --always --dirty --abbrev=12 2>/dev/null) || {
  echo "not a git checkout: nothing to compare"; exit 0; }
version=$("$1" --version)
case "$version" in
  *"(commit $commit;"*) echo "$version" ;;
  *) echo "dunes --version says: $version"; echo "git describe says: $commit"; exit 1 ;;
esac
