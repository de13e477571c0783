"""Roll stability: exact liquid shift, quasi-static thresholds, lateral half-car, manoeuvres, the stage's files."""

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import ROOT, circular_wall_liquid, run_snakemake

from sloshride import GRAVITY, config, config_checks
from sloshride.stages import rollover as stage
from sloshride.tank import Tank
from sloshride.vehicle import halfcar, manoeuvres, rollover, simulate

TANK = Tank(radius=0.3, length=1.0, density=1000.0)
VEHICLE = halfcar.VehicleParameters.from_config()
STIFF = halfcar.VehicleParameters.from_config(suspension_stiffness=1e12, tyre_stiffness=1e12)
FILLS = (0.1, 0.3, 0.5, 0.7, 0.9)
EPS = np.finfo(float).eps


def spec(kind, **keys):
    """A manoeuvre of `kind` with the schema's defaults (as the config gives it to the stage)."""
    return config.with_defaults({"m": {"type": kind, **keys}}, config.block_schema("manoeuvres"))["m"]


def liquid(fill):
    """A circular-wall equivalent model (h0 = R, h1 = R - g/omega^2) with 40 % of the liquid sloshing at 5.5 rad/s."""
    return circular_wall_liquid(TANK, fill, share=0.4, omega=5.5, xi=0.02)


# --- the exact liquid shift of the circular section


def _grid_centroid(fill, angle, n=1500):
    """Centroid of the liquid by integration over a grid: points of the disc beyond the free surface, which is
    normal to the effective gravity g = (sin a, -cos a) at the distance R - H from the axis (an independent solver)."""
    r = TANK.radius
    x = (np.arange(n) + 0.5) / n * 2 * r - r
    y, z = np.meshgrid(x, x)
    g = np.array([np.sin(angle), -np.cos(angle)])
    inside = (y**2 + z**2 <= r**2) & (y * g[0] + z * g[1] >= r - 2 * r * fill)
    return y[inside].mean(), z[inside].mean() + r  # heights above the bottom O


@pytest.mark.parametrize("fill", (0.1, 0.5, 0.8))
@pytest.mark.parametrize("angle", (0.0, 0.4, -1.0))
def test_tilted_centroid_against_grid_integration(fill, angle):
    y, z = TANK.tilted_liquid_centroid(fill, angle)
    y_ref, z_ref = _grid_centroid(fill, angle)
    # grid of 0.4 mm cells: the centroid of the pixelated region is within a small fraction of a cell
    assert abs(y - y_ref) < 1e-4 and abs(z - z_ref) < 1e-4


def test_tilted_centroid_on_a_circle_about_the_axis():
    angles = np.linspace(-1.5, 1.5, 31)
    for fill in np.linspace(0.05, 0.95, 19):
        y, z = TANK.tilted_liquid_centroid(fill, angles)
        d = TANK.radius - float(TANK.centroid_height(fill))
        np.testing.assert_allclose(np.hypot(y, z - TANK.radius), d, rtol=0, atol=10 * EPS)
        assert np.all(np.sign(y) == np.sign(angles))  # the liquid runs with the effective gravity
    y, z = TANK.tilted_liquid_centroid(0.5, 0.7)
    assert np.hypot(y, z - TANK.radius) == pytest.approx(4 * TANK.radius / (3 * np.pi), rel=1e-14)
    y, z = TANK.tilted_liquid_centroid(1.0, 0.7)
    assert (y, z) == (0.0, TANK.radius)  # a full tank shifts nothing


# --- quasi-static thresholds


@pytest.mark.parametrize("raised", (False, True))
@pytest.mark.parametrize("fill", FILLS)
def test_rigid_stiff_vehicle_has_the_closed_form_threshold(fill, raised):
    keys = {"tank_height": 0.3, "frame_cog_height": 0.2, "roll_centre_height": 0.7} if raised else {}
    stiff = halfcar.VehicleParameters.from_config(suspension_stiffness=1e12, tyre_stiffness=1e12, **keys)
    h = float(TANK.centroid_height(fill))
    closed = rollover.rigid_threshold(stiff, float(TANK.liquid_mass(fill)), h)
    # by hand: T / (2 h_cg) with h_cg of frame, liquid and unsprung masses above the ground
    m, p = float(TANK.liquid_mass(fill)), stiff.roll_centre_height
    masses = [stiff.sprung_mass, m, 2 * stiff.unsprung_mass]
    heights = [p + stiff.frame_cog_height, p + stiff.tank_height + h, stiff.unsprung_mass_height]
    assert closed == pytest.approx(stiff.track_width / (2 * np.dot(masses, heights) / sum(masses)), rel=1e-14)
    rigid = rollover.liquid_model("rigid", TANK, fill)
    # compliance 1/k = 1e-12 m/N against loads of 1e3 N: a relative effect of about 1e-8
    assert rollover.static_rollover_threshold(stiff, rigid) == pytest.approx(closed, rel=1e-7)
    assert rollover.tilt_table_angle(stiff, rigid) == pytest.approx(np.degrees(np.arctan(closed)), rel=1e-7)


def test_compliance_and_liquid_lower_the_threshold_most_at_intermediate_fill():
    reduction = []
    for fill in np.linspace(0.05, 0.95, 19):
        rigid = rollover.static_rollover_threshold(VEHICLE, rollover.liquid_model("rigid", TANK, fill))
        exact = rollover.static_rollover_threshold(VEHICLE, rollover.liquid_model("exact", TANK, fill))
        stiff = rollover.static_rollover_threshold(STIFF, rollover.liquid_model("rigid", TANK, fill))
        assert exact < rigid < stiff
        reduction.append(1 - exact / rigid)
    worst = int(np.argmax(reduction))
    assert 0 < worst < 18  # neither end: the tank-vehicle literature's intermediate fill


def test_full_tank_exact_equals_rigid():
    exact, rigid = (rollover.static_rollover_threshold(VEHICLE, rollover.liquid_model(m, TANK, 1.0))
                    for m in ("exact", "rigid"))
    assert exact == pytest.approx(rigid, rel=1e-12)


@pytest.mark.parametrize("fill", FILLS)
def test_pendulum_static_limit_is_the_exact_shift(fill):
    lq = liquid(fill)
    for kinematics in rollover.KINEMATICS:
        exact, pendulum = (rollover.static_rollover_threshold(VEHICLE, rollover.liquid_model(m, TANK, fill, lq),
                                                               kinematics=kinematics) for m in ("exact", "pendulum"))
        # the metacentric distance by a central difference: relative error METACENTRE_STEP^2 / 6 ~ 2e-11
        assert pendulum == pytest.approx(exact, rel=1e-9)
    m_p, length, pivot = rollover.pendulum_parameters(TANK, fill, lq)
    assert length == pytest.approx(GRAVITY / 5.5**2, rel=1e-14) and pivot == pytest.approx(TANK.radius, rel=1e-9)
    d = TANK.radius - float(TANK.centroid_height(fill))
    assert m_p * length == pytest.approx(float(TANK.liquid_mass(fill)) * d, rel=1e-9)


def test_sign_outside_wheel_carries_more_load():
    for model in ("rigid", "exact"):
        eq = rollover.equilibrium(VEHICLE, rollover.liquid_model(model, TANK, 0.5), lateral=0.2 * GRAVITY)
        assert eq.tyre_load_left > eq.tyre_load_right  # a turn towards +y: the left wheel is outside
        assert eq.roll_angle > 0 and eq.liquid_tilt < 0  # the body leans out, the liquid runs out
        mirror = rollover.equilibrium(VEHICLE, rollover.liquid_model(model, TANK, 0.5), lateral=-0.2 * GRAVITY)
        assert mirror.tyre_load_right == pytest.approx(eq.tyre_load_left, rel=1e-12)
        assert mirror.roll_angle == pytest.approx(-eq.roll_angle, rel=1e-9)


def test_slope_limit_is_zero_on_the_tilt_table_angle_and_the_threshold_on_level_ground():
    lq = rollover.liquid_model("exact", TANK, 0.4)
    tilt = rollover.tilt_table_angle(VEHICLE, lq)
    assert abs(rollover.slope_limit(VEHICLE, lq, tilt)) < 1e-9
    assert rollover.slope_limit(VEHICLE, lq, 0.0) == pytest.approx(rollover.static_rollover_threshold(VEHICLE, lq),
                                                                    rel=1e-10)
    assert rollover.slope_limit(VEHICLE, lq, tilt + 2.0) < 0 < rollover.slope_limit(VEHICLE, lq, tilt - 2.0)


def test_unstable_body_is_an_error_not_a_threshold():
    soft = halfcar.VehicleParameters.from_config(suspension_stiffness=500.0, tank_height=1.5)
    with pytest.raises(ValueError, match="statically unstable in roll"):
        rollover.static_rollover_threshold(soft, rollover.liquid_model("rigid", TANK, 0.9))


# --- the lateral half-car


@pytest.mark.parametrize("slosh", (False, True))
def test_zero_lateral_input_reproduces_the_road_only_model(slosh):
    lq = liquid(0.5)
    road_only = halfcar.build_system(VEHICLE, lq, slosh=slosh)
    lateral = halfcar.build_system(VEHICLE, lq, slosh=slosh, lateral=True)
    np.testing.assert_array_equal(lateral.a, road_only.a)
    np.testing.assert_array_equal(lateral.road_input[:, :2], road_only.road_input)
    t = np.arange(4000) * 1e-3
    road = np.zeros((1, 2, t.size))
    road[0, 0] = np.where((t > 1.0) & (t < 1.3), 0.1 * (1 - np.cos(2 * np.pi * (t - 1.0) / 0.3)), 0.0)  # lifts
    a = simulate.simulate(road_only, road, 1e-3, tyre_contact="unilateral")
    b = simulate.simulate(lateral, np.concatenate([road, np.zeros((1, 1, 4000))], axis=1), 1e-3,
                          tyre_contact="unilateral")
    assert a["tyre_contact_left"].min() == 0 or a["tyre_contact_right"].min() == 0
    for name in a:
        scale = np.nanmax(np.abs(a[name])) or 1.0
        # the same products with one more (zero) input column: round-off of ~1e3 operations at most
        np.testing.assert_allclose(b[name], a[name], rtol=0, atol=1e-11 * scale, err_msg=name)


RAISED = halfcar.VehicleParameters.from_config(tank_height=0.3, frame_cog_height=0.2, roll_centre_height=0.7)


@pytest.mark.parametrize("vehicle", (VEHICLE, RAISED), ids=("default", "raised"))
@pytest.mark.parametrize("fill", FILLS)
def test_frozen_liquid_static_limit_of_the_dynamic_model_is_rigid(fill, vehicle):
    system = halfcar.build_system(vehicle, liquid(fill), slosh=False, lateral=True)
    rigid = rollover.static_rollover_threshold(vehicle, rollover.liquid_model("rigid", TANK, fill))
    # the same linear statics solved two ways (5x5 solve against Brent's method to 1e-12)
    assert manoeuvres.linear_static_threshold(system) == pytest.approx(rigid, rel=1e-10)


@pytest.mark.parametrize("vehicle", (VEHICLE, RAISED), ids=("default", "raised"))
def test_circular_wall_equivalent_static_limit_is_the_exact_liquid(vehicle):
    """With h0 = R and h1 = R - g/omega^2 the linear model's liquid acts at the tank axis, as the exact shift."""
    for fill in FILLS:
        system = halfcar.build_system(vehicle, liquid(fill), slosh=True, lateral=True)
        exact = rollover.static_rollover_threshold(vehicle, rollover.liquid_model("exact", TANK, fill))
        # the exact liquid's weight line passes the axis: its moment is -m R g_y, linear in a and in the roll,
        # which is the linear model's with these heights for any m1 (docs/model/rollover.md)
        assert manoeuvres.linear_static_threshold(system) == pytest.approx(exact, rel=1e-10)


# --- manoeuvres and the dynamic threshold


def _dynamic(system, spec_, *, dt=0.005, tolerance=1e-4):
    _, shape = stage.manoeuvre_settings(spec_, settle=3.0, dt=dt)

    def lifts(a):
        return manoeuvres.lowest_tyre_load([system] * a.size, manoeuvres.inputs(shape, a, slope=spec_["slope"]),
                                           dt, hold="foh") <= 0
    return manoeuvres.bisect_threshold(lifts, 1, upper=1.0, tolerance=tolerance)


def consistent_liquid(fill, omega=5.5):
    """A circular-wall equivalent whose static shift is the exact one: m1 g / omega^2 = m (R - h_c)."""
    d = TANK.radius - float(TANK.centroid_height(fill))
    return circular_wall_liquid(TANK, fill, share=d * omega**2 / GRAVITY, omega=omega, xi=0.02)


@pytest.mark.parametrize("slosh", (False, True))
def test_steady_ramp_threshold_is_the_quasi_static_one(slosh):
    for fill in (0.3, 0.7):
        lq = consistent_liquid(fill)
        system = halfcar.build_system(VEHICLE, lq, slosh=slosh, lateral=True)
        lo, hi = _dynamic(system, spec("steady_ramp"))
        model = "equivalent" if slosh else "rigid"
        static = rollover.static_rollover_threshold(VEHICLE, rollover.liquid_model(model, TANK, fill, lq))
        assert hi[0] - lo[0] <= 1e-4
        assert hi[0] == pytest.approx(static, rel=0.01)  # the check
        # against the dynamic model's own static limit: the ramp's lag (2 zeta / (omega t) ~ 1e-3) and the step
        assert hi[0] == pytest.approx(manoeuvres.linear_static_threshold(system), rel=2e-3)


def test_bisection_is_zero_where_a_wheel_lifts_without_the_manoeuvre():
    lo, hi = manoeuvres.bisect_threshold(lambda a: a >= np.array([0.0, 0.3]), 2, upper=1.0, tolerance=1e-3)
    assert lo[0] == hi[0] == 0.0 and lo[1] < 0.3 <= hi[1] and hi[1] - lo[1] <= 1e-3


def test_bisection_agrees_with_superposition():
    """The half-car is linear until a wheel lifts: the threshold is min F_s / max(-load per unit amplitude)."""
    system = halfcar.build_system(VEHICLE, liquid(0.5), slosh=True, lateral=True)
    s = spec("lane_change")
    _, shape = stage.manoeuvre_settings(s, settle=3.0, dt=0.005)
    out = simulate.simulate(system, manoeuvres.inputs(shape, np.array([1.0]), slope=0.0), 0.005, hold="foh")
    per_g = np.stack([out["tyre_load_dynamic_left"][0], out["tyre_load_dynamic_right"][0]])
    closed = np.min(system.static_tyre_load[:, None] / np.where(per_g < 0, -per_g, np.nan), initial=np.inf,
                    where=per_g < 0)
    lo, hi = _dynamic(system, s, tolerance=1e-5)
    assert lo[0] < closed <= hi[0]


def test_left_and_right_manoeuvres_mirror():
    system = halfcar.build_system(VEHICLE, liquid(0.5), slosh=True, lateral=True)
    runs = {}
    for direction in ("right", "left"):
        s = spec("path_change", direction=direction)
        _, shape = stage.manoeuvre_settings(s, settle=2.0, dt=0.005)
        runs[direction] = simulate.simulate(system, manoeuvres.inputs(shape, np.array([0.3]), slope=0.0), 0.005,
                                            hold="foh", tyre_contact="unilateral")
    r, left = runs["right"], runs["left"]
    assert r["tyre_contact_right"].min() == 0  # 0.3 g lifts a wheel: the switched path is mirrored too
    scale = np.abs(r["roll_angle"]).max()
    np.testing.assert_allclose(left["roll_angle"], -r["roll_angle"], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(left["slosh_displacement"], -r["slosh_displacement"], rtol=0,
                               atol=1e-9 * np.abs(r["slosh_displacement"]).max())
    np.testing.assert_allclose(left["load_transfer_ratio"], -r["load_transfer_ratio"], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(left["tyre_contact_left"], r["tyre_contact_right"])


def test_headland_turn_loads_the_outside_wheel():
    system = halfcar.build_system(VEHICLE, liquid(0.5), slosh=True, lateral=True)
    s = spec("headland_turn")
    t, shape = stage.manoeuvre_settings(s, settle=2.0, dt=0.005)
    out = simulate.simulate(system, manoeuvres.inputs(shape, np.array([0.1]), slope=0.0), 0.005, hold="foh")
    held = (t > manoeuvres.LEAD + s["ramp"] + 1.0) & (t < manoeuvres.LEAD + s["ramp"] + s["hold"])
    assert np.all(out["load_transfer_ratio"][0, held] < 0)  # (F_zR - F_zL) < 0: the left (outer) wheel loaded
    assert np.all(out["roll_angle"][0, held] > 0)


@pytest.mark.parametrize("kind", manoeuvres.MANOEUVRE_TYPES)
def test_manoeuvre_shapes_have_unit_peak_and_start_at_rest(kind):
    s = spec(kind)
    t = np.arange(0, manoeuvres.manoeuvre_duration(s, 1.0), 1e-3)
    shape = manoeuvres.lateral_shape(s, t)
    assert np.max(np.abs(shape)) == pytest.approx(1.0, abs=1e-5)
    assert np.all(shape[t <= manoeuvres.LEAD] == 0)
    if kind != "steady_ramp":
        assert abs(shape[-1]) < 1e-12  # over by the end
    if kind in ("path_change", "lane_change"):
        # one (two opposite) full sine period(s): the lateral velocity returns to 0, the heading is the old one
        velocity = np.cumsum(shape) * 1e-3
        assert abs(velocity[-1]) < 1e-3 * np.max(np.abs(velocity))
    if kind == "lane_change":  # and the lateral offset returns to 0: back in the original lane
        offset = np.cumsum(np.cumsum(shape)) * 1e-6
        assert abs(offset[-1]) < 1e-3 * np.max(np.abs(offset))


def test_config_rejects_an_unknown_manoeuvre_type():
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["manoeuvres"] = {"swerve": {"type": "slalom"}}
    with pytest.raises(config.ConfigError, match="manoeuvres.swerve"):
        config_checks.validate(cfg, config.load_schema())


def test_stage_histories_lie_just_below_the_threshold():
    specs = {"path_change": spec("path_change"), "headland_turn": spec("headland_turn", direction="left")}
    thresholds, below, hist = stage.dynamic_thresholds(
        VEHICLE, [liquid(0.5)], specs, dt=0.01, settle=1.0, tolerance=0.004, max_amplitude=1.0,
        gravity_roll_stiffness=True, fixed_liquid_inertia="point_mass")
    assert np.all((thresholds - below > 0) & (thresholds - below <= 0.004))
    for i, name in enumerate(specs):
        ltr = hist[name]["load_transfer_ratio"]
        assert np.nanmax(np.abs(ltr)) < 1.0 and np.nanmax(np.abs(ltr)) > 0.95  # close to lift-off, not past it
        assert np.all(hist[name]["tyre_contact_left"] == 1) and np.all(hist[name]["tyre_contact_right"] == 1)
        assert np.max(np.abs(hist[name]["lateral_acceleration"]), axis=1) == pytest.approx(
            below[i].ravel() * GRAVITY, rel=2e-4)  # the samples miss the sine's crest by 1 - cos(pi dt / P) ~ 8e-5


def test_class_e_road_on_a_side_slope_lowers_the_threshold():
    roads = {"iso_E": {"type": "iso8608", "class": "E", "seed": 8608, "coherence": "isotropic"}}
    specs = {"flat": spec("headland_turn"), "slope": spec("headland_turn", slope=10.0),
             "rough_slope": spec("headland_turn", slope=10.0, road="iso_E")}
    thresholds, _, hist = stage.dynamic_thresholds(
        VEHICLE, [liquid(0.5)], specs, dt=0.01, settle=1.0, tolerance=0.002, max_amplitude=1.0,
        gravity_roll_stiffness=True, fixed_liquid_inertia="point_mass", roads=roads)
    flat, slope, rough = thresholds[:, 0, 1]
    # the slope adds about g sin(10 deg) = 0.17 g of lateral gravity and takes g (1 - cos) of the normal one;
    # class E across it lifts a wheel without any turn: threshold 0
    assert slope < flat - 0.1 and rough == 0.0
    assert np.abs(hist["rough_slope"]["road_left"]).max() > 0.01 and not np.any(hist["slope"]["road_left"])


def test_a_manoeuvre_road_must_be_a_configured_road(tmp_path):
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    assert manoeuvres.config_problems(cfg, "config.yaml") == []
    cfg["manoeuvres"] = {"turn": {"type": "headland_turn", "road": "iso_X"}}
    assert manoeuvres.config_problems(cfg, "config.yaml") == [
        "config.yaml: manoeuvres.turn.road = 'iso_X' is not a key of roads; allowed: bump, iso_E, iso_E_independent"]
    # the whole-config check names it too (sloshride check and the workflow's start)
    with pytest.raises(config.ConfigError, match=r"manoeuvres\.turn\.road = 'iso_X' is not a key of roads"):
        config_checks.validate(cfg, config.load_schema())
    # the workflow stops before any job
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    proc = run_snakemake(tmp_path, "-n", "--configfile", str(path))
    assert proc.returncode != 0 and "manoeuvres.turn.road = 'iso_X' is not a key of roads" in proc.stdout + proc.stderr


# --- the stage's results (pipeline fixture, test config)


def test_results_are_self_describing(workdir):
    for source in ("theory", "paper_table4"):
        ds = xr.open_dataset(workdir / f"results/rollover/{source}.nc")
        h = xr.open_dataset(workdir / f"results/rollover/{source}_histories.nc")
        assert list(ds.liquid_model.values) == list(rollover.LIQUID_MODELS)
        assert ds.static_rollover_threshold.attrs["units"] == "g"
        assert ds.tilt_table_angle.attrs["units"] == "deg"
        for d in (ds, h):
            for name in [*d.data_vars, *d.coords]:
                assert "long_name" in d[name].attrs and "units" in d[name].attrs, (source, name)
            assert "roll_centre_height" in d.attrs["vehicle"]
        dyn = ds.dynamic_rollover_threshold.sel(fill=0.5)
        assert np.all(np.isfinite(dyn)) and ds.bisection_tolerance_g == 0.005
        static = ds.static_rollover_threshold.sel(fill=0.5)
        assert float(dyn.sel(manoeuvre="steady_ramp", slosh=0)) == pytest.approx(
            float(static.sel(liquid_model="rigid")), rel=0.02)
        # histories at the bisection's last amplitude without lift-off: just below the reported threshold
        tol = ds.bisection_tolerance_g
        gap = (ds.dynamic_rollover_threshold.sel(fill=h.fill) - h.amplitude).values
        assert np.all((gap > 0) & (gap <= tol * (1 + 1e-12)))
        assert np.nanmax(np.abs(h.load_transfer_ratio.values)) < 1.0
