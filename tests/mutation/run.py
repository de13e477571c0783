"""Mutation check: apply deliberate changes to the modules that compute reported numbers, run the tests.

Each mutation replaces one exact snippet of one source file (it must occur exactly once, so a refactor
that moves the code makes the mutation fail loudly as "stale" instead of silently testing nothing), runs
the tests that guard it, and restores the file. A mutation is *caught* when at least one test fails.

    python tests/mutation/run.py            # every mutation; prints caught/total, exit 1 if any survives
    python tests/mutation/run.py -k lag     # only mutations whose name contains "lag"
    python tests/mutation/run.py --list

Run from the repository root with ``PYTHONPATH=src`` (or an editable install of this tree). The score is
recorded in docs/mutation.md. Not part of CI: a full run takes a few minutes.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src" / "sloshride"


@dataclass(frozen=True)
class Mutation:
    name: str
    path: str  # relative to src/sloshride
    old: str
    new: str
    tests: tuple[str, ...]  # pytest node ids / files, relative to the repository root


KNOWN = ("tests/test_known_answers.py",)
MUTATIONS = (
    # --- the eight of issue 12
    Mutation("worse side taken with min", "stages/ride.py",
             'put("suspension_deflection_rms", metrics.rms(defl).max(axis=0)',
             'put("suspension_deflection_rms", metrics.rms(defl).min(axis=0)', KNOWN),
    Mutation("roll lag sign swapped", "stages/ride.py",
             "h.roll_angle.values[i, j, 0], h.roll_angle.values[i, j, 1], max_lag",
             "h.roll_angle.values[i, j, 1], h.roll_angle.values[i, j, 0], max_lag", KNOWN),
    Mutation("linearity ratio over the full width", "stages/ride.py",
             "(0.5 * h.free_surface_width.values[:, None, None])",
             "(1.0 * h.free_surface_width.values[:, None, None])", KNOWN),
    Mutation("settling from the left wheel's bump", "stages/ride.py",
             'after = spec["right_start"] + spec["length"] / speed',
             'after = spec["left_start"] + spec["length"] / speed', KNOWN),
    Mutation("roll acceleration weighted with Wd", "stages/ride.py",
             'metrics.weighted_rms(roll_acc, dt, "We")', 'metrics.weighted_rms(roll_acc, dt, "Wd")', KNOWN),
    Mutation("relative tyre load over twice the static load", "stages/ride.py",
             "metrics.rms(tyre).max(axis=0) / h.static_tyre_load.values",
             "metrics.rms(tyre).max(axis=0) / (2 * h.static_tyre_load.values)", KNOWN),
    Mutation("Stokes damping prefactor +5 %", "theory/modes.py",
             "return (np.sqrt(nu / (2 * modes.natural_frequency))",
             "return 1.05 * (np.sqrt(nu / (2 * modes.natural_frequency))", ("tests/test_theory.py",)),
    Mutation("drain: no equilibrium shift at segment boundaries", "stages/drain.py",
             "initial[: q_static.size] += q_prev - q_static", "pass", ("tests/test_drain.py",)),
    # --- more of the same kind: one indicator's definition, one side, one weighting, one constant
    Mutation("vertical acceleration weighted with Wd", "stages/ride.py",
             'metrics.weighted_rms(acc, dt, "Wk")', 'metrics.weighted_rms(acc, dt, "Wd")', KNOWN),
    Mutation("VDV unweighted", "stages/ride.py", 'metrics.vdv(acc, dt, "Wk")', "metrics.vdv(acc, dt, None)", KNOWN),
    Mutation("tyre load peak: worse side with min", "stages/ride.py",
             'put("tyre_load_dynamic_peak", metrics.peak(tyre).max(axis=0)',
             'put("tyre_load_dynamic_peak", metrics.peak(tyre).min(axis=0)', KNOWN),
    Mutation("suspension and tyre sides confused", "stages/ride.py",
             "tyre = np.stack([h.tyre_load_dynamic_left.values, h.tyre_load_dynamic_right.values])",
             "tyre = np.stack([h.tyre_load_dynamic_left.values, h.tyre_load_dynamic_left.values])", KNOWN),
    Mutation("slosh change as off/on - 1", "stages/ride.py", 'm[f"{name}_slosh_change"] = (on / off - 1)',
             'm[f"{name}_slosh_change"] = (off / on - 1)', KNOWN),
    Mutation("sweep: static tyre load of both tyres", "stages/sweep.py",
             'out["static_tyre_load_left"].reshape(shape[:3]).transpose(1, 0, 2))',
             '2 * out["static_tyre_load_left"].reshape(shape[:3]).transpose(1, 0, 2))', KNOWN),
    Mutation("rms without the square root", "vehicle/metrics.py",
             "return np.sqrt(np.mean(x**2, axis=axis))", "return np.mean(x**2, axis=axis)",
             ("tests/test_metrics.py",)),
    Mutation("VDV fourth root replaced by square root", "vehicle/metrics.py",
             "np.sum(aw**4, axis=axis)) ** 0.25", "np.sum(aw**4, axis=axis)) ** 0.5", ("tests/test_metrics.py",)),
    Mutation("LTR sign: left minus right", "vehicle/metrics.py", "return (fr - fl) / (fr + fl)",
             "return (fl - fr) / (fr + fl)", ("tests/test_metrics.py",)),
    Mutation("settling band against the first peak only", "vehicle/metrics.py",
             "threshold = band * mag.max(axis=-1, keepdims=True)",
             "threshold = band * mag[..., :1]", ("tests/test_metrics.py",)),
    Mutation("drain window: suspension worse side with min", "stages/drain.py",
             "worse = {k: np.maximum(", "worse = {k: np.minimum(", ("tests/test_known_answers.py",)),
    Mutation("drain window: Wd instead of Wk", "stages/drain.py",
             'metrics.weighted_signal(series["body_acceleration"], dt, "Wk")',
             'metrics.weighted_signal(series["body_acceleration"], dt, "Wd")', ("tests/test_known_answers.py",)),
    Mutation("drain window: fill of the window's first sample", "stages/drain.py",
             ".reshape(n_win, size).mean(axis=1)", ".reshape(n_win, size)[:, 0]", ("tests/test_known_answers.py",)),
    Mutation("findings: LTR off and on swapped", "stages/findings.py",
             'f"{float(ltr.sel(slosh=0)):.2f} -> {float(ltr.sel(slosh=1)):.2f}"',
             'f"{float(ltr.sel(slosh=1)):.2f} -> {float(ltr.sel(slosh=0)):.2f}"', ("tests/test_findings.py::test_halfcar_table_reads_the_indicators_it_names",)),
    Mutation("findings: lag in s printed as ms", "stages/findings.py",
             'f"{round(1e3 * float(q.roll_angle_lag)) + 0:d} ms"', 'f"{round(float(q.roll_angle_lag)) + 0:d} ms"',
             ("tests/test_findings.py::test_halfcar_table_reads_the_indicators_it_names",)),
    Mutation("findings: suspension and tyre columns swapped", "stages/findings.py",
             "_pct(float(q.suspension_deflection_rms_slosh_change)),\n                         _pct(float(q.tyre_load_dynamic_rms_slosh_change)),",
             "_pct(float(q.tyre_load_dynamic_rms_slosh_change)),\n                         _pct(float(q.suspension_deflection_rms_slosh_change)),",
             ("tests/test_findings.py::test_halfcar_table_reads_the_indicators_it_names",)),
    Mutation("findings: drain difference as frozen / window", "stages/findings.py",
             'ds[f"window_{k}"] / ds[f"frozen_{k}"] - 1', 'ds[f"frozen_{k}"] / ds[f"window_{k}"] - 1',
             ("tests/test_findings.py::test_drain_table_is_the_largest_window_difference",)),
    Mutation("findings: frequency from the whole record, step transient included", "stages/findings.py",
             "FREQUENCY_T_START = 1.0", "FREQUENCY_T_START = 0.0",
             ("tests/test_cfd.py::test_committed_step_frequency_is_just_below_linear_theory_at_every_fill",
              "tests/test_findings.py::test_frequency_table_of_a_pure_oscillation")),
    Mutation("theory damping: omega in place of 2 omega", "theory/modes.py",
             "np.sqrt(nu / (2 * modes.natural_frequency))", "np.sqrt(nu / (modes.natural_frequency))",
             ("tests/test_theory.py",)),
)


def run(mutation: Mutation, python: str) -> str:
    path = SRC / mutation.path
    text = path.read_text()
    count = text.count(mutation.old)
    if count != 1:
        return f"stale ({count} matches)"
    path.write_text(text.replace(mutation.old, mutation.new))
    try:
        proc = subprocess.run([python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", *mutation.tests],
                              check=False, cwd=ROOT, capture_output=True, text=True)
    finally:
        path.write_text(text)
    return "caught" if proc.returncode == 1 else ("SURVIVED" if proc.returncode == 0 else f"error {proc.returncode}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-k", default="", help="only mutations whose name contains this text")
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTATIONS if args.k.lower() in m.name.lower()]
    if args.list:
        for m in chosen:
            print(f"{m.path:12s} {m.name}")
        return 0
    caught = 0
    for m in chosen:
        verdict = run(m, sys.executable)
        caught += verdict == "caught"
        print(f"{verdict:10s} {m.path:12s} {m.name}", flush=True)
    print(f"caught {caught}/{len(chosen)}")
    return 0 if caught == len(chosen) else 1


if __name__ == "__main__":
    sys.exit(main())
