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
import platform
import subprocess
import sys
import time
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
LIFT = ("tests/test_liftoff.py",)
ROAD = ("tests/test_road.py",)
FINDINGS_HALFCAR = ("tests/test_findings.py::test_halfcar_table_reads_the_indicators_it_names",)
COUPLING = ("tests/test_coupling.py",)
FINDINGS_ROAD = ("tests/test_findings.py::test_road_table_reads_the_record_the_model_and_the_indicators",)
ROLLOVER = ("tests/test_rollover.py", "-k", "not self_describing")  # all but the pipeline fixture's test
FINDINGS_ROLLOVER = ("tests/test_findings.py::test_rollover_tables_read_the_thresholds_they_name",)
SPECTRAL = ("tests/test_spectral.py",)
ENSEMBLE = ("tests/test_ensemble.py",)
FINDINGS_RANDOM = ("tests/test_findings_random_road.py",)
SECTION = ("tests/test_section.py",)
SECTION_FEM = ("tests/test_section_fem.py",)
SHAPES = ("tests/test_shapes.py",)
CFD_SECTIONS = ("tests/test_cfd_sections.py",)
SECTION_MESH = ("tests/test_section_mesh.py", "tests/test_cfd_sections.py::test_other_sections_are_meshed_by_gmsh")
FINDINGS_SHAPES = ("tests/test_findings.py::test_shapes_block_names_the_least_sloshing_section",)
ROLLOVER_CFD = ("tests/test_rollover_cfd.py",)
SECTION_THEORY = ("tests/test_section_theory.py",)
FINDINGS_ROLLOVER_CFD = ("tests/test_findings.py::test_rollover_cfd_block_compares_the_equivalent_with_the_best_cfd"
                         "_reference",)
MUTATIONS = (
    # --- the eight of issue 12
    Mutation("worse side taken with min", "stages/ride.py",
             'put("suspension_deflection_rms", worse(metrics.rms, "suspension_deflection"), "m",',
             'put("suspension_deflection_rms", np.minimum(metrics.rms(hist["suspension_deflection_left"]), '
             'metrics.rms(hist["suspension_deflection_right"])), "m",', KNOWN),
    Mutation("roll lag sign swapped", "stages/ride.py",
             "metrics.response_lag(t, roll[..., 0, :], roll[..., 1, :], max_lag=MAX_ROLL_LAG)",
             "metrics.response_lag(t, roll[..., 1, :], roll[..., 0, :], max_lag=MAX_ROLL_LAG)", KNOWN),
    Mutation("linearity ratio over the full width", "stages/ride.py",
             "slosh_peak / (0.5 * free_surface_width)", "slosh_peak / (1.0 * free_surface_width)", KNOWN),
    Mutation("settling from the left wheel's bump", "stages/ride.py",
             'roads[n]["right_start"] + roads[n]["length"] / speed',
             'roads[n]["left_start"] + roads[n]["length"] / speed', KNOWN),
    Mutation("roll acceleration weighted with Wd", "stages/ride.py",
             'metrics.weighted_rms(hist["roll_acceleration"], dt, "We")',
             'metrics.weighted_rms(hist["roll_acceleration"], dt, "Wd")', KNOWN),
    Mutation("relative tyre load over twice the static load", "stages/ride.py",
             "tyre_rms / static_tyre_load", "tyre_rms / (2 * static_tyre_load)", KNOWN),
    Mutation("Stokes damping prefactor +5 %", "theory/modes.py",
             "return (np.sqrt(nu / (2 * modes.natural_frequency))",
             "return 1.05 * (np.sqrt(nu / (2 * modes.natural_frequency))", ("tests/test_theory.py",)),
    Mutation("drain: no equilibrium shift at segment boundaries", "stages/drain.py",
             "initial[: q_static.size] += q_prev - q_static", "pass", ("tests/test_drain.py",)),
    # --- more of the same kind: one indicator's definition, one side, one weighting, one constant
    Mutation("worse-side helper with min (every worse-side indicator)", "stages/ride.py",
             'return np.maximum(stat(hist[f"{side}_left"]), stat(hist[f"{side}_right"]))',
             'return np.minimum(stat(hist[f"{side}_left"]), stat(hist[f"{side}_right"]))', KNOWN),
    Mutation("vertical acceleration weighted with Wd", "stages/ride.py",
             'acc_wk = metrics.weighted_signal(acc, dt, "Wk")', 'acc_wk = metrics.weighted_signal(acc, dt, "Wd")',
             KNOWN),
    Mutation("VDV unweighted", "stages/ride.py", "metrics.vdv(acc_wk, dt, None)", "metrics.vdv(acc, dt, None)", KNOWN),
    Mutation("tyre load peak: worse side with min", "stages/ride.py",
             'put("tyre_load_dynamic_peak", worse(metrics.peak, "tyre_load_dynamic")',
             'put("tyre_load_dynamic_peak", np.minimum(metrics.peak(hist["tyre_load_dynamic_left"]), '
             'metrics.peak(hist["tyre_load_dynamic_right"]))', KNOWN),
    Mutation("worse side: right replaced by left", "stages/ride.py",
             'stat(hist[f"{side}_left"]), stat(hist[f"{side}_right"]))',
             'stat(hist[f"{side}_left"]), stat(hist[f"{side}_left"]))', KNOWN),
    Mutation("slosh change as off/on - 1", "stages/ride.py", "v[..., 1] / v[..., 0] - 1", "v[..., 0] / v[..., 1] - 1",
             KNOWN),
    Mutation("peak LTR: NaN (both wheels in the air) not skipped", "stages/ride.py",
             'metrics.peak(np.nan_to_num(hist["load_transfer_ratio"], nan=0.0))',
             'metrics.peak(hist["load_transfer_ratio"])', KNOWN),
    Mutation("lift-off fraction of the other side", "stages/ride.py",
             'off = [1.0 - hist[f"tyre_contact_{side}"] for side in ("left", "right")]',
             'off = [1.0 - hist[f"tyre_contact_{side}"] for side in ("right", "left")]', KNOWN),
    Mutation("first lift-off at the first sample in contact", "stages/ride.py",
             "t[np.argmax(either, axis=-1)]", "t[np.argmax(~either, axis=-1)]", KNOWN),
    Mutation("lift-off only when both wheels are off", "stages/ride.py",
             "either = np.maximum(off[0], off[1]) > 0", "either = np.minimum(off[0], off[1]) > 0", KNOWN),
    Mutation("sweep: static tyre load of both tyres", "stages/sweep.py",
             'static = out["static_tyre_load_left"].reshape(shape[:4])',
             'static = 2 * out["static_tyre_load_left"].reshape(shape[:4])', KNOWN),
    Mutation("sweep: linearity over the full width", "stages/sweep.py",
             "free_surface_width=tank.free_surface_width(fills)[None, None, :, None]",
             "free_surface_width=0.5 * tank.free_surface_width(fills)[None, None, :, None]", KNOWN),
    Mutation("rms without the square root", "vehicle/metrics.py",
             "return np.sqrt(_sum_of_squares(x) / x.shape[-1])", "return _sum_of_squares(x) / x.shape[-1]",
             ("tests/test_metrics.py",)),
    Mutation("VDV fourth root replaced by square root", "vehicle/metrics.py",
             '(_positive(dt, "dt") * _sum_of_squares(aw2)) ** 0.25', '(_positive(dt, "dt") * _sum_of_squares(aw2)) ** 0.5',
             ("tests/test_metrics.py",)),
    Mutation("LTR sign: left minus right", "vehicle/metrics.py", "return (fr - fl) / (fr + fl)",
             "return (fl - fr) / (fr + fl)", ("tests/test_metrics.py",)),
    Mutation("settling band against the first peak only", "vehicle/metrics.py",
             "threshold = band * mag.max(axis=-1, keepdims=True)",
             "threshold = band * mag[..., :1]", ("tests/test_metrics.py",)),
    # --- wheel lift-off (the unilateral tyre)
    Mutation("LTR history: left minus right", "vehicle/simulate.py",
             'derived["load_transfer_ratio"] = (right - left) / (right + left)',
             'derived["load_transfer_ratio"] = (left - right) / (right + left)',
             ("tests/test_halfcar.py", "tests/test_liftoff.py")),
    Mutation("lift-off: switch taken at the next sample, not located", "vehicle/liftoff.py",
             "x_next = _step_with_switches(modes, s, x, on, u_aug[:, k], u_aug[:, k + 1], dt)", "pass", LIFT),
    Mutation("lift-off: lifted tyre's constant force with the wrong sign", "vehicle/halfcar.py",
             "force[2 + side] = -system.static_tyre_load[side]", "force[2 + side] = system.static_tyre_load[side]",
             LIFT),
    Mutation("lift-off: lifted tyre's dynamic load output +F_s", "vehicle/halfcar.py",
             "d_out[row, -1] = -system.static_tyre_load[side]", "d_out[row, -1] = system.static_tyre_load[side]",
             LIFT),
    Mutation("lift-off: lifted tyre keeps its stiffness", "vehicle/halfcar.py",
             "stiffness[2 + side, 2 + side] -= kt", "stiffness[2 + side, 2 + side] -= 0.0", LIFT),
    Mutation("lift-off: hand-over at the first negative load, not the sample before", "vehicle/simulate.py",
             "np.argmax(~contact[lifted].all(axis=1), axis=1) - 1, 0)",
             "np.argmax(~contact[lifted].all(axis=1), axis=1) - 0, 0)", LIFT),
    # --- the two-track road
    Mutation("road: coherence x K0(x) instead of x K1(x)", "vehicle/road.py", "return x * kv(1, x)",
             "return x * kv(0, x)", ROAD),
    Mutation("road: cross-level variance sigma^2 instead of 2 sigma^2", "vehicle/road.py",
             "return float(2.0 * var * -np.expm1(-2.0 * np.pi * n00 * track_width))",
             "return float(var * -np.expm1(-2.0 * np.pi * n00 * track_width))", ROAD),
    Mutation("road: generator with half the track width", "vehicle/road.py",
             "c_lr = isotropic_covariance(np.hypot(distance, track_width)",
             "c_lr = isotropic_covariance(np.hypot(distance, 0.5 * track_width)", ROAD),
    Mutation("road: half-car stage passes half the track width", "stages/ride.py",
             'coherence=spec["coherence"], track_width=track_width)',
             'coherence=spec["coherence"], track_width=0.5 * track_width)',
             ("tests/test_ride.py", "tests/test_sweep.py", "tests/test_halfcar.py")),
    # --- drain windows
    Mutation("drain window: suspension worse side with min", "stages/drain.py",
             "worse = {k: np.maximum(", "worse = {k: np.minimum(", KNOWN),
    Mutation("drain window: Wd instead of Wk", "stages/drain.py",
             'metrics.weighted_signal(series["body_acceleration"], dt, "Wk")',
             'metrics.weighted_signal(series["body_acceleration"], dt, "Wd")', KNOWN),
    Mutation("drain window: fill of the window's first sample", "stages/drain.py",
             ".reshape(n_win, size).mean(axis=1)", ".reshape(n_win, size)[:, 0]", KNOWN),
    # --- findings tables
    Mutation("findings: LTR off and on swapped", "stages/findings.py",
             'f"{float(ltr.sel(slosh=0)):.2f} -> {float(ltr.sel(slosh=1)):.2f}"',
             'f"{float(ltr.sel(slosh=1)):.2f} -> {float(ltr.sel(slosh=0)):.2f}"', FINDINGS_HALFCAR),
    Mutation("findings: lag in s printed as ms", "stages/findings.py",
             'f"{round(1e3 * float(q.roll_angle_lag)) + 0:d} ms"', 'f"{round(float(q.roll_angle_lag)) + 0:d} ms"',
             FINDINGS_HALFCAR),
    Mutation("findings: suspension and tyre columns swapped", "stages/findings.py",
             "_pct(float(q.suspension_deflection_rms_slosh_change)),\n                         "
             "_pct(float(q.tyre_load_dynamic_rms_slosh_change)),",
             "_pct(float(q.tyre_load_dynamic_rms_slosh_change)),\n                         "
             "_pct(float(q.suspension_deflection_rms_slosh_change)),", FINDINGS_HALFCAR),
    Mutation("findings: drain difference as frozen / window", "stages/findings.py",
             'ds[f"window_{k}"] / ds[f"frozen_{k}"] - 1', 'ds[f"frozen_{k}"] / ds[f"window_{k}"] - 1',
             ("tests/test_findings.py::test_drain_table_is_the_largest_window_difference",)),
    Mutation("findings: frequency from the whole record, step transient included", "stages/findings.py",
             "FREQUENCY_T_START = 1.0", "FREQUENCY_T_START = 0.0",
             ("tests/test_cfd.py::test_committed_step_frequency_is_just_below_linear_theory_at_every_fill",
              "tests/test_findings.py::test_frequency_table_of_a_pure_oscillation")),
    Mutation("findings road table: model and record cross-level swapped", "stages/findings.py",
             'model = np.sqrt(road_model.cross_level_variance(spec["class"], track_width, coherence=spec["coherence"]))',
             'cross, model = np.sqrt(road_model.cross_level_variance(spec["class"], track_width, '
             'coherence=spec["coherence"])), cross', FINDINGS_ROAD),
    Mutation("findings road table: roll in rad printed as deg", "stages/findings.py",
             "roll, ltr = np.degrees(q.roll_angle_rms.values), q.load_transfer_ratio_peak.values",
             "roll, ltr = q.roll_angle_rms.values, q.load_transfer_ratio_peak.values", FINDINGS_ROAD),
    Mutation("findings road table: cross-slope in rad printed as deg", "stages/findings.py",
             "{np.degrees(np.arctan(cross / track_width)):.2f} deg", "{np.arctan(cross / track_width):.2f} deg",
             FINDINGS_ROAD),
    Mutation("findings road table: lift-off of the better side", "stages/findings.py",
             "off = 100 * np.maximum(q.tyre_lift_off_left.values, q.tyre_lift_off_right.values)",
             "off = 100 * np.minimum(q.tyre_lift_off_left.values, q.tyre_lift_off_right.values)", FINDINGS_ROAD),
    # --- findings precision and the findings check (issue 21)
    Mutation("findings check: ten units in the last printed place allowed", "stages/findings.py",
             "max(_last_place(a), _last_place(b)) * (1 + 1e-9)", "10 * max(_last_place(a), _last_place(b))",
             ("tests/test_findings.py::test_first_difference_allows_only_the_last_printed_digit",)),
    Mutation("findings check: integers compared as decimals", "stages/findings.py",
             r'(?:\d+\.\d+(?:e[-+]?\d+)?|\d+e[-+]?\d+)', r'(?:\d+(?:\.\d+)?(?:e[-+]?\d+)?)',
             ("tests/test_findings.py::test_first_difference_allows_only_the_last_printed_digit",)),
    Mutation("findings paper method: singular fill's m1 printed in the range", "stages/findings.py",
             "m1 = np.where(singular, np.nan, p.sloshing_mass.values)", "m1 = p.sloshing_mass.values",
             ("tests/test_findings.py::test_paper_method_names_singular_fills_instead_of_printing_their_mass",)),
    Mutation("findings coupled: one decimal more than the reference's convergence supports", "stages/findings.py",
             "max(0, int(np.ceil(-np.log10(100 * tolerance) - 1e-9)))",
             "max(0, int(np.ceil(-np.log10(100 * tolerance) - 1e-9))) + 1",
             ("tests/test_findings.py::test_coupled_errors_keep_the_digits_the_reference_convergence_supports",)),
    Mutation("paper method: singular only where B is exactly 0", "slosh/equivalent.py",
             "if abs(B) <= b_stderr:", "if abs(B) <= 0 * b_stderr:",
             ("tests/test_equivalent.py::test_paper_method_is_singular_where_the_decay_rate_is_zero_within_its_error",)),
    Mutation("theory damping: omega in place of 2 omega", "theory/modes.py",
             "np.sqrt(nu / (2 * modes.natural_frequency))", "np.sqrt(nu / (modes.natural_frequency))",
             ("tests/test_theory.py",)),
    # --- the coupling subpackage (sloshride.coupling, issue 21): kinematics, load split, fluid, schemes
    Mutation("coupling: linear rigid part with the gravity term's sign flipped", "coupling/loads.py",
             "lateral_g = -motion.g * th - motion.a_y", "lateral_g = motion.g * th - motion.a_y", COUPLING),
    Mutation("coupling: Aitken factor without its minus sign", "coupling/schemes.py",
             "weight = -weight * float(np.sum(previous_residual * dr)) / denom",
             "weight = weight * float(np.sum(previous_residual * dr)) / denom", COUPLING),
    Mutation("coupling: IQN-ILS least squares towards +r_k", "coupling/schemes.py",
             "c, *_ = np.linalg.lstsq(v, -residuals[-1].ravel(), rcond=IQN_RCOND)",
             "c, *_ = np.linalg.lstsq(v, residuals[-1].ravel(), rcond=IQN_RCOND)", COUPLING),
    Mutation("coupling: equivalent fluid's spring moment at -h1", "coupling/fluids.py",
             "fy, mx = fy + spring, mx - h1 * spring - m1 * g * y1",
             "fy, mx = fy + spring, mx + h1 * spring - m1 * g * y1", COUPLING),
    Mutation("coupling: roll load put on the heave equation", "coupling/halfcar.py",
             "e_ext[0, 0] = e_ext[1, 1] = 1.0", "e_ext[0, 0] = e_ext[0, 1] = 1.0", COUPLING),
    Mutation("coupling: motion table with gravity added, not removed", "coupling/motion.py",
             "table[:, 2], table[:, 3] = -gy, -motion.g - gz", "table[:, 2], table[:, 3] = -gy, motion.g - gz",
             COUPLING),
    # --- roll stability (issue 23): thresholds, the exact shift, the lateral input, the bisection, the findings
    Mutation("exact shift: cos and sin swapped", "tank.py",
             "return d * np.sin(a), self.radius - d * np.cos(a)", "return d * np.cos(a), self.radius - d * np.sin(a)",
             ROLLOVER),
    Mutation("static: roll-centre and unsprung moment with the wrong sign", "vehicle/rollover.py",
             "shift = d_force - moment_u / (2 * half)", "shift = d_force + moment_u / (2 * half)", ROLLOVER),
    Mutation("static: roll-centre height left out of the tyres' moment", "vehicle/rollover.py",
             "moment_u = lateral * (m_b * vehicle.roll_centre_height", "moment_u = lateral * (m_b * 0.0", ROLLOVER),
    Mutation("static: tyre compliance left out", "vehicle/rollover.py",
             "compliance = 1.0 / vehicle.suspension_stiffness + 1.0 / vehicle.tyre_stiffness",
             "compliance = 1.0 / vehicle.suspension_stiffness", ROLLOVER),
    Mutation("static: liquid heights from the roll axis without the tank height", "vehicle/rollover.py",
             "tau += mass * (-y * gz - (z + e) * gy)", "tau += mass * (-y * gz - z * gy)", ROLLOVER),
    Mutation("static: the body roll does not tilt the tank's gravity", "vehicle/rollover.py",
             "gy, gz = -(lateral * c + normal * s), normal * c - lateral * s", "gy, gz = -lateral, normal",
             ROLLOVER),
    Mutation("tilt table: full gravity normal to the platform", "vehicle/rollover.py",
             "lateral=g * np.sin(beta), normal=g * np.cos(beta)", "lateral=g * np.sin(beta), normal=g", ROLLOVER),
    Mutation("slope limit: the slope's lateral gravity left out", "vehicle/rollover.py",
             "lateral=(a + s) * g, normal=c * g", "lateral=a * g, normal=c * g", ROLLOVER),
    Mutation("pendulum mass m d / (2 L)", "vehicle/rollover.py", "m_p = m * d / length", "m_p = m * d / (2 * length)",
             ROLLOVER),
    Mutation("lateral input: tyre pair with the wrong sign", "vehicle/halfcar.py",
             "return np.array([0.0, raised_moment, -pair, pair, -sloshing_mass])",
             "return np.array([0.0, raised_moment, pair, -pair, -sloshing_mass])", ROLLOVER),
    Mutation("lateral input: sloshing spring not driven", "vehicle/halfcar.py",
             "return np.array([0.0, raised_moment, -pair, pair, -sloshing_mass])",
             "return np.array([0.0, raised_moment, -pair, pair, 0.0])", ROLLOVER),
    Mutation("lateral input: unsprung masses at the roll centre", "vehicle/halfcar.py",
             "2 * vehicle.unsprung_mass * vehicle.unsprung_mass_height", "2 * vehicle.unsprung_mass * "
             "vehicle.roll_centre_height", ROLLOVER),
    Mutation("bisection returns its bracket swapped", "vehicle/manoeuvres.py",
             "return np.where(found, lo, np.nan), np.where(found, hi, np.nan)",
             "return np.where(found, hi, np.nan), np.where(found, lo, np.nan)", ROLLOVER),
    Mutation("path change: half a period", "vehicle/manoeuvres.py",
             "np.sin(2 * np.pi * tau / period)", "np.sin(np.pi * tau / period)", ROLLOVER),
    Mutation("linear static threshold from a road column", "vehicle/manoeuvres.py",
             "system.road_input[idx, 2])", "system.road_input[idx, 1])", ROLLOVER),
    Mutation("stage: histories at the threshold's upper end", "stages/rollover.py",
             "u = manoeuvres.inputs(shape, np.nan_to_num(lo, nan=max_amplitude)",
             "u = manoeuvres.inputs(shape, np.nan_to_num(hi, nan=max_amplitude)", ROLLOVER),
    Mutation("findings: worst fill of the smallest reduction", "stages/findings.py",
             'worst = float(reduction.idxmax("fill"))\n    table', 'worst = float(reduction.idxmin("fill"))\n    table',
             FINDINGS_ROLLOVER),
    Mutation("findings: equivalent against rigid", "stages/findings.py",
             "_g(eq), _pct(eq / exact - 1)", "_g(eq), _pct(eq / rigid - 1)", FINDINGS_ROLLOVER),
    Mutation("findings: dynamic slosh change inverted", "stages/findings.py",
             "_pct(_change(on, off)), _pct(_change(on, static))", "_pct(_change(off, on)), _pct(_change(on, static))",
             FINDINGS_ROLLOVER),
    Mutation("findings: equivalent tolerance not applied", "stages/findings.py",
             "bad = error.fill.values[np.abs(error.values) > tolerance]",
             "bad = error.fill.values[np.abs(error.values) > 2 * tolerance]", FINDINGS_ROLLOVER),
    # --- expected values by random-vibration theory (issue 22)
    Mutation("spectral: cross-spectrum sign flipped", "vehicle/spectral.py",
             "2 * (r[:, 0] * r[:, 1].conj()).real", "-2 * (r[:, 0] * r[:, 1].conj()).real", SPECTRAL),
    Mutation("spectral: Wk weighting left out", "vehicle/spectral.py",
             "rows[name] = rows[base] * metrics.iso2631_weighting(f, weighting)[:, None]",
             "rows[name] = rows[base] * (1.0 if weighting == 'Wk' else metrics.iso2631_weighting(f, weighting)[:, None])",
             SPECTRAL),
    Mutation("spectral: roll acceleration weighted with Wd", "vehicle/spectral.py",
             '"roll_acceleration_we": ("roll_acceleration", "We")}', '"roll_acceleration_we": ("roll_acceleration", "Wd")}',
             SPECTRAL),
    Mutation("spectral: high-frequency tail dropped", "vehicle/spectral.py",
             "out[-1] += f[-1] ** 2 / f_hi", "out[-1] += 0.0", SPECTRAL),
    Mutation("spectral: low-frequency tail dropped", "vehicle/spectral.py", "out[0] += f_lo", "out[0] += 0.0",
             SPECTRAL),
    Mutation("spectral: no breakpoints at the resonances", "vehicle/spectral.py",
             "for lam in poles[poles.imag > 0]:", "for lam in poles[poles.imag > 1e300]:", SPECTRAL),
    Mutation("spectral: LTR from the sum of the tyre loads", "vehicle/spectral.py",
             '((rows["tyre_load_dynamic_right"] - rows["tyre_load_dynamic_left"]) / total',
             '((rows["tyre_load_dynamic_right"] + rows["tyre_load_dynamic_left"]) / total', SPECTRAL),
    Mutation("spectral: coherence of the spatial frequency f, not f / u", "vehicle/spectral.py",
             "road.isotropic_coherence(np.asarray(f) / self.speed, self.track_width, n00=self.n00)",
             "road.isotropic_coherence(np.asarray(f), self.track_width, n00=self.n00)", SPECTRAL),
    Mutation("spectral: Gaussian exceedance at twice the level", "vehicle/spectral.py",
             "return ndtr(-np.asarray(level, dtype=float) / np.asarray(sigma, dtype=float))",
             "return ndtr(-2 * np.asarray(level, dtype=float) / np.asarray(sigma, dtype=float))", SPECTRAL),
    Mutation("spectral: Rice rate in rad/s", "vehicle/spectral.py",
             "return sigma_rate / (2 * np.pi * sigma) * np.exp", "return sigma_rate / sigma * np.exp", SPECTRAL),
    Mutation("spectral: Davenport's second term halved", "vehicle/spectral.py",
             "return root + EULER_GAMMA / root", "return root + 0.5 * EULER_GAMMA / root", SPECTRAL),
    Mutation("spectral: peak over one sign's crossings", "vehicle/spectral.py",
             'davenport_peak_factor(2 * nu0 * duration)', 'davenport_peak_factor(nu0 * duration)', SPECTRAL),
    Mutation("spectral: lift-off rate of one tyre", "vehicle/spectral.py",
             'out["lift_off_rate"] = (sum(rates), "1/s",', 'out["lift_off_rate"] = (rates[0], "1/s",', SPECTRAL),
    Mutation("spectral: relative tyre load of the better side", "vehicle/spectral.py",
             'out["tyre_load_dynamic_rms"][0] / static_tyre_load', 'np.sqrt(variances["tyre_load_dynamic_left"]) '
             '/ static_tyre_load / 2', SPECTRAL),
    Mutation("expected stage: slosh change as off / on", "stages/expected.py",
             "change = v.sel(slosh=1, drop=True) / v.sel(slosh=0, drop=True) - 1",
             "change = v.sel(slosh=0, drop=True) / v.sel(slosh=1, drop=True) - 1", ("tests/test_expected.py",)),
    Mutation("ensemble: small level counted at weight 1", "stages/ensemble.py",
             "* (n_big / n_small) * (d - m_d)", "* (d - m_d)", ENSEMBLE),
    Mutation("ensemble: pooled r.m.s. ratio not square-rooted", "stages/ensemble.py",
             "ratio = tuple(np.sqrt(r) for r in ratio) if rms else ratio", "ratio = ratio", ENSEMBLE),
    Mutation("ensemble: pair covariance ignored", "stages/ensemble.py",
             "pn / mn - pd / md", "np.hypot(pn / mn, pd / md)", ENSEMBLE),
    Mutation("ensemble: lift-off from the linear tyre", "stages/ensemble.py",
             "lin = stage  # the nonlinear records only", "lin = lin  # the nonlinear records only", ENSEMBLE),
    Mutation("findings random road: expected - ensemble sign", "stages/findings.py",
             'gap = round(100 * (e - float(stat.sel(statistic="mean"))), 1) + 0.0',
             'gap = round(100 * (float(stat.sel(statistic="mean")) - e), 1) + 0.0', FINDINGS_RANDOM),
    Mutation("findings random road: distinguishable when the interval holds 0", "stages/findings.py",
             'return "yes" if lo > ROUND_OFF_CHANGE or hi < -ROUND_OFF_CHANGE else "no"',
             'return "yes" if lo < 0 < hi else "no"', FINDINGS_RANDOM),
    Mutation("findings random road: peak roll in rad", "stages/findings.py",
             'f"{np.degrees(float(e.roll_angle_peak)):.2f}"', 'f"{float(e.roll_angle_peak):.2f}"', FINDINGS_RANDOM),
    # --- issue 24: sections (geometry, section finite elements, shape comparison)
    Mutation("section arc integral: sine terms with the wrong sign", "section.py",
             "return coef[:, 0].real * (self.t1 - self.t0) + a @ s - b @ cc",
             "return coef[:, 0].real * (self.t1 - self.t0) + a @ s + b @ cc", SECTION),
    Mutation("section Green integrand: int y from dy", "section.py",
             "0.5 * (y * dz - z * dy), 0.5 * y**2 * dz,", "0.5 * (y * dz - z * dy), -0.5 * y**2 * dy,", SECTION),
    Mutation("tilted gravity toward -y", "section.py",
             "u = np.array([-np.sin(angle), np.cos(angle)])", "u = np.array([np.sin(angle), np.cos(angle)])",
             SECTION),
    Mutation("surface inertia about y = 0, not its centre", "section.py",
             "return float(m2 - m1**2 / m0)", "return float(m2)", SECTION),
    Mutation("section FEM sloshing mass without kappa", "theory/section_fem.py",
             "return self.kappa * self.lateral_moment**2", "return self.lateral_moment**2", SECTION_FEM),
    Mutation("section FEM spring height plus g/omega^2", "theory/section_fem.py",
             "return self.wall_moment / self.wall_force - 1 / self.kappa",
             "return self.wall_moment / self.wall_force + 1 / self.kappa", SECTION_FEM),
    Mutation("section FEM wall moment without the surface term", "theory/section_fem.py",
             "wall_moment=asm(_angular, volume) @ xs + p[idx]", "wall_moment=asm(_angular, volume) @ xs",
             SECTION_FEM),
    Mutation("section FEM h0 divided by m, not m0", "theory/section_fem.py",
             '"fixed_height": (area * z_m - m1 * arm) / (area - m1)', '"fixed_height": (area * z_m - m1 * arm) / area',
             SECTION_FEM),
    Mutation("section FEM metacentre without the free-surface inertia", "theory/section_fem.py",
             "(c.area * c.centroid[1] + c.surface_inertia)", "(c.area * c.centroid[1])", SECTION_FEM),
    Mutation("section FEM mirror chamber not counted", "theory/section_fem.py",
             "solved[mirrors[i]][1] += 1", "solved[mirrors[i]][1] += 0", SECTION_FEM),
    Mutation("section FEM Stokes damping halved energy", "theory/section_fem.py",
             "self.wall_dissipation / (2 * self.kappa)", "self.wall_dissipation / self.kappa",
             (*SECTION_FEM, "tests/test_section_response.py")),
    Mutation("shape comparison: sloshing area, not fraction", "stages/shapes.py",
             '"sloshing_mass_fraction": p["sloshing_area"] / p["liquid_area"],',
             '"sloshing_mass_fraction": p["sloshing_area"],', SHAPES),
    Mutation("shape comparison: area ratio not square-rooted", "section.py",
             'k = float(np.sqrt(area / from_config(block, key="shapes.sections").area))',
             'k = float(area / from_config(block, key="shapes.sections").area)', SHAPES),
    Mutation("findings shapes: most sloshing mass named", "stages/findings.py",
             "{best('sloshing_mass_fraction', np.argmin)}", "{best('sloshing_mass_fraction', np.argmax)}",
             FINDINGS_SHAPES),
    Mutation("shape comparison: threshold with the rigid liquid", "stages/shapes.py",
             'liquid = rollover.liquid_model("exact", tank, fill)', 'liquid = rollover.liquid_model("rigid", tank, fill)',
             SHAPES),
    Mutation("shape comparison: roll change off over on", "stages/shapes.py",
             "return float(on / off - 1)", "return float(off / on - 1)", SHAPES),
    Mutation("shape comparison: equivalent damping c1 = zeta m1 omega1", "theory/modes.py",
             '"damping": 2 * zeta * m1 * omega,', '"damping": zeta * m1 * omega,', SHAPES),
    Mutation("shape comparison: fixed mass at the sloshing height", "theory/modes.py",
             '"fixed_height": first["fixed_height"]}', '"fixed_height": first["sloshing_height"]}', SHAPES),
    Mutation("findings shapes: lowest threshold named as rolling over last", "stages/findings.py",
             "{best('static_rollover_threshold', np.nanargmax)}", "{best('static_rollover_threshold', np.nanargmin)}",
             FINDINGS_SHAPES),
    Mutation("findings shapes: signed, not absolute, least roll change", "stages/findings.py",
             "lambda v: np.argmin(np.abs(v))", "lambda v: np.argmin(v)", FINDINGS_SHAPES),
    # --- issue 24 item 4: the OpenFOAM case of an elliptical section, CFD beside theory
    Mutation("cfd ellipse: stretch axes swapped", "cfd/case.py",
             'out = {"radius": r, "stretch": (a / r, b / r)}', 'out = {"radius": r, "stretch": (b / r, a / r)}',
             CFD_SECTIONS),
    Mutation("cfd ellipse: sampling lines on the reference circle", "cfd/case.py",
             "sz * math.sqrt(r_m**2 - (y / sy) ** 2)", "sz * math.sqrt(r_m**2 - y ** 2)", CFD_SECTIONS),
    Mutation("cfd ellipse: tilted level not re-solved at constant area", "cfd/case.py",
             "        if spec.circular:  # the rotation maps", "        if True:  # the rotation maps", CFD_SECTIONS),
    Mutation("cfd ellipse: level at the reference circle's height", "cfd/case.py",
             "level = float(spec.similarity.length(2 * spec.half_height * spec.fill))",
             "level = float(spec.similarity.length(2 * spec.radius * spec.fill))", CFD_SECTIONS),
    Mutation("cfd: liquid centroid of the cells, not of the liquid", "cfd/post.py",
             "weight = alpha * area", "weight = area", CFD_SECTIONS),
    Mutation("tank: axis at the top of the section", "tank.py",
             "return float(self.radius) if self.circular else 0.5 * self.section.height",
             "return float(self.radius) if self.circular else self.section.height", ("tests/test_tank.py",)),
    Mutation("shape comparison: CFD columns from the paper method", "stages/shapes.py",
             "p = params.sel(identification=CFD_METHOD)", 'p = params.sel(identification="paper")', SHAPES),
    Mutation("findings shapes-cfd: theory over CFD", "stages/findings.py",
             '_pct(w_cfd / w - 1),', '_pct(w / w_cfd - 1),',
             ("tests/test_findings.py::test_shapes_cfd_block_sets_cfd_against_theory",)),
    Mutation("shape comparison: flagged CFD fits shown", "stages/shapes.py",
             "if near.any() and int(p.usable.values[near][0]):", "if near.any():", SHAPES),
    # --- issue 24 item 5: the theory stage of a non-circular tank (results/theory/modes.nc)
    Mutation("section theory: mass ratio over the section, not the liquid area", "theory/section_theory.py",
             '"sloshing_mass_ratio": m_area / area,', '"sloshing_mass_ratio": m_area / tank.section.area,',
             SECTION_THEORY),
    Mutation("section theory: mirror multiplicity dropped", "theory/section_theory.py",
             "rows += [(chamber.kappa[n], count * chamber.sloshing_mass[n],",
             "rows += [(chamber.kappa[n], chamber.sloshing_mass[n],", SECTION_THEORY),
    Mutation("section theory: chambers' modes not sorted", "theory/section_theory.py",
             "return sorted(rows, key=lambda row: row[0])[:n_modes]", "return rows[:n_modes]", SECTION_THEORY),
    Mutation("section theory: frequency g kappa, not its root", "theory/section_theory.py",
             "omega = np.sqrt(gravity * kappa)", "omega = gravity * kappa", SECTION_THEORY),
    Mutation("section theory: circular tank through the section FEM", "theory/section_theory.py",
             "    if tank.circular:\n        return modes.theory_dataset(",
             "    if False:\n        return modes.theory_dataset(", SECTION_THEORY),
    Mutation("extraction: tank height attribute = radius", "stages/extraction.py",
             'ds.attrs.update(heights_reference="tank bottom centre", tank_height_m=tank.section.height)',
             'ds.attrs.update(heights_reference="tank bottom centre", tank_height_m=tank.radius)',
             ("tests/test_pipeline_section.py::test_theory_stage_solves_the_section",)),
    Mutation("section response: quasi-static rest about y = 0, not the surface centre", "theory/section_response.py",
             "residual = positions - centre - modes.lateral_moment @ shapes",
             "residual = positions - modes.lateral_moment @ shapes", ("tests/test_section_response.py",)),
    Mutation("surfaces: the circle's wall for any section", "io/surfaces.py",
             "    if tank.circular:\n        return tank.radius - np.sqrt(",
             "    if True:\n        return tank.radius - np.sqrt(", ("tests/test_validation.py", "-k", "ellipse")),
    Mutation("validation bench: still level 2 R F for any section", "stages/validation_bench.py",
             "still = tank.section.height * float(fill)", "still = 2 * tank.radius * float(fill)",
             ("tests/test_validation.py", "-k", "ellipse")),
    Mutation("config: a non-circular tank takes the paper's Table 4", "config_checks.py",
             "return problems if tank.circular else problems + _circular_only_checks(config, source, schema, tank, used)",
             "return problems", ("tests/test_section.py", "-k", "refuses")),
    Mutation("cfd wall: one level for both chambers under a tilt", "cfd/case.py",
             "    if not spec.walls:\n        return [index]", "    if True:\n        return [index]",
             ("tests/test_cfd_sections.py", "-k", "initial_liquid")),
    Mutation("cfd wall: the sampling line on the wall kept", "cfd/case.py",
             "return y[gap > 1e-9 * spec.radius]", "return y",
             ("tests/test_cfd_sections.py", "-k", "central_wall")),
    # --- issue 24 item 4: the gmsh mesh of any other section, walls anywhere
    Mutation("gmsh: arcs as one chord each", "cfd/section_mesh.py",
             "n = max(1, math.ceil(float(np.sum(np.hypot(*np.diff(dense, axis=1)))) / spacing))", "n = 1",
             ("tests/test_section_mesh.py",)),
    Mutation("gmsh: sampling span from the bottom, not the lowest crossing", "cfd/section_mesh.py",
             "return float(z.min()), float(z.max())", "return 0.0, float(z.max())", SECTION_MESH),
    Mutation("gmsh: walls not made baffles", "cfd/case.py",
             '    if spec.walls:\n        tool("topoSet")', '    if spec.walls and not spec.gmsh:\n        tool("topoSet")',
             ("tests/test_cfd_sections.py", "-k", "initial_liquid and sump")),
    Mutation("gmsh: topoSet boxes at the physical wall positions on the model mesh", "cfd/case.py",
             "for i, w in enumerate(float(sim.length(y)) for y in spec.walls))",
             "for i, w in enumerate(float(y) for y in spec.walls))",
             ("tests/test_cfd_sections.py", "-k", "initial_liquid and sump")),
    Mutation("cfd chambers: physical wall positions on the model mesh", "cfd/case.py",
             "side = np.searchsorted(spec.similarity.length(np.asarray(spec.walls)), y)",
             "side = np.searchsorted(np.asarray(spec.walls), y)",
             ("tests/test_cfd_sections.py", "-k", "initial_liquid and sump")),
    Mutation("gmsh: pressure reference at the chamber's bottom", "cfd/case.py",
             "point = (float(y), z_lo + 0.95 * (z_hi - z_lo))", "point = (float(y), z_lo + 0.05 * (z_hi - z_lo))",
             ("tests/test_cfd_sections.py", "-k", "meshed_by_gmsh")),
    Mutation("modal fit: modes not decaying", "cfd/post.py",
             "decay = np.exp(-np.outer(tau, sigma))", "decay = np.ones_like(np.outer(tau, sigma))",
             ("tests/test_cfd_sections.py", "-k", "modal")),
    Mutation("section clip: a piece on the clipping line kept", "section.py",
             "        if f0 >= 0 and f1 >= 0:\n            return []", "        if f0 > 0 and f1 > 0:\n            return []",
             ("tests/test_section_mesh.py", "-k", "shelf")),
    # --- the rollover CFD check (issue 23, item 4)
    Mutation("rollover CFD: implied threshold amplitude x peak", "stages/rollover_cfd.py",
             "(ds.amplitude / ds.peak_ltr)", "(ds.amplitude * ds.peak_ltr)", ROLLOVER_CFD),
    Mutation("rollover CFD: peak LTR signed max, not |LTR|", "stages/rollover_cfd.py",
             'ds["peak_ltr"] = abs(ds.load_transfer_ratio).max("time", skipna=True)',
             'ds["peak_ltr"] = ds.load_transfer_ratio.max("time", skipna=True)', ROLLOVER_CFD),
    Mutation("rollover CFD: case amplitude from the slosh-on threshold", "stages/rollover_cfd.py",
             'dynamic_rollover_threshold.sel(manoeuvre=manoeuvre, slosh=0)',
             'dynamic_rollover_threshold.sel(manoeuvre=manoeuvre, slosh=1)', ROLLOVER_CFD),
    Mutation("rollover CFD: tank motion without the lateral acceleration", "coupling/halfcar.py",
             "lateral_acceleration=road[2] if system.lateral else None", "lateral_acceleration=None", ROLLOVER_CFD),
    Mutation("rollover CFD: the exact reference subtracts the linear frozen liquid", "coupling/loads.py",
             'rigid = rigid_part(motion, liquid, linear=reference == "linear")',
             "rigid = rigid_part(motion, liquid, linear=True)", ROLLOVER_CFD),
    Mutation("rollover CFD: case motion from the slosh-off half-car", "stages/coupled_study.py",
             "    motion_on, _ = halfcar_motion(system_on, road, dt)",
             "    motion_on, _ = halfcar_motion(system_off, road, dt)", ROLLOVER_CFD),
    Mutation("rollover CFD block: one-way CFD where the coupled one converged", "stages/findings.py",
             'ref = "coupled_cfd" if status == "converged" else "one_way_cfd"', 'ref = "one_way_cfd"',
             FINDINGS_ROLLOVER_CFD),
    Mutation("rollover CFD block: the worst fill by signed gap", "stages/findings.py",
             "worst = max(gaps, key=lambda x: abs(x[1]))", "worst = max(gaps, key=lambda x: x[1])",
             FINDINGS_ROLLOVER_CFD),
    Mutation("rollover CFD block: fills beyond the tolerance by signed gap", "stages/findings.py",
             "if abs(gap) > tolerance]", "if gap > tolerance]", FINDINGS_ROLLOVER_CFD),

)


def run(mutation: Mutation, python: str) -> str:
    """Apply `mutation`, run its tests, restore the file: "caught [by <first failed test>]", "SURVIVED",
    "stale (n matches)" or "error <pytest exit status>"."""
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
    if proc.returncode != 1:
        return "SURVIVED" if proc.returncode == 0 else f"error {proc.returncode}"
    failed = [line.split()[1] for line in proc.stdout.splitlines() if line.startswith("FAILED ")]
    return f"caught by {failed[0]}" if failed else "caught"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-k", default="", help="only mutations whose name contains this text")
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTATIONS if args.k.lower() in m.name.lower()]
    if args.list:
        for m in chosen:
            print(f"{m.path:20s} {m.name}")
        return 0
    caught, start, stamp = 0, time.perf_counter(), time.strftime("%Y-%m-%d %H:%M %Z")
    for m in chosen:
        t0 = time.perf_counter()
        verdict = run(m, sys.executable)
        caught += verdict.startswith("caught")
        status, _, by = verdict.partition(" by ")
        print(f"{status:10s} {time.perf_counter() - t0:6.1f} s  {m.path:20s} {m.name}"
              + (f"  [{by}]" if by else ""), flush=True)
    print(f"caught {caught}/{len(chosen)} in {time.perf_counter() - start:.0f} s "
          f"({platform.node()}, {platform.processor() or platform.machine()}, started {stamp})")
    return 0 if caught == len(chosen) else 1


if __name__ == "__main__":
    sys.exit(main())
