"""Control: initialize, update, update_until, finalize; scenes the BMI refuses; two models."""

import numpy as np
import pytest

import dunes


def test_update_takes_the_announced_step(heap_scene):
    m = dunes.Model(heap_scene)
    assert m.time == 0.0 and m.end_time == 20.0
    step = m.time_step
    assert step > 0.0
    m.update()
    assert m.time == step


def test_update_until_lands_exactly(heap_scene):
    m = dunes.Model(heap_scene)
    m.update_until(1.2345)
    assert m.time == 1.2345
    with pytest.raises(ValueError, match="at or after the current time"):
        m.update_until(1.0)


def test_overrides_and_effective_parameters(heap_scene):
    m = dunes.Model(heap_scene, set={"grid.nx": 32, "flow.u_star": 0.08, "shear.bubble": False})
    assert m.get_value("h").shape == (32,)
    assert m.parameters["grid.nx"] == 32
    assert m.parameters["flow.u_star"] == 0.08
    assert m.parameters["shear.bubble"] is False
    assert m.parameters["flow.fluid"] == "water"
    assert m.get_value("u_star") == 0.08


def test_a_bed_written_through_the_view_below_the_floor_is_refused_at_the_next_update(
    heap_scene,
):
    m = dunes.Model(heap_scene)
    m.update_until(0.5)
    h = m.get_value("h")
    kept = h[7]
    h[7] = m.h_floor[7] - 1.0
    for update in (m.update, lambda: m.update_until(1.0)):
        with pytest.raises(ValueError, match=r"cell 7.*below the non-erodible floor"):
            update()
    assert m.time == 0.5  # nothing was stepped
    h[7] = kept
    m.update_until(1.0)
    assert m.time == 1.0 and (m.get_value("h") >= m.h_floor).all()


def test_an_override_holding_any_text_reads_back_as_given(heap_scene):
    # A quote in a text value once made the effective parameters unreadable (TOMLDecodeError).
    m = dunes.Model(heap_scene, set={"output.file": 'odd"name.nc', "diagnostics.every": 0.25})
    assert m.parameters["output.file"] == 'odd"name.nc'
    assert m.parameters["diagnostics.every"] == 0.25


def test_bad_scenes_raise_scene_errors(tmp_path, heap_scene):
    with pytest.raises(dunes.SceneError, match="no_such.toml"):
        dunes.Model(tmp_path / "no_such.toml")
    with pytest.raises(dunes.SceneError, match=r"grid\.nx"):
        dunes.Model(heap_scene, set={"grid.nx": 2})


def test_finalize_ends_the_model_but_not_its_views(heap_scene):
    m = dunes.Model(heap_scene)
    m.update_until(1.0)
    h = m.get_value("h")
    last = h.copy()
    m.finalize()
    with pytest.raises(RuntimeError, match="not initialized"):
        m.update()
    with pytest.raises(RuntimeError, match="not initialized"):
        m.get_value("h")
    np.testing.assert_array_equal(h, last)  # the view still holds the last bed


def test_context_manager_finalizes(heap_scene):
    with dunes.Model(heap_scene) as m:
        m.update()
    with pytest.raises(RuntimeError, match="not initialized"):
        m.bmi.get_current_time()


def test_two_models_are_independent(heap_scene):
    a = dunes.Model(heap_scene)
    b = dunes.Model(heap_scene)
    b.set_value("flow_direction", -1)
    a.update_until(2.0)
    b.update_until(2.0)
    assert not np.shares_memory(a.get_value("h"), b.get_value("h"))
    assert a.get_value("flow_direction") == 1
    # The reversed flow carries the sand the other way.
    assert a.get_value("q").sum() > 0.0 > b.get_value("q").sum()
    assert not np.array_equal(a.get_value("h"), b.get_value("h"))
