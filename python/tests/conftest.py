"""Shared pieces of the Python tests: a small heap scene (tests/small_heap.toml: 64 cells on a
0.4 m ring, water defaults; 20 s long) and the `dunes` command line of the same build
(DUNES_CLI, set by ctest)."""

import os
import shutil
from pathlib import Path

import pytest

# The scene of the C++ BMI tests.
SMALL_HEAP = (Path(__file__).parents[2] / "tests" / "small_heap.toml").read_text()


@pytest.fixture
def make_scene(tmp_path):
    """Writes the small heap with more TOML text to tmp_path/name; returns the path."""

    def write(name, more):
        path = tmp_path / name
        path.write_text(SMALL_HEAP + more)
        return path

    return write


@pytest.fixture
def heap_scene(make_scene):
    return make_scene("heap.toml", "[time]\nduration = 20.0\n")


@pytest.fixture
def cli():
    path = os.environ.get("DUNES_CLI") or shutil.which("dunes")
    if not path:
        pytest.fail("set DUNES_CLI to the dunes command line (ctest does)")
    return path
