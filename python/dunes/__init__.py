"""dunes: continuum sand-dune morphodynamics (minimal model) from Python.

    import dunes
    m = dunes.Model("scene.toml")          # a scene without [[flow.phase]]: Python sets the flow
    m.update_until(60.0)                   # s (Ctrl-C interrupts it at a whole step)
    h = m.get_value("bed_elevation")       # NumPy view of the bed (m), no copy
    m.set_value("u_star", 0.08)            # m/s; "flow_direction": +1, -1 or 0
    m.diagnostics["crest_height"]          # Z (m), L, L_stoss, crest, t_c, phase, steady
    r = dunes.Model("configs/flume/case_c.toml", output="c.nc")  # follows its schedule
    ds = dunes.open_run("out.nc")          # the xarray Dataset of a `dunes run` output
    dunes.set_threads(2)                   # threads within each step: the same bits, faster

``dunes.Bmi`` is the Basic Model Interface 2.0 itself (CSDMS names, NumPy buffers).
"""

from ._dunes import (Bmi, FileError, NotEnoughMemory, NumericalError, SceneError, fields,
                     find_field, set_threads, threads, version)
from .model import Model, UnknownVariableError, variable_names
from .output import open_run

__all__ = [
    "Bmi",
    "FileError",
    "Model",
    "NotEnoughMemory",
    "NumericalError",
    "SceneError",
    "UnknownVariableError",
    "fields",
    "find_field",
    "open_run",
    "set_threads",
    "threads",
    "variable_names",
    "version",
]
