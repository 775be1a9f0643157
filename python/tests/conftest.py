"""Shared pieces of the Python tests: a small heap scene (tests/small_heap.toml: 64 cells on a
0.4 m ring, water defaults; 20 s long) and the `dunes` command line of the same build
(DUNES_CLI, set by ctest)."""

import os
import shutil
import warnings
from pathlib import Path

import pytest

# Debian's netCDF4 and numpy builds differ in a struct size numpy only warns about.
warnings.filterwarnings("ignore", message="numpy.ndarray size changed")

# The scene of the C++ BMI tests; the fixture gives it 20 s.
SMALL_HEAP = (Path(__file__).parents[2] / "tests" / "small_heap.toml").read_text()


@pytest.fixture
def heap_scene(tmp_path):
    path = tmp_path / "heap.toml"
    path.write_text(SMALL_HEAP + "[time]\nduration = 20.0\n")
    return path


@pytest.fixture
def cli():
    path = os.environ.get("DUNES_CLI") or shutil.which("dunes")
    if not path:
        pytest.fail("set DUNES_CLI to the dunes command line (ctest does)")
    return path
