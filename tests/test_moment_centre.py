"""Moments moved to the tank bottom centre (datasets.<name>.moment_about), checked on a rigid full tank."""

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from sloshride import config, config_checks, io
from sloshride.io import moment_centre
from sloshride.stages import extraction

R, RHO, G = 0.3, 1000.0, 9.81


def wall_loads(accel, about, n=20000):
    """Liquid force (F_y, F_z) on the wall of a full rigid tank, and its x-moment about `about`, by quadrature.

    In the tank frame accelerating at `accel` along +y the pressure is p = -rho (accel y + g (z - 2R)),
    zero at the top; the wall point r(theta) = (R sin theta, R - R cos theta) carries p n ds with the
    outward normal n = (sin theta, -cos theta), ds = R dtheta (per metre of tank).
    """
    th = (np.arange(n) + 0.5) * 2 * np.pi / n
    y, z = R * np.sin(th), R - R * np.cos(th)
    p = -RHO * (accel * y + G * (z - 2 * R))
    fy, fz = p * np.sin(th) * R * 2 * np.pi / n, -p * np.cos(th) * R * 2 * np.pi / n
    mx = (y - about[0]) * fz - (z - about[1]) * fy
    return fy.sum(), fz.sum(), mx.sum()


@pytest.mark.parametrize("about", [(0.0, R), (0.12, 0.05), (-0.2, 0.5)])
def test_rigid_full_tank_transfer_matches_the_moment_about_the_bottom(about):
    fy, fz, m_about = wall_loads(accel=5.0, about=about)
    _, _, m_bottom = wall_loads(accel=5.0, about=(0.0, 0.0))
    moved = moment_centre.moment_about_bottom_centre(np.array([m_about]), np.array([fy]), np.array([fz]), about)
    np.testing.assert_allclose(moved, [m_bottom], rtol=1e-9)


def test_rigid_full_tank_closed_forms():
    fy, fz, m_axis = wall_loads(accel=5.0, about=(0.0, R))
    mass = RHO * np.pi * R**2
    np.testing.assert_allclose([fy, fz], [-mass * 5.0, -mass * G], rtol=1e-6)  # the liquid's weight and inertia
    assert abs(m_axis) < 1e-9 * mass * G * R  # pressure acts through the axis
    _, _, m_bottom = wall_loads(accel=5.0, about=(0.0, 0.0))
    np.testing.assert_allclose(m_bottom, mass * 5.0 * R, rtol=1e-6)  # -R F_y


def test_named_centres():
    assert moment_centre.centre_in_tank_frame("axis", R) == (0.0, R)
    assert moment_centre.centre_in_tank_frame("bottom_centre", R) == (0.0, 0.0)
    assert moment_centre.centre_in_tank_frame([0.1, 0.2], R) == (0.1, 0.2)
    with pytest.raises(ValueError, match="moment_about = 'top' is not allowed; allowed: bottom_centre, axis"):
        moment_centre.centre_in_tank_frame("top", R)


HEAD = "# {kind}\n# CofR : (0 0 0.3)\n#\n# Time\ttotal_x\ttotal_y\ttotal_z\tpressure_x\tpressure_y\tpressure_z" \
       "\tviscous_x\tviscous_y\tviscous_z\n"


def _write(path, kind, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEAD.format(kind=kind) + "".join(
        f"{t}\t{x}\t{y}\t{z}\t{x}\t{y}\t{z}\t0\t0\t0\n" for t, (x, y, z) in rows))
    return path


def test_collect_moments_moves_esi_moments_about_the_axis(tmp_path):
    t = np.round(0.01 * np.arange(1, 31), 6)
    mx, fy, fz = np.sin(t), 100 * np.cos(t), -900.0 + t
    m = _write(tmp_path / "fill_0.500" / "moment.dat", "Moment", [(a, (b, 0, 0)) for a, b in zip(t, mx)])
    _write(tmp_path / "fill_0.500" / "force.dat", "Force", [(a, (0, b, c)) for a, b, c in zip(t, fy, fz)])
    ds = extraction.collect_moments([str(m)], [0.5], fmt="auto", time_column=None, moment_column="total_x",
                                    moment_sign=-1.0, attrs={}, resample_dt=0.01, moment_about="axis", axis_height=R)
    expected = -(mx - R * fy)  # M_x,O = M_x,C + 0 F_z - R F_y, then the sign
    np.testing.assert_allclose(ds.moment.sel(fill=0.5).values, np.interp(ds.time.values, t, expected), rtol=1e-12)
    record = json.loads(ds.attrs["read_decisions"])[0]
    assert record["header_centre"] == [0.0, 0.0, 0.3]
    assert "force.dat" in record["notes"][-1]
    assert json.loads(ds.attrs["moment_about"])["centre_tank_frame_m"] == [0.0, R]


def test_transfer_without_forces_is_an_error(tmp_path):
    t = 0.01 * np.arange(1, 31)
    m = _write(tmp_path / "moment.dat", "Moment", [(a, (1, 0, 0)) for a in t])
    with pytest.raises(io.InputError, match=r"moment.dat, line 4: moment_about = 'axis': the moment cannot be moved.*"
                                            r"force.dat \(not found\).*`forces`"):
        extraction.collect_moments([str(m)], [0.5], fmt="auto", time_column=None, moment_column="total_x",
                                   moment_sign=1.0, attrs={}, moment_about="axis", axis_height=R)
    fluent = tmp_path / "m.out"
    fluent.write_text('"m"\n("Time Step" "moment-1" "flow-time")\n' + "".join(f"{k} 1 {a}\n" for k, a in enumerate(t)))
    with pytest.raises(io.InputError,
                       match=r"m.out, line 2: moment_about = \[0.1, 0.2\]: .*`force_columns: \[F_y, F_z\]`"):
        extraction.collect_moments([str(fluent)], [0.5], fmt="auto", time_column=None, moment_column=None,
                                   moment_sign=1.0, attrs={}, moment_about=[0.1, 0.2], axis_height=R)


@pytest.mark.parametrize("key, value, match", [
    ("moment_about", "top", r"datasets.openfoam.moment_about = 'top': .*does not match.*bottom_centre, axis"),
    ("moment_about", [0.1], r"datasets.openfoam.moment_about: .*too short"),
    ("run", "second", r"datasets.openfoam.run = 'second': .*last, first or a 0-based index"),
    ("run", -1, r"datasets.openfoam.run = -1: .*minimum"),
])
def test_config_keys_name_what_is_allowed(key, value, match):
    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((root / "config.yaml").read_text())
    cfg["datasets"]["openfoam"][key] = value
    with pytest.raises(config.ConfigError, match=match):
        config_checks.validate(cfg, config.load_schema(root / "workflow/schemas/config.schema.yaml"))
    cfg["datasets"]["openfoam"][key] = [0.0, 0.3] if key == "moment_about" else "last"
    config_checks.validate(cfg, config.load_schema(root / "workflow/schemas/config.schema.yaml"))
