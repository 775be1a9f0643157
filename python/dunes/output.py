"""The netCDF output of a dunes run as an xarray Dataset."""

import os
import shutil
import tempfile

import xarray as xr


def open_run(path, still_writing=False):
    """The xarray Dataset of a run's output file (time in seconds since the run began).

    ``still_writing=True`` reads a file that a run is still writing. HDF5 locks such a file, and
    its switch HDF5_USE_FILE_LOCKING=FALSE works only if set before HDF5's first use in the
    process; so this reads a snapshot instead: a byte copy of the file, loaded into memory. A
    record being written at that moment may be missing or make the read fail; read again.
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"dunes.open_run: no such file: {path}")
    if not still_writing:
        return _checked(xr.open_dataset(path, decode_times=False), path)
    with tempfile.TemporaryDirectory() as tmp:
        snapshot = os.path.join(tmp, os.path.basename(path))
        shutil.copyfile(path, snapshot)
        with xr.open_dataset(snapshot, decode_times=False) as ds:
            return _checked(ds.load(), path)


def _checked(ds, path):
    if "h" not in ds or "time" not in ds["h"].dims:
        ds.close()
        raise ValueError(f"dunes.open_run: {path} is not a dunes output (no h(time, x))")
    return ds
