"""Tests of the OpenFOAM stage: case generator, post-processor and the committed raw data.

Only `test_similarity_two_scales_openfoam` and `test_parallel_run_matches_serial_openfoam`
need OpenFOAM (skipped without ``interFoam``, the latter also without ``mpirun``, on
PATH); everything else runs in about a second.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import largest_line_above

from sloshride import GRAVITY
from sloshride.cfd.case import (
    CaseSpec,
    Similarity,
    acceleration_table,
    block_mesh_dict,
    clip_below,
    harmonic_acceleration,
    openfoam_spline,
    polygon_area,
    settings_from_config,
    solver_command,
    step_acceleration,
    surface_line_positions,
    write_case,
)
from sloshride.cfd.post import (
    FORCE_HEADER,
    MOMENT_COLUMN,
    MOMENT_SIGN,
    free_decay_fit,
    read_forces_dat,
    tipping_moment,
    write_forces_dat,
    zero_crossing_frequency,
)
from sloshride.tank import Tank, segment_area

RAW = Path(__file__).resolve().parents[1] / "data" / "raw" / "openfoam"
FILLS = [round(0.1 * k, 1) for k in range(1, 10)]
TANK = Tank(radius=0.3, length=1.0, density=1000.0)
STEP = {"acceleration": 5.0, "duration": 0.1}
HARMONIC = {"amplitude": 0.02, "frequency": 4.0}


def _spec(*, scale: float = 20.0, excitation: str = "step", fill: float = 0.5, **settings):
    params = STEP if excitation == "step" else HARMONIC if excitation == "harmonic" else {}
    return CaseSpec(radius=TANK.radius, length=TANK.length, density=TANK.density, fill=fill,
                    excitation=excitation, excitation_params=params,
                    settings=settings_from_config(scale=scale, **settings))


# --------------------------------------------------------------------------- similarity
@pytest.mark.parametrize("scale", [1.0, 7.0, 20.0])
def test_similarity_keeps_froude_and_reynolds(scale):
    # Exact identities: Fr = a T^2 / L and Re = L^2 / (nu T) of the model equal the physical ones.
    sim = Similarity(scale)
    length, period, nu, a = 0.3, 0.95, 1e-6, 5.0
    fr = a * float(sim.time(period)) ** 2 / float(sim.length(length))
    re_ = float(sim.length(length)) ** 2 / (float(sim.viscosity(nu)) * float(sim.time(period)))
    assert fr == pytest.approx(a * period**2 / length, rel=1e-12)
    assert re_ == pytest.approx(length**2 / (nu * period), rel=1e-12)


def test_force_factor_from_hydrostatic_weight():
    # The weight of the liquid (rho g A L) is a force every scale must map back exactly:
    # model weight = rho g (A s^2)(L s); per unit thickness rho g A s^2.
    sim = Similarity(13.0)
    area = float(segment_area(0.4, TANK.radius))
    weight = TANK.density * GRAVITY * area * TANK.length
    model = TANK.density * GRAVITY * area * sim.scale**2 * float(sim.length(TANK.length))
    assert model / sim.force_factor() == pytest.approx(weight, rel=1e-12)
    assert (TANK.density * GRAVITY * area * sim.scale**2 / sim.force_factor(per_unit_thickness=True)
            == pytest.approx(weight / TANK.length, rel=1e-12))
    # Moment of the weight about a point a lever arm R*s away: one more power of s.
    assert model * sim.length(TANK.radius) / sim.moment_factor() == pytest.approx(
        weight * TANK.radius, rel=1e-12)


def _read_entry(text: str, key: str) -> float:
    return float(re.search(rf"^\s*{key}\s+([-+0-9.eE]+);", text, re.M)[1])


def test_two_scales_write_the_same_physical_case(tmp_path):
    # Reading the written files back through each case's own similarity gives identical
    # physical inputs: end time, write interval, viscosities, radius, table.
    physical = []
    for s in (20.0, 40.0):
        case = write_case(_spec(scale=s), tmp_path / f"s{s:g}")
        control = (case / "system/controlDict").read_text()
        transport = (case / "constant/transportProperties").read_text()
        mesh = (case / "system/blockMeshDict").read_text()
        arcs = np.array([[float(v) for v in m.split()] for m in
                         re.findall(r"^\s+arc \d+ \d+ \(([-0-9.e ]+)\)", mesh, re.M)])
        table = np.array([[float(v) for v in re.sub(r"[()]", " ", row).split()]
                          for row in (case / "constant/acceleration.dat").read_text().splitlines()
                          if row.startswith("(") and len(row) > 2])
        nus = [float(v) for v in re.findall(r"nu\s+([-+0-9.eE]+);", transport)]
        physical.append({
            "end": _read_entry(control, "endTime") / math.sqrt(s),
            "write": _read_entry(control, "writeInterval") / math.sqrt(s),
            "nu": np.array(nus) / s**1.5,
            "radius": arcs[:, 2].max() / 2 / s,  # top of the circle is at z = 2 R
            "table_t": table[:, 0] / math.sqrt(s),
            "table_a": table[:, 2],
        })
    a, b = physical
    for key in ("end", "write", "radius"):
        assert a[key] == pytest.approx(b[key], rel=1e-9)  # 12-digit text output
    np.testing.assert_allclose(a["nu"], b["nu"], rtol=1e-9)
    np.testing.assert_allclose(a["table_t"], b["table_t"], rtol=1e-12, atol=1e-13)
    np.testing.assert_array_equal(a["table_a"], b["table_a"])
    assert a["radius"] == pytest.approx(TANK.radius, rel=1e-9)
    assert a["nu"] == pytest.approx([1e-6, 1.48e-5], rel=1e-9)


# --------------------------------------------------------------------------- excitation
def test_step_table_is_exact_at_solver_sample_times():
    spec = _spec(end_time=5.0)
    t, a = spec.table()
    assert t[0] == 0.0 and t[-2] == pytest.approx(5.0) and t[-1] > 5.0  # span + guard node
    h = spec.settings.step_spacing
    rng = np.random.default_rng(1)
    samples = np.concatenate([rng.uniform(0, 5, 2000), [0.0, 0.05, 0.1, 0.1 + 2 * h, 4.9, 5.0]])
    ringing = (samples > 0.1 - h) & (samples < 0.1 + 2 * h) & (samples != 0.1)
    got = openfoam_spline(samples[~ringing], t, a)
    # Exact (not approximate): the spline through constant nodes is the constant.
    np.testing.assert_array_equal(got, step_acceleration(samples[~ringing], **STEP, include_end=True))
    assert openfoam_spline([0.1], t, a)[0] == 5.0  # the step's last sample keeps the step value


def test_harmonic_table_matches_eq15_derivative():
    spec = _spec(excitation="harmonic", end_time=2.0)
    t, a = spec.table()
    x = np.linspace(0, 2.0, 5001)
    amp = HARMONIC["amplitude"] * (2 * np.pi * HARMONIC["frequency"]) ** 2
    err = np.abs(openfoam_spline(x, t, a) - harmonic_acceleration(x, **HARMONIC))
    # Catmull-Rom is third order: error <= (w h)^3 amp with w h = 2 pi / 200 per node interval.
    assert err.max() <= (2 * np.pi / spec.settings.points_per_period) ** 3 * amp
    # Eq. 15 itself: a = dv/dt of v = 0.16 pi cos(8 pi t), by central differences.
    tt, d = 0.37, 1e-6
    v = lambda s: 0.16 * np.pi * np.cos(8 * np.pi * s)  # noqa: E731
    assert float(harmonic_acceleration(tt, **HARMONIC)) == pytest.approx(
        (v(tt + d) - v(tt - d)) / (2 * d), rel=1e-6)  # central-difference truncation ~1e-9


def test_openfoam_spline_interpolates_nodes_and_lines():
    xs = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    np.testing.assert_allclose(openfoam_spline(xs, xs, xs**2), xs**2, atol=1e-14)
    x = np.linspace(0, 4, 41)  # a straight line on uniform nodes is reproduced exactly
    np.testing.assert_allclose(openfoam_spline(x, xs, 2 * xs + 1), 2 * x + 1, atol=1e-12)


# --------------------------------------------------------------------------- case files
def test_block_mesh_dict_structure_and_cell_count():
    spec = _spec(cell_size=0.01)
    text = block_mesh_dict(spec)
    n, m = spec.settings.mesh_divisions(TANK.radius)
    assert (n, m) == (round(1.21 * 0.3 / 0.01), round(0.5 * 0.3 / 0.01))
    hexes = re.findall(r"hex \(([\d ]+)\) \((\d+) (\d+) 1\)", text)
    assert len(hexes) == 5
    assert sum(int(a) * int(b) for _, a, b in hexes) == n * n + 4 * n * m
    assert len(re.findall(r"^\s+arc ", text, re.M)) == 8


def _foam_files(case: Path) -> dict[str, str]:
    return {str(f.relative_to(case)): f.read_text() for f in sorted(case.rglob("*")) if f.is_file()}


def test_decompose_par_dict_only_for_parallel_cases(tmp_path):
    serial = _foam_files(write_case(_spec(), tmp_path / "serial"))
    parallel = _foam_files(write_case(_spec(), tmp_path / "parallel", n_procs=3))
    assert "system/decomposeParDict" not in serial
    text = parallel.pop("system/decomposeParDict")
    # The decomposition is an execution choice: every other file is byte-identical.
    assert parallel == serial
    assert int(_read_entry(text, "numberOfSubdomains")) == 3
    assert re.search(r"^method\s+simple;", text, re.M)
    counts = [int(v) for v in re.search(r"^\s*n\s+\((\d+) (\d+) (\d+)\);", text, re.M).groups()]
    # OpenFOAM's simple method needs nx ny nz = numberOfSubdomains; one slab in x (the case is
    # one cell thick) and none across y (a cut at y = 0 runs along the central sampling line).
    assert counts == [1, 1, 3]


@pytest.mark.parametrize("n_procs", [0, -2, 1.5, True, "2"])
def test_bad_n_procs_raise(tmp_path, n_procs):
    with pytest.raises(ValueError, match=re.escape(f"cfd.n_procs={n_procs!r} must be an integer")):
        write_case(_spec(), tmp_path / "case", n_procs=n_procs)


def test_solver_command():
    assert solver_command(1, as_root=True) == "interFoam"
    cmd = solver_command(4, as_root=False).split()
    assert cmd[:3] == ["mpirun", "-np", "4"] and cmd[-2:] == ["interFoam", "-parallel"]
    assert "--allow-run-as-root" not in cmd  # OpenMPI refuses to run as root without it
    assert "--allow-run-as-root" in solver_command(4, as_root=True).split()


def test_missing_mpirun_stops_before_the_case_is_written(tmp_path):
    from sloshride.cfd.case import run_case

    bashrc = tmp_path / "bashrc"  # an environment in which no mpirun can be found
    bashrc.write_text(f"export PATH={tmp_path / 'empty'}\n")
    with pytest.raises(RuntimeError, match="n_procs=2 needs mpirun.*openmpi-bin"):
        run_case(_spec(), tmp_path / "case", log=tmp_path / "log", foam_bashrc=str(bashrc),
                 n_procs=2)
    assert not (tmp_path / "case").exists()


def test_clip_and_area():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert polygon_area(square) == pytest.approx(1.0)
    assert polygon_area(clip_below(square, 0.3)) == pytest.approx(0.3, rel=1e-12)
    assert polygon_area(clip_below(square, -1.0)) == 0.0


def test_surface_lines_symmetric_inside_tank():
    y = surface_line_positions(_spec())
    np.testing.assert_allclose(y, -y[::-1], atol=1e-15)
    assert np.all(np.abs(y) < TANK.radius)


def test_forces_format_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    frame = pd.DataFrame(rng.normal(size=(5, 10)),
                         columns=["time", "total_x", "total_y", "total_z", "pressure_x",
                                  "pressure_y", "pressure_z", "viscous_x", "viscous_y",
                                  "viscous_z"])
    frame["time"] = np.arange(5) * 0.1
    write_forces_dat(tmp_path / "m.dat", frame, title="Moment")
    assert (tmp_path / "m.dat").read_text().splitlines()[1] == FORCE_HEADER
    back = read_forces_dat(tmp_path / "m.dat")
    np.testing.assert_allclose(back.to_numpy(), frame.to_numpy(), rtol=1e-9, atol=1e-9)


def test_free_decay_fit_recovers_known_oscillation():
    t = np.linspace(0, 5, 2001)
    m = 3.0 + 80 * np.exp(-0.2 * (t - 0.1)) * np.cos(6.6 * (t - 0.1) + 0.4)
    omega, sigma, amp = free_decay_fit(t, m, t_start=0.1)
    assert (omega, sigma, amp) == pytest.approx((6.6, 0.2, 80.0), rel=1e-6)
    # Crossings of an undamped cosine (non-uniform samples like adaptive steps): the grid's
    # linear interpolation errs by O(dt^2), 1e-5 relative here.
    t = np.sort(np.random.default_rng(2).uniform(0, 5, 4000))
    assert zero_crossing_frequency(t, 2 + 50 * np.cos(6.6 * t + 1.0), t_start=0.15) == \
        pytest.approx(6.6, rel=1e-4)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"excitation": "ramp"}, "excitation='ramp'"),
    ({"fill": 1.2}, "is outside the allowed range [0, 1]"),
    ({"monitoring_times": (0.25,)}, "monitoring_times entry 0.25"),
    ({"write_interval": 0.03}, "step duration=0.1"),
    ({"scale": -1.0}, "scale=-1.0"),
])
def test_bad_inputs_raise(kwargs, match):
    with pytest.raises(ValueError, match=re.escape(match)):
        _spec(**kwargs)


def test_acceleration_table_rejects_bad_arguments():
    with pytest.raises(ValueError, match=re.escape("step_spacing=0.03 must divide duration=0.1")):
        acceleration_table("step", end_time=5.0, duration=0.1, acceleration=5.0, step_spacing=0.03)
    with pytest.raises(ValueError, match=re.escape("points_per_period=8 must be >= 16")):
        acceleration_table("harmonic", end_time=1.0, amplitude=0.02, frequency=4.0,
                           points_per_period=8)


def test_settings_from_config_rejects_unknown_key():
    assert settings_from_config({"monitoring_times": [0.3]}).monitoring_times == (0.3,)
    with pytest.raises(ValueError, match=r"cfd.settings: unknown key\(s\) meshsize; allowed: scale, cell_size"):
        settings_from_config({"meshsize": 1})


# --------------------------------------------------------------------------- committed data
def _committed(excitation: str) -> list[float]:
    """The committed fills of `excitation`: every one of FILLS, or the test fails (never an empty loop)."""
    present = [f for f in FILLS if (RAW / excitation / f"fill_{f:.3f}.dat").exists()]
    assert present == FILLS, f"data/raw/openfoam/{excitation}: missing fills {sorted(set(FILLS) - set(present))}"
    return present


def test_committed_step_files_exist_for_every_fill():
    for f in FILLS:
        for name in (f"fill_{f:.3f}.dat", f"force_{f:.3f}.dat", f"surface_{f:.3f}.csv"):
            assert (RAW / "step" / name).exists(), name
    assert (RAW / "PROVENANCE.md").exists()
    assert f"sloshride moment = -{MOMENT_COLUMN}" in (RAW / "PROVENANCE.md").read_text()


@pytest.mark.parametrize("excitation", ["step", "harmonic"])
def test_committed_moment_is_radius_times_force(excitation):
    for f in _committed(excitation):
        m = read_forces_dat(RAW / excitation / f"fill_{f:.3f}.dat")
        frc = read_forces_dat(RAW / excitation / f"force_{f:.3f}.dat")
        assert np.all(np.diff(m["time"]) > 0) and np.array_equal(m["time"], frc["time"])
        peak = np.abs(tipping_moment(m)).max()
        # Pressure on a chord face acts along its normal, which passes through the circle
        # centre: M_p = R F_p,y holds face by face; only round-off and the 11 written digits
        # remain: measured at most 2.3e-10 of the peak over all 18 cases; the README states 3e-10.
        np.testing.assert_allclose(MOMENT_SIGN * m["pressure_x"], TANK.radius * frc["pressure_y"],
                                   atol=3e-10 * peak)
        # Wall shear adds its own moment about the centre: laminar boundary-layer shear over
        # pressure scales as Re^-1/2 ~ 0.3 % at Re ~ 1e5, so 0.5 % of the peak bounds it.
        np.testing.assert_allclose(tipping_moment(m), TANK.radius * frc["total_y"],
                                   atol=5e-3 * peak)


def test_committed_step_first_mode_frequency():
    fills = _committed("step")
    omegas = []
    for f in fills:
        m = read_forces_dat(RAW / "step" / f"fill_{f:.3f}.dat")
        omegas.append(zero_crossing_frequency(m["time"].to_numpy(), tipping_moment(m),
                                              t_start=1.0))
    omegas = np.array(omegas)
    root = math.sqrt(GRAVITY / TANK.radius)
    # Linear potential theory: omega^2 R / g -> 1 as F -> 0 (a thin layer in a circular bowl
    # is a pendulum of length R) and grows monotonically with the fill (McIver 1989).
    assert np.all(omegas > root)
    assert np.all(np.diff(omegas) > 0)
    if 0.5 in fills:
        # Half full: omega^2 R / g = 1.3557 (Budiansky 1960; McIver 1989). 2 % allows for the
        # mesh (convergence study in docs/model/cfd.md: < 1 %) and finite amplitude.
        assert omegas[fills.index(0.5)] == pytest.approx(math.sqrt(1.3557) * root, rel=0.02)


def test_committed_step_frequency_is_just_below_linear_theory_at_every_fill():
    # README "The CFD stage": the CFD first-mode frequencies are 0.2-1.2 % below linear theory at every
    # fill (measured -0.25 % at 30 % to -1.15 % at 80 %). Theory is the independent FEM solution.
    from sloshride.theory.modes import first_mode_parameters
    theory = first_mode_parameters(FILLS, TANK).natural_frequency.values
    for f, w_theory in zip(_committed("step"), theory, strict=True):
        m = read_forces_dat(RAW / "step" / f"fill_{f:.3f}.dat")
        w = zero_crossing_frequency(m["time"].to_numpy(), tipping_moment(m), t_start=1.0)
        assert -0.012 <= w / w_theory - 1 <= -0.002, (f, w, w_theory)


def test_committed_harmonic_response_at_forcing_frequency():
    # Above 2 Hz the only sustained input is the 4 Hz forcing (first sloshing modes: 0.9-1.7
    # Hz); the 5 s record resolves 0.2 Hz, so the largest spectral line above 2 Hz must be at
    # 4.0 +- 0.2 Hz. A wrong table (e.g. Table 1's 2 Hz, or a period in model time) fails.
    for f in _committed("harmonic"):
        assert largest_line_above(RAW / "harmonic" / f"fill_{f:.3f}.dat") == pytest.approx(HARMONIC["frequency"],
                                                                                         abs=0.2), f


def test_committed_step_moment_at_onset_is_bounded_by_rigid_value():
    # At t = 0+ the liquid is at rest and only the impulsive (non-sloshing) mass m0 <= m
    # reacts: M(0+) = -m0 h0 a with h0 = R (shared conventions), so -m a R <= M(0+) < 0.
    # 1e-3 slack: the first sample is one time step (~1 ms) into the step.
    for f in _committed("step"):
        m = read_forces_dat(RAW / "step" / f"fill_{f:.3f}.dat")
        first = tipping_moment(m)[0]
        rigid = float(TANK.liquid_mass(f)) * STEP["acceleration"] * TANK.radius
        assert -rigid * (1 + 1e-3) <= first < 0, (f, first, rigid)


def test_committed_surface_conserves_liquid_area():
    for f in _committed("step"):
        s = pd.read_csv(RAW / "step" / f"surface_{f:.3f}.csv")
        assert list(s.columns) == ["time", "y", "elevation"]
        assert sorted(s["time"].unique()) == pytest.approx([0.3, 0.6, 0.9, 1.2, 1.5, 1.8])
        r = TANK.radius
        for t, g in s.groupby("time"):
            y = g["y"].to_numpy()
            bottom = r - np.sqrt(r**2 - y**2)
            area = np.sum(g["elevation"].to_numpy() - bottom) * (2 * r / y.size)
            # Midpoint rule over the 41 lines: on the initial (flat) state of every fill its
            # error is below 0.13 % of the segment area; a sloshing surface adds a similar
            # amount (0.2 % measured at F = 0.5). 1 % would catch a lost cell layer of liquid
            # at F = 0.5 (6.6 mm x 0.6 m = 2.8 % of the area).
            assert area == pytest.approx(float(segment_area(f, r)), rel=0.01), (f, t)
        assert np.all(s["elevation"] >= 0) and np.all(s["elevation"] <= 2 * r)


# --------------------------------------------------------------------------- OpenFOAM
@pytest.mark.slow
@pytest.mark.skipif(shutil.which("interFoam") is None,
                    reason="interFoam (OpenFOAM) is not on PATH; the similarity run needs it")
def test_similarity_two_scales_openfoam(tmp_path):
    from sloshride.cfd.case import run_case
    from sloshride.cfd.post import read_forces_dat as read
    from sloshride.cfd.post import to_physical_forces

    histories = []
    for s in (20.0, 40.0):
        spec = _spec(scale=s, cell_size=0.015, end_time=0.6, max_courant=1.0,
                     monitoring_times=(0.3,))
        run_case(spec, tmp_path / f"s{s:g}", log=tmp_path / f"s{s:g}.log")
        m = to_physical_forces(read(tmp_path / f"s{s:g}/postProcessing/forces/0/moment.dat"),
                               spec, kind="moment")
        histories.append((m["time"].to_numpy(), tipping_moment(m)))
    (t1, m1), (t2, m2) = histories
    grid = np.linspace(0.01, 0.6, 300)
    a, b = np.interp(grid, t1, m1), np.interp(grid, t2, m2)
    peak = np.abs(a).max()
    # Courant-controlled steps are scale-invariant, so the two discrete problems coincide up
    # to solver tolerances and round-off. Measured: 0.11 % of the peak by 0.6 s for s = 20 vs
    # 40 (0.41 % for 10 vs 20: the residual scale effect shrinks with s). 0.5 % keeps a
    # margin of 4 and still fails for any mis-scaled quantity (a wrong power of s is >= 100 %).
    assert np.abs(a - b).max() < 5e-3 * peak


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("interFoam") is None or shutil.which("mpirun") is None,
                    reason="interFoam (OpenFOAM) or mpirun (OpenMPI) is not on PATH")
def test_parallel_run_matches_serial_openfoam(tmp_path):
    from sloshride.cfd.case import run_case
    from sloshride.cfd.post import read_forces_dat as read
    from sloshride.cfd.post import surface_elevation, to_physical_forces

    spec = _spec(cell_size=0.015, end_time=0.5, monitoring_times=(0.3,))
    histories, surfaces = [], []
    for n in (1, 2):
        case, log = tmp_path / f"n{n}", tmp_path / f"n{n}.log"
        run_case(spec, case, log=log, n_procs=n)
        raw = case / "postProcessing/forces/0/moment.dat"
        times = [float(ln.split()[0]) for ln in raw.read_text().splitlines()
                 if ln.strip() and not ln.startswith("#")]
        # Written once, by the master: no rank's copy in the processor directories and no
        # time twice (except the first step, which the function object always writes twice).
        assert len(times) - len(set(times)) <= 1
        assert not list(case.glob("processor*/postProcessing"))
        m = to_physical_forces(read(raw), spec, kind="moment")
        histories.append((m["time"].to_numpy(), tipping_moment(m)))
        surfaces.append(surface_elevation(case, spec))
    text = (tmp_path / "n2.log").read_text()
    assert "Selecting decompositionMethod simple [2]" in text  # both tools logged in one file
    assert "### reconstructPar" in text and (tmp_path / "n2/processor1").is_dir()
    (t1, m1), (t2, m2) = histories
    grid = np.linspace(0.01, 0.5, 300)
    a, b = np.interp(grid, t1, m1), np.interp(grid, t2, m2)
    peak = np.abs(a).max()
    # Both runs solve the same discrete equations; the decomposition only changes the linear
    # solvers' path (DIC and Gauss-Seidel act per subdomain, so the iterations stop at other
    # iterates within the tolerances 1e-8 for U and p_rgh, 1e-9 for alpha) and the order of
    # the global sums. Measured: 5e-5 of the peak by 0.5 s. 1e-3 keeps a margin of 20 and
    # fails for any decomposition error: a rank's wall missing from the forces is ~50 %.
    assert np.abs(a - b).max() < 1e-3 * peak
    # Surface levels: measured 6e-6 m; 1e-4 m is 1/150 of a cell and fails for slices along
    # y, whose cut at y = 0 has both ranks report the central line's points (3 mm measured).
    np.testing.assert_allclose(surfaces[1]["elevation"], surfaces[0]["elevation"], atol=1e-4)
