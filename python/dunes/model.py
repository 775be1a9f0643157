"""A dune model driven from Python: the BMI of the extension with names, shapes and types made easy.

Variables may be named by their CSDMS Standard Name (the BMI's), their netCDF name (``h``, ``tau``,
``q``, ...) or their alias (``bed_elevation``, ``shear_stress``, ...): all three come from the one
field table of the C++ code (``include/dunes/app/fields.hpp``), through ``dunes.find_field``.
"""

import os

import numpy as np

from . import _dunes


class UnknownVariableError(KeyError):
    """A name that is no BMI variable of the model; the message lists the valid names."""

    def __str__(self):
        return str(self.args[0])


def variable_names():
    """Every BMI variable: netCDF name -> (CSDMS name, alias, units, role), from the field table."""
    return {
        f["name"]: (f["csdms_name"], f["alias"], f["units"], f["bmi"])
        for f in _dunes.fields()
        if f["bmi"] != "none"
    }


def _override(key, value):
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, str):
        text = value
    else:
        text = repr(value)
    return f"{key}={text}"


class Model:
    """A scene (TOML file) as a model stepped from Python.

    Without a ``[[flow.phase]]`` schedule the driver sets the flow (``u_star``,
    ``flow_direction``); with one the model follows it as ``dunes run`` does (phases, their flows
    and ends, steady phases included) and, given ``output``, writes the run's netCDF file there
    (``overwrite`` replaces an existing one; the file is complete after ``finalize()``).

    ``set`` overrides scene parameters as ``{"section.key": value}``. Arrays come back without
    copies: ``get_value`` of a field is a NumPy view of the model's own storage, shaped ``(nx,)``
    (or ``(nx + 1,)`` on the faces) for a profile and ``(ny, nx)`` for a sliced bed; it follows
    the model as it steps. Output fields are read-only views; the bed is writable, but
    ``set_value`` is the checked way to change it (a write through the view is seen by the
    fields only at the next update, which refuses a bed below the floor with a ValueError).

    Updates release the GIL (other threads run meanwhile) and look for signals every 0.05 s:
    Ctrl-C raises KeyboardInterrupt with the model at its last whole step.
    """

    def __init__(self, scene, set=None, output=None, overwrite=False):
        self.bmi = _dunes.Bmi()
        overrides = [_override(k, v) for k, v in (set or {}).items()]
        output = "" if output is None else os.fspath(output)
        self.bmi.initialize(str(scene), overrides, output, bool(overwrite))
        self.scene = str(scene)
        self.output = output or None
        self.parameters = self.bmi.parameters()

    # Control and time.
    def update(self):
        """One step: of the model's own length (``time_step`` s), or with a schedule at most so
        long (its records, diagnostics samples and phase ends may shorten it)."""
        self.bmi.update()

    def update_until(self, time):
        """Steps to ``time`` (s) exactly; with a schedule, to its end if that comes first."""
        self.bmi.update_until(float(time))

    def finalize(self):
        """Ends the model; with an output, its last record is written and the file closed."""
        self.bmi.finalize()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.finalize()

    @property
    def time(self):
        """Current time (s)."""
        return self.bmi.get_current_time()

    @property
    def end_time(self):
        """The scene's time.duration (s); with a schedule its latest end (steady phases at their
        guards; infinite with a duration_tc phase), and its end once it has ended."""
        return self.bmi.get_end_time()

    @property
    def finished(self):
        """Whether the schedule has ended (never without one)."""
        return self.bmi.diagnostics()["finished"]

    @property
    def diagnostics(self):
        """The dune now, as a dict in SI units: ``crest_height`` (Z, m), ``dune_length`` (L, m),
        ``stoss_length`` (L_stoss, m), ``crest_position`` (m), ``t_c`` (s, physics.md §8.1, from
        the current length), ``found`` (a dune stands out), and for a schedule ``phase`` (from 1;
        0 without one), ``phases``, ``phase_start`` (s), ``steady`` (the phase has reached its
        plateau), ``finished``; ``time`` (s) is that of the measurement: with a schedule, the
        run's last diagnostics sample."""
        return self.bmi.diagnostics()

    @property
    def h_floor(self):
        """The non-erodible floor (m), a read-only view shaped as the bed."""
        return self.bmi.floor().reshape(self._shape(self.bmi_name("h")))

    @property
    def time_step(self):
        """Length of the next update (s)."""
        return self.bmi.get_time_step()

    # Variables.
    def bmi_name(self, name):
        """The CSDMS name (BMI variable) of any of a variable's names."""
        field = _dunes.find_field(name)
        if field is None or field["bmi"] == "none":
            known = "; ".join(
                f"{short} ({alias}, {csdms})"
                for short, (csdms, alias, _, _) in variable_names().items()
            )
            raise UnknownVariableError(
                f"dunes: no variable named {name!r}; the variables are {known}"
            )
        return field["csdms_name"]

    def units(self, name):
        return self.bmi.get_var_units(self.bmi_name(name))

    def _shape(self, csdms):
        shape = self.bmi.get_grid_shape(self.bmi.get_var_grid(csdms), np.empty(2, dtype=int))
        return tuple(int(n) for n in (shape[1:] if shape[0] == 1 else shape))

    def get_value(self, name):
        """A field as a NumPy view of the model's storage, or a scalar input as a number."""
        csdms = self.bmi_name(name)
        if self.bmi.get_var_grid(csdms) == 2:  # the scalar grid of the flow
            value = self.bmi.get_value(csdms, np.empty(1, dtype=self.bmi.get_var_type(csdms)))
            return value.item()
        return self.bmi.get_value_ptr(csdms).reshape(self._shape(csdms))

    def set_value(self, name, value):
        """Sets an input (the bed, ``u_star`` or ``flow_direction``), checked by the model."""
        self.bmi.set_value(self.bmi_name(name), np.ravel(np.asarray(value, dtype=float)))

    # Grid coordinates (m) of the cells and of the x-faces.
    def _axis(self, grid, k):
        shape = self.bmi.get_grid_shape(grid, np.empty(2, dtype=int))
        spacing = self.bmi.get_grid_spacing(grid, np.empty(2))
        origin = self.bmi.get_grid_origin(grid, np.empty(2))
        return origin[k] + spacing[k] * np.arange(shape[k])

    @property
    def x(self):
        """Cell centres along the flow (m)."""
        return self._axis(0, 1)

    @property
    def x_face(self):
        """Cell faces along the flow (m), where the flux ``q`` sits."""
        return self._axis(1, 1)

    @property
    def y(self):
        """Slice centres across the flow (m)."""
        return self._axis(0, 0)
