"""Scenes with a [[flow.phase]] schedule: the model follows it as `dunes run` does, with the dune
diagnostics, the floor and the run's netCDF file."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

import dunes

# Cases g, h and i start from the output of a, b and c (initial.file): the others stand alone.
FLUME = sorted((Path(__file__).parents[2] / "configs" / "flume").glob("case_[a-f].toml"))

# 2 s along +x, 1 s stopped, 2 s back.
REVERSAL = (
    "[output]\nevery = 0.5\n"
    "[[flow.phase]]\ndirection = 1\nduration = 2.0\n"
    "[[flow.phase]]\ndirection = 0\nduration = 1.0\n"
    "[[flow.phase]]\ndirection = -1\nduration = 2.0\n"
)


@pytest.fixture
def reversal(make_scene):
    return make_scene("reversal.toml", REVERSAL)


@pytest.mark.parametrize("scene", FLUME, ids=lambda p: p.stem)
def test_every_flume_scene_can_be_stepped_from_python(scene):
    m = dunes.Model(scene, set={"grid.nx": 256})
    assert m.parameters["flow.phase[1].steady"] is True
    m.update_until(0.05)
    d = m.diagnostics
    assert m.time == 0.05 and d["phase"] == 1 and d["phases"] >= 2
    assert d["found"] and d["crest_height"] > 0.0 and d["t_c"] > 0.0


def test_the_model_follows_its_phases_and_their_flows(reversal):
    m = dunes.Model(reversal)
    assert m.end_time == 5.0
    seen = []
    for t in (1.0, 2.5, 4.0):
        m.update_until(t)
        seen.append((m.diagnostics["phase"], m.get_value("flow_direction")))
    assert seen == [(1, 1), (2, 0), (3, -1)]
    with pytest.raises(ValueError, match=r"\[\[flow\.phase\]\]"):
        m.set_value("u_star", 0.09)  # the schedule sets the flow
    m.update_until(50.0)  # stops at the schedule's end
    assert m.time == 5.0 and m.finished
    with pytest.raises(RuntimeError, match="schedule .* ended"):
        m.update()


def test_the_run_written_from_python_is_the_one_dunes_run_writes(reversal, tmp_path, cli):
    by_cli = tmp_path / "cli.nc"
    subprocess.run([cli, "run", str(reversal), "-q", "-o", str(by_cli)], check=True)
    with dunes.Model(reversal, output=tmp_path / "py.nc") as m:
        m.update_until(2.5)
        m.update_until(5.0)
    with dunes.open_run(tmp_path / "py.nc") as py, dunes.open_run(by_cli) as run:
        np.testing.assert_array_equal(py["h"].values, run["h"].values)
        np.testing.assert_array_equal(py["phase"].values, run["phase"].values)
        assert py["time"].values[-1] == 5.0


def test_finalize_mid_run_ends_the_file_as_a_stopped_run_does(reversal, tmp_path):
    with dunes.Model(reversal, output=tmp_path / "cut.nc") as m:
        m.update_until(1.25)
    with dunes.open_run(tmp_path / "cut.nc") as ds:
        assert ds["time"].values[-1] == 1.25  # the final record of the state it ended at
    with pytest.raises(dunes.SceneError, match="output = .*cut.nc.*exists"):
        dunes.Model(reversal, output=tmp_path / "cut.nc")  # not replaced without overwrite
    dunes.Model(reversal, output=tmp_path / "cut.nc", overwrite=True).finalize()


def test_the_diagnostics_floor_and_slope(reversal):
    m = dunes.Model(reversal, set={"grid.nx": 64})
    m.update_until(1.0)
    d = m.diagnostics
    assert 0.9 < d["time"] <= 1.0  # the run's last diagnostics sample
    assert d["dune_length"] > d["stoss_length"] > 0.0 and not d["steady"]
    for name in ("crest_height", "dune_length", "stoss_length", "crest_position", "t_c"):
        assert dunes.find_field(name) is not None  # the keys are the field table's names
    floor = m.h_floor
    assert floor.shape == (64,) and not floor.flags.writeable
    assert (m.get_value("h") >= floor).all()
    slope = m.get_value("slope_angle")  # degree, of the current bed
    assert slope.shape == (64,) and np.abs(slope).max() < 35.0 and np.abs(slope).max() > 0.0


def test_a_model_without_a_schedule_measures_its_bed_and_writes_no_run(heap_scene, tmp_path):
    m = dunes.Model(heap_scene)
    d = m.diagnostics
    assert d["phase"] == 0 and not d["steady"] and not m.finished
    assert d["crest_height"] == pytest.approx(0.02, rel=0.1)  # the heap's initial.height
    with pytest.raises(dunes.SceneError, match="schedule"):
        dunes.Model(heap_scene, output=tmp_path / "x.nc")
