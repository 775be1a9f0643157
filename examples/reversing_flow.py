#!/usr/bin/python3
"""A flow that reverses every few t_c, driven from Python through the BMI.

A triangular heap of the flume's glass beads lies on a 2D water ring. The scene has no
[[flow.phase]] schedule: this script is the flow's driver. It steps the model with
dunes.Model.update_until and, every EVERY_TC time scales, flips the flow direction through the
BMI input flow_direction (bed_surface_flow__x_direction_sign). The time scale is the reference
study's t_c = L s (s - 1) g d / (u*^2 - u_th^2)^(3/2) (physics.md §8.1), with L the dune's
current length, measured again at each reversal. The bed comes back as a NumPy view of the
model's storage, so sampling it costs no copy.

It prints, per phase, t_c, the crest height and the crest's displacement, then the relative
change of the sand volume; and draws the profile at the end of each phase and the crest position
against time in t_c.

Usage (the Python package of a build on PYTHONPATH):
    PYTHONPATH=build/release/python /usr/bin/python3 examples/reversing_flow.py \\
        [--nx 256] [--phases 4] [--every-tc 2] [--out reversing_flow]
"""

import argparse
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dunes  # noqa: E402

GRAVITY = 9.81  # m/s^2, as in the model

SCENE = """
[grid]
nx = {nx}
length = 1.0
[flow]
u_star = 0.103
[initial]
shape = "heap"
height = 0.03
length = 0.2
centre = 0.5
[time]
duration = 1.0e6
"""


def time_scale(m, length):
    """t_c (s) of a dune of `length` (m) under the current flow (physics.md §8.1)."""
    p = m.parameters
    s = p["grains.density"] / p["flow.density"]
    d = p["grains.diameter"]
    excess = m.get_value("u_star") ** 2 - p["flow.u_threshold_tc"] ** 2
    return length * s * (s - 1.0) * GRAVITY * d / excess**1.5


def dune_length(m, h):
    """Length (m) of the bed standing more than one grain diameter above its lowest point."""
    dx = m.x[1] - m.x[0]
    return np.count_nonzero(h - h.min() > m.parameters["grains.diameter"]) * dx


def unwrapped(positions, ring):
    """Positions on a ring of length `ring` (m) made continuous: each step the shortest way."""
    return np.unwrap(2.0 * np.pi * np.asarray(positions) / ring) * ring / (2.0 * np.pi)


def crest(m, h):
    return m.x[int(np.argmax(h))], float(h.max())


def drive(nx, phases, every_tc, samples_per_tc=8):
    """Runs the reversing flow; returns the samples and one summary row per phase."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "heap.toml")
        with open(path, "w") as f:
            f.write(SCENE.format(nx=nx))
        m = dunes.Model(path)
    h = m.get_value("bed_elevation")  # a view: it follows the model
    dx, ring = m.x[1] - m.x[0], m.parameters["grid.length"]
    volume0 = h.sum() * dx
    crests, in_tc = [crest(m, h)[0]], [0.0]  # crest positions (m) against time (t_c)
    profiles, rows = [], []
    t_start, tc_elapsed = 0.0, 0.0
    for phase in range(phases):
        direction = 1 if phase % 2 == 0 else -1
        m.set_value("flow_direction", direction)
        t_c = time_scale(m, dune_length(m, h))
        start = len(crests) - 1
        samples = max(1, int(round(every_tc * samples_per_tc)))
        for k in range(1, samples + 1):
            m.update_until(t_start + k * every_tc * t_c / samples)
            crests.append(crest(m, h)[0])
            in_tc.append(tc_elapsed + k * every_tc / samples)
        _, height = crest(m, h)
        track = unwrapped(crests, ring)
        shift = track[-1] - track[start]
        rows.append((phase + 1, direction, t_c, m.time - t_start, height, shift))
        profiles.append((m.time, h.copy()))
        t_start, tc_elapsed = m.time, tc_elapsed + every_tc
    mass_change = (h.sum() * dx - volume0) / volume0
    return {
        "x": m.x.copy(),
        "in_tc": np.asarray(in_tc),
        "crest": unwrapped(crests, ring),
        "profiles": profiles,
        "rows": rows,
        "mass_change": mass_change,
    }


def draw(result, prefix):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), constrained_layout=True)
    for (t, h), row in zip(result["profiles"], result["rows"]):
        top.plot(result["x"], 1e3 * h, label=f"end of phase {row[0]} ({'+x' if row[1] > 0 else '-x'})")
    top.set_xlabel("x (m)")
    top.set_ylabel("h (mm)")
    top.legend(fontsize="small")
    bottom.plot(result["in_tc"], result["crest"], ".-")
    bottom.set_xlabel("time (t_c of each phase, summed)")
    bottom.set_ylabel("crest position (m, unwrapped)")
    out = prefix + ".png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--nx", type=int, default=256, help="cells on the 1 m ring")
    parser.add_argument("--phases", type=int, default=4, help="flow phases (reversals + 1)")
    parser.add_argument("--every-tc", type=float, default=2.0, help="phase length in t_c")
    parser.add_argument("--out", default="reversing_flow", help="figure prefix")
    args = parser.parse_args(argv)
    if args.nx < 8 or args.phases < 1 or not args.every_tc > 0.0:
        print("reversing_flow: needs --nx >= 8, --phases >= 1, --every-tc > 0", file=sys.stderr)
        return 2
    result = drive(args.nx, args.phases, args.every_tc)
    print("phase  flow  t_c(s)   duration(s)  crest height(mm)  crest shift(mm)")
    for phase, direction, t_c, duration, height, shift in result["rows"]:
        print(f"{phase:<6} {'+x' if direction > 0 else '-x':<5} {t_c:<8.3f} {duration:<12.3f} "
              f"{1e3 * height:<17.3f} {1e3 * shift:+.3f}")
    print(f"relative change of the sand volume: {result['mass_change']:.2e}")
    print(f"figure: {draw(result, args.out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
