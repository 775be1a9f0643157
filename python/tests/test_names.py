"""Names: each variable answers to its CSDMS name, its netCDF name and its alias, all from the
field table; any other name raises an error that lists the valid ones."""

import numpy as np
import pytest

import dunes


def test_every_name_of_a_variable_reaches_the_same_storage(heap_scene):
    m = dunes.Model(heap_scene)
    for short, (csdms, alias, units, role) in dunes.variable_names().items():
        assert m.bmi_name(short) == m.bmi_name(alias) == m.bmi_name(csdms) == csdms
        assert m.units(alias) == units
        assert role in ("output", "input_output")
    assert set(csdms for csdms, *_ in dunes.variable_names().values()) == set(
        m.bmi.get_output_var_names()
    )


def test_other_names_reach_the_same_storage_and_are_not_listed(heap_scene):
    m = dunes.Model(heap_scene)
    assert np.shares_memory(m.get_value("topographic__elevation"), m.get_value("h"))  # Landlab's
    m.set_value("shear_velocity", 0.04)  # the earlier names of the shear speed
    assert m.get_value("bed_surface_flow__shear_velocity") == 0.04
    assert m.get_value("bed_surface_flow__shear_speed") == 0.04
    assert m.bmi.get_value_ptr("topographic__elevation").size == 64  # the BMI takes CSDMS forms
    listed = m.bmi.get_output_var_names()
    assert "topographic__elevation" not in listed and "bed_surface_flow__shear_speed" in listed
    assert dunes.find_field("u_star")["other_names"] == [
        "bed_surface_flow__shear_velocity",
        "shear_velocity",
    ]


def test_the_names_are_unambiguous():
    seen = {}
    for f in dunes.fields():
        for name in (f["name"], f["csdms_name"], f["alias"], *f["other_names"]):
            if name:
                assert seen.setdefault(name, f["name"]) == f["name"], name


def test_unknown_names_raise_with_the_valid_names(heap_scene):
    m = dunes.Model(heap_scene)
    for use in (lambda: m.get_value("bed_height"), lambda: m.set_value("ustar", 0.1)):
        with pytest.raises(dunes.UnknownVariableError) as err:
            use()
        message = str(err.value)
        assert "no variable named" in message
        for name in ("bed_elevation", "h", "bed_surface__elevation", "shear_speed"):
            assert name in message
    with pytest.raises(KeyError):  # an UnknownVariableError is a KeyError
        m.get_value("sand_volume")  # a field of the output, not of the BMI


def test_the_bmi_itself_takes_only_csdms_names(heap_scene):
    b = dunes.Model(heap_scene).bmi
    with pytest.raises(ValueError, match="no variable named 'bed_elevation'.*bed_surface__elevation"):
        b.get_var_units("bed_elevation")
