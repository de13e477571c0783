"""Mesh/scale check of the coupled reference, with stand-in fluids whose answers are known in closed form."""

from __future__ import annotations

import numpy as np
import pytest
from test_coupled_study import DT, VEHICLE, Stand, _case, liquid

from sloshride import GRAVITY as G
from sloshride.cfd.case import settings_from_config
from sloshride.coupling.loads import LiquidLoads, rigid_part
from sloshride.stages.coupled_resolution import (
    markdown_table,
    resolution_cases,
    run_check,
    variant_settings,
    variants_for,
)
from sloshride.stages.coupled_study import cfd_sloshing, ride_models
from sloshride.vehicle.metrics import rms

BASE = settings_from_config({})


class Scaled:
    """A fluid whose sloshing part is `factor` times the stand-in's (the rigid part unchanged)."""

    def __init__(self, lq, factor):
        self.stand, self.lq, self.factor, self.runs = Stand(lq), lq, factor, []

    def __call__(self, motion):
        total = self.stand(motion)
        self.runs.append({"wall_time": 2.0})
        rigid = rigid_part(motion, self.lq, linear=True).stack()
        return LiquidLoads(motion.time, *(rigid + self.factor * (total.stack() - rigid)))


def test_the_same_fluid_moves_nothing():
    lq = liquid(0.5)
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    ds.attrs["case"] = "bump/fill_0.500"
    rows = run_check(ds, lambda name, s: Stand(lq), BASE, {"fine": {"cell_size": 0.0066}}, VEHICLE, lq,
                     dt=DT, g=G, period=1.0)
    (row,) = rows
    assert row["variant"] == "fine" and row["cell_size"] == 0.0066 and row["scale"] == BASE.scale
    for key in ("roll_moment_nrmse", "roll_moment_peak_error", "lateral_force_nrmse", "roll_rms_change",
                "peak_ltr_change"):
        assert abs(row[key]) < 1e-6, key


def test_a_ten_percent_stronger_slosh_is_measured_in_closed_form():
    lq = liquid(0.5)
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    ds.attrs["case"] = "bump/fill_0.500"
    (row,) = run_check(ds, lambda name, s: Scaled(lq, 1.1), BASE, {"coarse": {"scale": 40.0}}, VEHICLE, lq,
                       dt=DT, g=G, period=1.0)
    # the variant's sloshing moment is 1.1 x the base's: peak error +10 %, NRMSE = 0.1 rms / range
    _, base = cfd_sloshing(ds, 1, lq, G)
    m = np.asarray(base.roll_moment, dtype=float)
    assert row["roll_moment_peak_error"] == pytest.approx(0.1, rel=1e-5)
    assert row["roll_moment_nrmse"] == pytest.approx(0.1 * rms(m) / np.ptp(m), rel=1e-5)
    # the half-car is linear in its loads: roll(1.1 S) = roll(0) + 1.1 (roll(S) - roll(0)), with roll(0) the
    # frozen model's and roll(S) the one-way model's of ride_models (another code path)
    models = ride_models(ds, VEHICLE, {"theory": lq}, DT, G)
    frozen, one_way = models["frozen"]["roll_angle"], models["one_way_cfd"]["roll_angle"]
    expected = rms(frozen + 1.1 * (one_way - frozen)) / rms(one_way) - 1
    assert abs(expected) > 1e-3 and row["roll_rms_change"] == pytest.approx(expected, rel=1e-6)
    assert row["wall_time_s"] == 2.0
    assert "| bump/fill_0.500 | coarse | 10 | 40 | 1 |" in "\n".join(markdown_table([row]))


def test_a_scaled_motion_probes_smoothness():
    """A linear fluid answers the motion x (1 + eps) with loads x (1 + eps): peak error eps, roll change ~eps."""
    lq, eps = liquid(0.5), 1e-3
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    ds.attrs["case"] = "bump/fill_0.500"
    resolution = {"cases": ["iso_E/fill_0.100"], "variants": {"x1.001": {"motion_scale": 1 + eps, "cases": [
        "bump/fill_0.500"]}, "coarse": {"scale": 40.0}}}
    assert resolution_cases(resolution) == ["iso_E/fill_0.100", "bump/fill_0.500"]
    assert list(variants_for(resolution, "iso_E/fill_0.100")) == ["coarse"]
    variants = variants_for(resolution, "bump/fill_0.500")
    (row,) = run_check(ds, lambda name, s: Stand(lq), BASE, variants, VEHICLE, lq, dt=DT, g=G, period=1.0)
    assert row["variant"] == "x1.001" and row["motion_scale"] == 1 + eps and row["scale"] == BASE.scale
    # the linearised (C3) rigid part is linear in the motion and so is the equivalent model: the sloshing part too
    assert row["roll_moment_peak_error"] == pytest.approx(eps, rel=1e-6)
    assert row["lateral_force_peak_error"] == pytest.approx(eps, rel=1e-6)


@pytest.mark.parametrize(("variant", "message"), [
    ({"cell": 0.005}, "allowed: one or more of cell_size, scale, motion_scale, cases"),
    ({}, "no setting"),
    ({"cases": ["bump/fill_0.500"]}, "no setting"),
    ({"motion_scale": 1.0}, "changes nothing"),
    ({"cell_size": BASE.cell_size}, "changes nothing"),
])
def test_bad_variants_name_the_key(variant, message):
    with pytest.raises(ValueError, match=message):
        variant_settings(BASE, variant, name="v1")


def test_provenance_carries_the_check_table(tmp_path):
    from sloshride.stages.coupled_provenance import write_provenance
    lq = liquid(0.5)
    _, ds = _case(lq, Stand(lq), max_iterations=1)
    ds.attrs.update(case="bump/fill_0.500", total_wall_time=1.0)
    run = {"openfoam_build": "test", "cells": 10, "steps": 5, "dt_median": 1e-3, "dt_min": 1e-4,
           "volume_drift": 1e-7, "acceleration_error": 1e-8}
    (row,) = run_check(ds, lambda name, s: Scaled(lq, 1.1), BASE, {"scale_40": {"scale": 40.0}}, VEHICLE, lq,
                       dt=DT, g=G, period=1.0)
    path = tmp_path / "PROVENANCE.md"
    write_provenance(path, {"bump/fill_0.500": ds}, {"bump/fill_0.500": [run]}, [], settings={"scale": 20.0,
                     "cell_size": 0.01}, coupled={}, date="today", resolution=[row])
    text = path.read_text()
    assert "## Mesh and scale check" in text
    assert f"| bump/fill_0.500 | scale_40 | 10 | 40 | 1 | {100 * row['roll_moment_nrmse']:.2f} % | +10.00 % |" in text
