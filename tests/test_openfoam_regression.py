"""Regression on the shipped `openfoam` dataset: identification against linear theory, as the README states.

Runs the library chain of the default pipeline (collect -> Eq. 9 fit -> `constrained` equivalent model)
on the committed step files with the shipped config.yaml settings, once per session (a few seconds), and
checks README "Identification and validation on the shipped data" fill by fill. Theory is the
independent FEM solution (:func:`sloshride.theory.modes.first_mode_parameters`), not a fit.
"""

from pathlib import Path

import numpy as np
import pytest
import yaml

from sloshride import config as config_mod
from sloshride.slosh import excitation
from sloshride.stages import extraction
from sloshride.tank import Tank
from sloshride.theory import modes as theory

ROOT = Path(__file__).resolve().parents[1]
FILLS = [round(0.1 * k, 1) for k in range(1, 10)]
# README: omega1 within 1.2 % and m1 within 3.6 % of theory at 10-60 % fill, 1.9 % and 7.4 % at 70 %
# (measured: 1.20 % at 60 %, 3.58 % at 60 %; 1.84 % and 7.39 % at 70 %)
TOLERANCE = {**{f: (0.012, 0.036) for f in FILLS[:6]}, 0.7: (0.019, 0.074)}
# README: at 80-90 % the liquid reaches the tank top and m1 falls to 51 and 25 kg (theory 63 and 38 kg)
HIGH_FILL_MASS = {0.8: (51.0, 63.0), 0.9: (25.0, 38.0)}


@pytest.fixture(scope="module")
def shipped():
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg = config_mod.with_defaults(cfg, config_mod.load_schema(ROOT / "workflow/schemas/config.schema.yaml"))
    assert cfg["dataset"] == "openfoam" and cfg["fills"] == FILLS
    ds_cfg = cfg["datasets"]["openfoam"]
    paths = [str(ROOT / ds_cfg["moments"].format(excitation="step", fill=f"{f:.3f}")) for f in FILLS]
    assert all(Path(p).exists() for p in paths), "committed step files missing"
    moments = extraction.collect_moments(paths, FILLS, fmt=ds_cfg["format"], time_column=ds_cfg["time_column"],
                                         moment_column=ds_cfg["moment_column"], moment_sign=ds_cfg["moment_sign"],
                                         attrs={}, resample_dt=ds_cfg["resample_dt"])
    spec = cfg["excitations"][cfg["fit"]["excitation"]]
    fit = cfg["fit"]
    fits = extraction.fit_dataset(moments, t0=excitation.end_time(spec),
                                  options={k: fit[k] for k in ("method", "loss", "ftol", "xtol", "max_nfev")},
                                  min_r2=fit["min_r2"])
    eq = cfg["equivalent"]
    tank = Tank(**cfg["tank"])
    params = extraction.parameters_dataset(moments, fits, tank=tank, spec=spec, methods=["constrained"],
                                           options={"loss": eq["loss"], "max_nfev": eq["max_nfev"]},
                                           min_r2=fit["min_r2"], max_dt=eq["max_dt"], heights=eq["heights"])
    return params.sel({"identification": "constrained"}), theory.first_mode_parameters(FILLS, tank)


def test_identified_fills_are_the_shipped_ones(shipped):
    params, _ = shipped
    np.testing.assert_allclose(params.fill.values, FILLS)


@pytest.mark.parametrize("fill", sorted(TOLERANCE))
def test_constrained_fit_recovers_linear_theory(shipped, fill):
    params, th = shipped
    p, t = params.sel(fill=fill), th.sel(fill=fill)
    d_omega, d_mass = TOLERANCE[fill]
    assert abs(float(p.natural_frequency / t.natural_frequency) - 1) <= d_omega
    assert abs(float(p.sloshing_mass / t.sloshing_mass) - 1) <= d_mass
    assert bool(p.usable), str(p.flags.values)


@pytest.mark.parametrize("fill", sorted(HIGH_FILL_MASS))
def test_high_fill_sloshing_mass_falls_below_theory(shipped, fill):
    params, th = shipped
    identified, theory_kg = HIGH_FILL_MASS[fill]
    assert float(params.sloshing_mass.sel(fill=fill)) == pytest.approx(identified, abs=0.5)  # README's digits
    assert float(th.sloshing_mass.sel(fill=fill)) == pytest.approx(theory_kg, abs=0.5)


def test_cfd_damping_is_light_up_to_60_percent(shipped):
    # README: 0.001-0.005 up to 60 % fill, 0.03-0.07 at 80-90 %; theory's laminar estimate 3e-4 to 3e-3
    params, th = shipped
    low = params.damping_ratio.sel(fill=FILLS[:6]).values
    assert np.all((low >= 0.001 - 5e-4) & (low <= 0.005 + 5e-4)), low
    high = params.damping_ratio.sel(fill=[0.8, 0.9]).values
    assert np.all((high >= 0.03 - 5e-3) & (high <= 0.07 + 5e-3)), high
    zeta = th.damping_ratio.values
    assert np.all((zeta >= 2.5e-4) & (zeta <= 3.5e-3)), zeta
