#!/usr/bin/env bash
# docs/parameters.md is generated from the parameter and field tables: it must be exactly what
# `dunes config --markdown` prints.
# Usage: tests/docs_parameters.sh DUNES_CLI SOURCE_DIR
set -euo pipefail
dunes="$1"
page="$2/docs/parameters.md"
if ! diff -u "$page" <("$dunes" config --markdown); then
  echo "docs/parameters.md differs from the parameter and field tables (diff above: - the page,"
  echo "+ the tables). Regenerate it from the repository root with:"
  echo "  build/release/dunes config --markdown > docs/parameters.md"
  exit 1
fi
echo "docs/parameters.md matches the tables"
