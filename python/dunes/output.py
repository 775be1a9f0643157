"""The netCDF output of a dunes run as an xarray Dataset."""

import os

import xarray as xr


def open_run(path, still_writing=False):
    """The xarray Dataset of a run's output file (time in seconds since the run began).

    ``still_writing=True`` reads a file that a run is still writing: it sets
    HDF5_USE_FILE_LOCKING=FALSE for this process (HDF5 otherwise refuses a file another process
    has open for writing) and loads the records written so far into memory.
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"dunes.open_run: no such file: {path}")
    if still_writing:
        os.environ["HDF5_USE_FILE_LOCKING"] = "FALSE"
    ds = xr.open_dataset(path, decode_times=False)
    if "h" not in ds or "time" not in ds["h"].dims:
        ds.close()
        raise ValueError(f"dunes.open_run: {path} is not a dunes output (no h(time, x))")
    if still_writing:
        ds.load()
        ds.close()
    return ds
