#!/usr/bin/python3
"""The CI-sized validation: the six heap cases a-f (each developed, stopped and reversed) and
two reversals from a developed dune (g, i) at a coarser resolution, with four checks:

  1. t_c: the formula of physics.md §8.1 against the study's values, and every run's t_c equal
     to that formula at the run's own L_eq (an independent check of the model's function);
  2. the collapse: the coefficient of variation of T_dev/t_c across a-f, and of T_rev/t_c
     across the eight reversals, below tolerances;
  3. regression: T_dev/t_c and T_rev/t_c within a tolerance of the reference resolution's values
     stored in validation/reference/flume_nx4096.csv;
  4. mass conservation of every run.

The tolerances and why they are what they are: validation/README.md. Exit status 1 if a check
fails. About 1 minute of CPU (ctest entry `validation_flume_ci`).

Usage: /usr/bin/python3 validation/ci_subset.py [--dunes PATH] [--out DIR] [-j 2]
           [--set section.key=value ...]
--set passes overrides to every run (the same checks for another integrator, for instance).
"""
import argparse
import collections
import math
import os
import resource
import sys

import flume

CI_NX = 2048  # dx = 2.93 mm = L_sat / 4.3
HEAPS = flume.HEAP_CASES
REVERSALS = "gi"  # the lowest and the highest u*
REFERENCE_TABLE = os.path.join(flume.ROOT, "validation", "reference", "flume_nx4096.csv")
# s, diagnostics.every of the reference table's runs (0.1 s then; now T is interpolated between
# samples t_c / 1000 apart by default): T of the reference is known to this step
DIAGNOSTIC_SAMPLE_S = 0.1

# Tolerances (validation/README.md explains each from the campaign's numbers).
TC_STUDY_ROUNDING_S = 0.5  # the study gives t_c in whole seconds
TC_IMPLIED_LENGTH_M = 0.001  # the implied L_eq quoted to the millimetre
TC_MODEL_REL = 1e-9  # the model's t_c against the same formula: round-off only
CV_T_DEV_MAX = 0.48
CV_T_REV_MAX = 0.44
REGRESSION_REL = 0.03
MASS_ERROR_MAX = 1e-12  # physics.md §11 V5

# The study's t_c (flume_cases.csv) and what they imply: the h dune measured at reversal
# (L = 0.499 m at u* = 0.077 m/s) and the L_eq implied by t_c = 180, 179, 47, 18 s.
STUDY_TC = [(0.499, 0.077, 47.0)]
STUDY_IMPLIED_L_EQ = [(180.0, 0.050, 0.516), (179.0, 0.050, 0.513), (47.0, 0.077, 0.501),
                      (18.0, 0.103, 0.462)]

Check = collections.namedtuple("Check", "name value tolerance passed")


def check_max(name, value, tolerance):
    return Check(name, value, tolerance, math.isfinite(value) and value <= tolerance)


def tc_checks(rows):
    out = [check_max(f"t_c({L} m, {u} m/s) - study {tc:.0f} s (s)",
                     abs(flume.flume_tc(L, u) - tc), TC_STUDY_ROUNDING_S) for L, u, tc in STUDY_TC]
    out += [check_max(f"L_eq implied by the study's {tc:.0f} s at {u} m/s - {L} m (m)",
                      abs(tc / flume.flume_tc(1.0, u) - L), TC_IMPLIED_LENGTH_M)
            for tc, u, L in STUDY_IMPLIED_L_EQ]
    out.append(check_max("max |model t_c / formula - 1| over the runs",
                         max(abs(r["t_c_recomputed_rel_diff"]) for r in rows.values()),
                         TC_MODEL_REL))
    return out


def reversal_times(rows):
    return [rows[c]["T_rev_over_tc"] for c in HEAPS + REVERSALS if c in rows]


def regression_tolerance(reference_value, t_c):
    """Allowed |CI - reference| of T/t_c: a relative part for the resolution, plus one diagnostic
    sample on either run (T is a sampled time)."""
    return REGRESSION_REL * reference_value + 2 * DIAGNOSTIC_SAMPLE_S / t_c


def regression_checks(rows, reference):
    out = []
    for case, row in rows.items():
        for key, t_c_key in [("T_dev_over_tc", "t_c_s"), ("T_rev_over_tc", "t_c_rev_s")]:
            ref = reference.get(case, {}).get(key, math.nan)
            if math.isfinite(row.get(key, math.nan)) and math.isfinite(ref):
                out.append(check_max(f"{case} |{key.replace('_over_tc', '/t_c')} - reference|",
                                     abs(row[key] - ref), regression_tolerance(ref, row[t_c_key])))
    return out


def checks(rows, reference):
    """Every check of the subset on the summary rows of the runs (case -> row)."""
    out = tc_checks(rows)
    out.append(check_max(f"CV of T_dev/t_c over {HEAPS}",
                         flume.coefficient_of_variation([rows[c]["T_dev_over_tc"] for c in HEAPS]),
                         CV_T_DEV_MAX))
    out.append(check_max(f"CV of T_rev/t_c over {HEAPS + REVERSALS}",
                         flume.coefficient_of_variation(reversal_times(rows)), CV_T_REV_MAX))
    out += regression_checks(rows, reference)
    for case, row in rows.items():
        out.append(check_max(f"{case} mass error", row["mass_error"], MASS_ERROR_MAX))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dunes", default=flume.DEFAULT_DUNES, help="the dunes executable")
    ap.add_argument("--out", default=os.path.join(flume.ROOT, "out", f"flume_ci_nx{CI_NX}"))
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="an override for every run (repeatable)")
    args = ap.parse_args()
    overrides = tuple(args.set)
    rows = flume.run_campaign(HEAPS + REVERSALS, CI_NX, args.out, args.j, args.dunes,
                              (lambda case: overrides) if overrides else None)
    flume.write_table(rows, os.path.join(args.out, "summary.csv"))
    results = checks(rows, flume.read_table(REFERENCE_TABLE))
    for c in results:
        verdict = "ok  " if c.passed else "FAIL"
        print(f"{verdict} {c.name}: {c.value:.4g} (tolerance {c.tolerance:.4g})")
    failed = [c for c in results if not c.passed]
    cpu = resource.getrusage(resource.RUSAGE_CHILDREN)
    print(f"ci_subset: {len(results) - len(failed)} of {len(results)} checks pass; the runs "
          f"took {cpu.ru_utime + cpu.ru_stime:.0f} s of CPU, "
          f"{sum(r['wall_s'] for r in rows.values()):.0f} s of wall time summed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
