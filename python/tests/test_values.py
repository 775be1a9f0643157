"""Values: fields as views of the model's storage (no copies), read-only outputs, and the inputs
(bed, u_star, flow_direction) set through the BMI with its checks."""

import numpy as np
import pytest

import dunes

BED = "bed_surface__elevation"
STRESS = "bed_surface_flow__shear_stress"


def bmi_copy(m, name):
    """The BMI's copying getter, independent of the views."""
    return m.bmi.get_value(name, np.empty(m.bmi.get_grid_size(m.bmi.get_var_grid(name))))


def test_fields_are_views_that_follow_the_model(heap_scene):
    m = dunes.Model(heap_scene)
    h, tau = m.get_value("h"), m.get_value("tau")
    assert np.shares_memory(h, m.get_value("bed_elevation"))
    assert np.shares_memory(h, m.bmi.get_value_ptr(BED))
    before = h.copy()
    m.update_until(2.0)
    assert not np.array_equal(h, before)  # the same array, now holding the new bed
    np.testing.assert_array_equal(h, bmi_copy(m, BED))
    np.testing.assert_array_equal(tau, bmi_copy(m, STRESS))


def test_shapes_follow_the_grids(heap_scene):
    m = dunes.Model(heap_scene)
    assert m.get_value("h").shape == (64,)
    assert m.get_value("q").shape == (65,)  # the x-faces
    assert m.bmi.get_value_ptr(BED).shape == (1, 64)  # BMI: [ny, nx]
    np.testing.assert_allclose(m.x, (np.arange(64) + 0.5) * 0.4 / 64)
    np.testing.assert_allclose(m.x_face, np.arange(65) * 0.4 / 64)
    sliced = dunes.Model(heap_scene, set={"slices.ny": 4})
    assert sliced.get_value("h").shape == (4, 64)
    assert sliced.get_value("q").shape == (4, 65)


def test_outputs_are_read_only_and_the_bed_is_writable(heap_scene):
    m = dunes.Model(heap_scene)
    for name in ("tau", "q", "h_flow"):
        with pytest.raises(ValueError, match="read-only"):
            m.get_value(name)[0] = 1.0
    h = m.get_value("h")
    h[5] += 1e-4
    assert bmi_copy(m, BED)[5] == h[5]


def test_set_value_of_the_bed_is_checked(heap_scene):
    m = dunes.Model(heap_scene)
    flat = np.full(64, 0.01)
    m.set_value("bed_elevation", flat)
    np.testing.assert_array_equal(m.get_value("h"), flat)
    np.testing.assert_allclose(m.get_value("tau"), 1000.0 * 0.103**2)  # rho u*^2 on a flat bed
    with pytest.raises(ValueError, match="non-erodible floor"):
        m.set_value("h", np.full(64, -1.0))
    with pytest.raises(ValueError, match="64"):
        m.set_value("h", np.zeros(10))
    with pytest.raises(ValueError, match="output and cannot be set"):
        m.set_value("tau", np.zeros(64))


def test_stress_scales_with_the_shear_velocity_squared(heap_scene):
    # tau = rho u*^2 (1 + tau_hat1), tau_hat1 from the topography alone (physics.md §2.1).
    m = dunes.Model(heap_scene)
    tau = m.get_value("tau")
    before = tau.copy()
    m.set_value("u_star", 0.05)
    assert m.get_value("shear_velocity") == 0.05
    np.testing.assert_allclose(tau, before * (0.05 / 0.103) ** 2, rtol=1e-12)


def test_flow_direction_reverses_and_stops_the_flux(heap_scene):
    m = dunes.Model(heap_scene)
    assert m.get_value("q").sum() > 0.0
    m.set_value("flow_direction", -1)
    assert m.get_value("direction") == -1
    assert isinstance(m.get_value("direction"), int)
    assert m.get_value("q").sum() < 0.0
    m.set_value("flow_direction", 0)
    assert not m.get_value("q").any()


def test_bad_flow_values_are_refused_with_the_allowed_range(heap_scene):
    m = dunes.Model(heap_scene)
    with pytest.raises(ValueError, match=r"flow\.u_star"):
        m.set_value("u_star", -0.1)
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        m.set_value("flow_direction", 2)
    with pytest.raises(ValueError, match="whole number"):
        m.set_value("flow_direction", 0.5)
    assert m.get_value("u_star") == 0.103 and m.get_value("flow_direction") == 1


def test_bmi_getters_and_setters_with_numpy_buffers(heap_scene):
    b = dunes.Model(heap_scene).bmi
    direction = "bed_surface_flow__x_direction_sign"
    assert b.get_var_type(direction) == "int" and b.get_var_itemsize(direction) == 4
    assert b.get_value(direction, np.zeros(1, dtype=np.int64))[0] == 1
    with pytest.raises(ValueError, match="dest holds 0 elements"):
        b.get_value(BED, np.empty(0))
    b.set_value_at_indices(BED, np.array([3, 40]), np.array([0.004, 0.005]))
    got = b.get_value_at_indices(BED, np.empty(2), np.array([3, 40], dtype=np.int32))
    np.testing.assert_array_equal(got, [0.004, 0.005])
    with pytest.raises(IndexError, match=r"index 64 .* outside \[0, 64\)"):
        b.get_value_at_indices(BED, np.empty(1), [64])
    with pytest.raises(ValueError, match="scalar"):
        b.get_value_ptr("bed_surface_flow__shear_speed")


def test_bmi_information_and_grids(heap_scene):
    b = dunes.Model(heap_scene, set={"slices.ny": 2}).bmi
    assert b.get_component_name() == "dunes"
    assert b.get_input_item_count() == 3 and b.get_output_item_count() == 7
    assert BED in b.get_input_var_names()
    assert b.get_var_units(STRESS) == "Pa" and b.get_var_location(STRESS) == "node"
    assert b.get_var_nbytes(BED) == 2 * 64 * 8
    assert b.get_time_units() == "s" and b.get_start_time() == 0.0
    assert b.get_grid_type(0) == "uniform_rectilinear" and b.get_grid_type(2) == "scalar"
    assert b.get_grid_rank(0) == 2 and b.get_grid_size(1) == 2 * 65
    assert list(b.get_grid_shape(1, np.empty(2, dtype=np.int32))) == [2, 65]
    np.testing.assert_allclose(b.get_grid_spacing(0, np.empty(2)), [0.05, 0.4 / 64])
    np.testing.assert_allclose(b.get_grid_origin(1, np.empty(2)), [0.025, 0.0])
    with pytest.raises(RuntimeError, match="not used by the grids"):
        b.get_grid_face_nodes(0, np.empty(1, dtype=np.int32))


def test_bmi_refuses_numbers_outside_the_int_range(heap_scene):
    b = dunes.Model(heap_scene).bmi
    with pytest.raises(ValueError, match="int range"):
        b.set_value("bed_surface_flow__x_direction_sign", np.array([1e20]))
    with pytest.raises(IndexError, match="int range"):
        b.get_value_at_indices(BED, np.empty(1), np.array([2**40]))
