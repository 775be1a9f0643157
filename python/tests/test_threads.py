"""Updates release the GIL, so that other threads run meanwhile, and look for signals: Ctrl-C
(SIGINT) ends a long update_until within a bounded time, at the last whole step. Threads within
a model's steps (set_threads) leave its bed the same, bit for bit."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import dunes


def seconds_long(make_scene, seconds):
    """A model and a time that its update_until takes about `seconds` s of wall time to reach."""
    scene = make_scene("long.toml", "[time]\nduration = 1.0e6\n")
    probe = dunes.Model(scene, set={"grid.nx": 512})
    start = time.monotonic()
    probe.update_until(0.5)
    rate = 0.5 / max(time.monotonic() - start, 1e-3)  # simulated s per wall s
    return scene, seconds * rate


def test_another_thread_runs_while_the_model_updates(make_scene):
    scene, target = seconds_long(make_scene, 1.0)
    m = dunes.Model(scene, set={"grid.nx": 512})
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    thread = threading.Thread(target=ticker)
    thread.start()
    start = time.monotonic()
    try:
        m.update_until(target)
    finally:
        elapsed = time.monotonic() - start
        done.set()
        thread.join()
    assert m.time == target
    during = [t for t in ticks if start < t < start + elapsed]
    assert len(during) > 0.3 * elapsed / 0.01, (len(during), elapsed)


def test_sigint_ends_a_long_update_at_a_whole_step(make_scene):
    scene, target = seconds_long(make_scene, 20.0)
    m = dunes.Model(scene, set={"grid.nx": 512})
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        m.update_until(target)
    elapsed = time.monotonic() - start
    timer.join()
    assert elapsed < 3.0, elapsed  # the 20 s update stopped soon after the signal
    assert 0.0 < m.time < target
    # The state is that of whole steps: the same as the steps taken one by one to that time.
    again = dunes.Model(scene, set={"grid.nx": 512})
    while again.time < m.time:
        again.update()
    assert again.time == m.time
    np.testing.assert_array_equal(again.get_value("h"), m.get_value("h"))
    m.update_until(m.time + 0.01)  # and it goes on from there


def test_another_thread_cannot_use_the_model_while_it_updates(make_scene):
    scene, target = seconds_long(make_scene, 1.0)
    m = dunes.Model(scene, set={"grid.nx": 512})
    errors = []

    def meddle():
        time.sleep(0.2)
        try:
            m.set_value("u_star", 0.09)
        except RuntimeError as e:
            errors.append(str(e))

    thread = threading.Thread(target=meddle)
    thread.start()
    m.update_until(target)
    thread.join()
    assert errors and "updating in another thread" in errors[0]


def test_a_model_on_two_threads_steps_to_the_same_bits_as_on_one(make_scene):
    scene = make_scene("sliced.toml", "[slices]\nny = 8\nwidth = 0.1\n[time]\nduration = 10.0\n")
    beds = []
    try:
        for n in (1, 2):
            dunes.set_threads(n)
            assert dunes.threads() == n
            m = dunes.Model(scene)
            m.update_until(0.5)
            beds.append(np.array(m.get_value("bed_elevation")))
    finally:
        dunes.set_threads(1)
    assert beds[0].tobytes() == beds[1].tobytes()


@pytest.mark.parametrize("bad", [0, -1, 257])
def test_a_thread_count_outside_its_range_is_refused(bad):
    with pytest.raises(ValueError, match="set_threads"):
        dunes.set_threads(bad)
    assert dunes.threads() == 1
