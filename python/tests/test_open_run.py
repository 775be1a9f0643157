"""open_run: the output of a short `dunes run` as an xarray Dataset. A run that samples its
diagnostics only at its records takes the steps of the BMI stepped to the record times, so the
beds agree to the last bit (the transforms are planned the same way in every process)."""

import subprocess
import time

import numpy as np
import pytest
import xarray as xr

import dunes


@pytest.fixture
def run_output(tmp_path, heap_scene, cli):
    out = tmp_path / "heap.nc"
    subprocess.run(
        [cli, "run", str(heap_scene), "-q", "-o", str(out), "--set", "time.duration=3.0",
         "--set", "output.every=1.0", "--set", "diagnostics.every=1.0"],
        check=True, stdout=subprocess.DEVNULL,
    )
    return out


def test_open_run_reads_the_fields_and_metadata(run_output):
    ds = dunes.open_run(run_output)
    assert ds["h"].dims == ("time", "x") and ds.sizes["x"] == 64
    np.testing.assert_allclose(ds["time"], [0.0, 1.0, 2.0, 3.0])  # seconds, not dates
    assert ds["tau"].attrs["units"] == "Pa"
    assert ds["q"].dims == ("time", "x_face")
    assert ds.attrs["param_grid_nx"] == 64
    ds.close()


def test_the_output_is_the_bmi_run(run_output, heap_scene):
    ds = dunes.open_run(run_output, still_writing=True)
    m = dunes.Model(heap_scene)
    for k, t in enumerate(ds["time"].values):
        m.update_until(t)
        np.testing.assert_array_equal(m.get_value("h"), ds["h"][k])


def test_open_run_refuses_what_is_not_a_run(tmp_path, heap_scene):
    with pytest.raises(FileNotFoundError, match="no such file"):
        dunes.open_run(tmp_path / "none.nc")
    other = tmp_path / "other.nc"
    xr.Dataset({"a": ("n", [1.0])}).to_netcdf(other)
    with pytest.raises(ValueError, match="not a dunes output"):
        dunes.open_run(other)


def test_open_run_reads_a_file_a_run_is_still_writing(tmp_path, make_scene, cli):
    # A long run writing a record about every second of wall time: read it while it runs,
    # then stop it (SIGTERM ends it cleanly) and find every record read before in the file.
    scene = make_scene(
        "long.toml",
        "[time]\nduration = 1.0e6\n[output]\nevery = 200.0\n[diagnostics]\nevery = 200.0\n",
    )
    out = tmp_path / "long.nc"
    run = subprocess.Popen([cli, "run", str(scene), "-q", "-o", str(out)],
                           stdout=subprocess.DEVNULL)
    try:
        records, deadline = 0, time.monotonic() + 60.0
        while records < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
            try:
                records = dunes.open_run(out, still_writing=True).sizes["time"]
            except (OSError, RuntimeError, ValueError):
                pass  # no file yet, or a record was being written: read again
        assert records >= 2 and run.poll() is None  # read while the run was writing
    finally:
        run.terminate()
        status = run.wait()
    assert status == 128 + 15
    assert dunes.open_run(out).sizes["time"] >= records
