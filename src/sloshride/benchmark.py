"""Benchmark: batched exact simulation against ``scipy.integrate.solve_ivp``.

Run ``python -m sloshride.benchmark``. The same 18 scenarios (fills 0.1, 0.5,
0.9 x slosh on/off x 3 roads, 10 s at dt = 1 ms) are simulated by
:func:`sloshride.vehicle.simulate.simulate` (FOH, all scenarios at once) and by
``solve_ivp`` (RK45, rtol 1e-6, one scenario at a time), and both are
compared with a fine reference (``solve_ivp`` DOP853, rtol 1e-12). Each road
is a sum of sinusoids with ISO 8608 class E amplitudes (0.05 to 3 cycles/m,
i.e. 0.07 to 4.2 Hz at 1.4 m/s), known analytically between samples, so the
solve_ivp runs integrate the exact input while the batched simulator sees
only its 1 ms samples. The errors printed are ``max |y - y_ref| / rms(y_ref)``
over all scenarios, for the body acceleration and the roll angle. The last
line is ``ratio=<scenario-seconds per wall-second, batched / solve_ivp>``.

The slosh parameters are illustrative (not the project's fitted values):
``omega1`` from the paper's Table 3 (5.75, 6.11, 6.62 rad/s), ``xi1 = 0.05``,
``m1 / m = 0.6, 0.4, 0.2``, ``h0 = R`` and ``h1 = R - g / omega1^2``.

``python -m sloshride.benchmark --sweep`` times one batch of a ride sweep
(:func:`sloshride.stages.sweep.simulate_batch`) in this process instead: by default
batch 0 of 4 of the config.yaml ``field`` sweep (fills 0.1-0.9 x classes A-E
x 4 speeds x 5 seeds x slosh off/on, 20 s at 1 ms: 250 scenarios) on the
paper's Table 4 parameters. It prints the wall and CPU time in simulation
(:func:`sloshride.vehicle.simulate._simulate_chunk`), in metrics
(:func:`sloshride.stages.ride.indicators`) and in the rest (roads, systems,
bookkeeping), the scenarios per second, and as its last line
``sim_fraction=<simulation wall time / total wall time>``.

``python -m sloshride.benchmark --rollover`` times the rollover stage's parts in this process
(:func:`time_rollover`): one quasi-static threshold per fill (0.1-0.9) and liquid model, and the dynamic
thresholds of the schema's default manoeuvres at five fills, slosh off and on (bisection to 0.001 g, dt 5 ms),
with the illustrative slosh parameters above. Its last line is ``static_ms=<mean ms per static threshold>``.

``python -m sloshride.benchmark --spectral`` times expected values by random-vibration theory
(:mod:`sloshride.vehicle.spectral`): one expected-r.m.s. point (every output, one fill, slosh state and speed), a
100 x 100 fill x speed map of expected r.m.s. values, and, side by side, the time-domain simulation of the same
point at the ensemble's N records of T s (``halfcar.ensemble`` defaults), linear and unilateral tyre.
"""

from __future__ import annotations

import os

# Small-matrix BLAS calls thrash when OpenBLAS spreads them over the two
# shared cores; both methods are timed single-threaded. Must precede numpy.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import platform
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from . import GRAVITY, config
from .stages import extraction, ride, sweep
from .tank import Tank
from .vehicle import simulate as simulate_module
from .vehicle.halfcar import (
    HalfCarSystem,
    LiquidParameters,
    VehicleParameters,
    build_system,
)
from .vehicle.simulate import equilibrium_state, simulate

FILLS = (0.1, 0.5, 0.9)
OMEGA1 = (5.75, 6.11, 6.62)
MASS_SHARE = (0.6, 0.4, 0.2)
SEEDS = (1, 2, 3)
DURATION, DT = 10.0, 1e-3
COMPARED = ("body_acceleration", "roll_angle")
#: ISO 8608 class E, Gd(n0) in m^3 at n0 = 0.1 cycles/m, waviness 2.
GD0_E, N0 = 4096e-6, 0.1


def scenarios(*, tank: Tank | None = None, vehicle: VehicleParameters | None = None,
              g: float = GRAVITY) -> tuple[list[HalfCarSystem], list[int]]:
    """The 18 benchmark systems and the road seed of each (default tank and vehicle: the config schema's, the
    paper's Table 1 and Table 7)."""
    tank = config.from_block(Tank, "tank") if tank is None else tank
    vehicle = VehicleParameters.from_config() if vehicle is None else vehicle
    systems, seeds = [], []
    for fill, omega, share in zip(FILLS, OMEGA1, MASS_SHARE):
        m1 = share * float(tank.liquid_mass(fill))
        liquid = LiquidParameters.from_tank(tank, fill, sloshing_mass=m1, stiffness=m1 * omega**2,
                                            damping=2 * 0.05 * omega * m1, fixed_height=tank.radius,
                                            sloshing_height=tank.radius - g / omega**2)
        for slosh in (True, False):
            for seed in SEEDS:
                systems.append(build_system(vehicle, liquid, slosh=slosh))
                seeds.append(seed)
    return systems, seeds


def sinusoid_road(seed: int, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Amplitudes (m), angular frequencies (rad/s), phases of two tracks, each shape (2, K).

    ``z(t) = sum_i A_i sin(w_i t + phi_i)``, ``A_i = sqrt(2 Gd(n_i) dn)``.
    """
    dn = 0.05
    n = np.arange(1, 61) * dn
    amp = np.sqrt(2 * GD0_E * (n / N0) ** -2 * dn)
    phases = np.random.default_rng(seed).uniform(0, 2 * np.pi, (2, n.size))
    return np.broadcast_to(amp, (2, n.size)), np.broadcast_to(2 * np.pi * n * speed, (2, n.size)), phases


def road_at(t: np.ndarray | float, road: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
    """Road displacements (2,) or (2, N) at time(s) `t`."""
    amp, w, ph = road
    t = np.asarray(t, dtype=float)
    z = np.sum(amp[..., None] * np.sin(w[..., None] * t.reshape(-1) + ph[..., None]), axis=1)
    return z.reshape((2,) + t.shape)


def run_batched(systems: list[HalfCarSystem], samples: np.ndarray, dt: float, *, hold: str
                ) -> dict[str, np.ndarray]:
    """Outputs of the batched simulation on the sampled roads (S, 2, N)."""
    return simulate(systems, samples, dt, hold=hold, outputs=COMPARED)


def run_solve_ivp(systems: list[HalfCarSystem], roads: list, time_grid: np.ndarray, *, method: str,
                  rtol: float, atol: float) -> dict[str, np.ndarray]:
    """Outputs of ``solve_ivp`` on the analytic roads, one scenario at a time, at the sample times."""
    u0 = np.stack([road_at(0.0, r) for r in roads])
    x0 = equilibrium_state(systems, u0)
    rows = [0, 1]  # body_acceleration, roll_angle are the first rows of the output matrices
    out = {name: np.empty((len(systems), time_grid.size)) for name in COMPARED}
    for i, (system, road) in enumerate(zip(systems, roads)):
        # B u(t) = (B A_i) . sin(w_i t + phi_i): one sine evaluation and two products per call
        a, amp, w, ph = system.a, *road
        b_amp = (system.b[:, :, None] * amp[None]).reshape(a.shape[0], -1)
        w, ph = w.ravel(), ph.ravel()

        def rhs(t: float, x: np.ndarray, a=a, b_amp=b_amp, w=w, ph=ph) -> np.ndarray:  # this road's terms
            return a @ x + b_amp @ np.sin(w * t + ph)

        sol = solve_ivp(rhs, (time_grid[0], time_grid[-1]), x0[i], method=method, t_eval=time_grid,
                        rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method} failed on scenario {i}: {sol.message}")
        y = system.c_out[rows] @ sol.y + system.d_out[rows] @ road_at(time_grid, road)
        for name, row in zip(COMPARED, y):
            out[name][i] = row
    return out


def relative_error(y: dict[str, np.ndarray], ref: dict[str, np.ndarray]) -> dict[str, float]:
    """max over scenarios of ``max_t |y - y_ref| / rms_t(y_ref)`` per output."""
    return {name: float(np.max(np.max(np.abs(y[name] - ref[name]), axis=1)
                               / np.sqrt(np.mean(ref[name] ** 2, axis=1)))) for name in COMPARED}


def _timed(fn, repeats: int) -> tuple[float, float, dict[str, np.ndarray]]:
    """Best wall time, best CPU time (s) of `repeats` calls, and the last result."""
    wall, cpu, result = np.inf, np.inf, None
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = fn()
        wall, cpu = min(wall, time.perf_counter() - start), min(cpu, time.process_time() - start_cpu)
    return wall, cpu, result


def main() -> float:
    """Run the benchmark, print the report; return the speed ratio of the cubic hold."""
    systems, seeds = scenarios()
    speed = systems[0].vehicle.speed
    roads = [sinusoid_road(seed, speed) for seed in seeds]
    grid = np.arange(int(round(DURATION / DT)) + 1) * DT
    samples = np.stack([road_at(grid, r) for r in roads])  # the road module's output: samples only
    scenario_seconds = len(systems) * DURATION

    timings, cpu, errors = {}, {}, {}
    reference = run_solve_ivp(systems, roads, grid, method="DOP853", rtol=1e-12, atol=1e-15)
    for hold in ("foh", "cubic"):
        timings[hold], cpu[hold], result = _timed(lambda hold=hold: run_batched(systems, samples, DT, hold=hold),
                                                      repeats=15)
        errors[hold] = relative_error(result, reference)
    # RK45 atol: 1e-9 m (or m/s) is 1e-6 of the mm-to-cm state amplitudes, matching rtol
    timings["rk45"], cpu["rk45"], rk45 = _timed(lambda: run_solve_ivp(systems, roads, grid, method="RK45", rtol=1e-6,
                                                         atol=1e-9), repeats=2)
    errors["rk45"] = relative_error(rk45, reference)

    print(_machine())
    print(f"{len(systems)} scenarios x {DURATION:g} s, dt = {DT:g} s; errors max|y - y_ref| / rms(y_ref) "
          "against solve_ivp DOP853 rtol 1e-12; best of repeated runs")
    print(f"{'method':<30}{'wall s':>10}{'cpu s':>10}{'scen-s/s':>12}" + "".join(f"{n:>20}" for n in COMPARED))
    labels = {"foh": "batched exact, FOH hold", "cubic": "batched exact, cubic hold",
              "rk45": "solve_ivp RK45 rtol 1e-6"}
    for key, label in labels.items():
        print(f"{label:<30}{timings[key]:>10.4f}{cpu[key]:>10.4f}{scenario_seconds / timings[key]:>12.1f}"
              + "".join(f"{errors[key][n]:>20.3e}" for n in COMPARED))
    for hold in ("foh", "cubic"):
        as_accurate = all(errors[hold][n] <= errors["rk45"][n] for n in COMPARED)
        print(f"{hold}: {timings['rk45'] / timings[hold]:.1f}x solve_ivp in wall time "
              f"({cpu['rk45'] / cpu[hold]:.1f}x in CPU time), errors <= RK45's: {as_accurate}")
    ratio = timings["rk45"] / timings["cubic"]
    print(f"ratio={ratio:.1f}")
    return ratio


def _machine() -> str:
    """CPU model, core count, load average and BLAS threads, for the first line of a report."""
    with open("/proc/cpuinfo") as cpuinfo:
        model = next((line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name")),
                     platform.processor())
    return (f"machine: {model}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}, "
            f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}")


#: The benchmarked sweep: config.yaml's ``field`` (1,000 scenarios in 4 batches of 250).
SWEEP = {"source": "paper_table4", "fills": [0.1, 0.3, 0.5, 0.7, 0.9], "road_classes": ["A", "B", "C", "D", "E"],
         "speeds": [1.0, 1.4, 2.0, 3.0], "seeds": [1, 2, 3, 4, 5], "coherence": 0.0, "duration": 20.0, "dt": 0.001,
         "batches": 4}
TABLE4 = Path(__file__).resolve().parents[2] / "data" / "paper" / "table4_equivalent.csv"


class _Clock:
    """Wall and CPU seconds spent inside the wrapped functions."""

    def __init__(self) -> None:
        self.wall = self.cpu = 0.0

    def wrap(self, fn):
        def timed(*args, **kwargs):
            start, start_cpu = time.perf_counter(), time.process_time()
            try:
                return fn(*args, **kwargs)
            finally:
                self.wall += time.perf_counter() - start
                self.cpu += time.process_time() - start_cpu
        return timed


def time_sweep_batch(spec: dict, *, batch: int = 0, table4: Path = TABLE4) -> dict[str, float]:
    """Wall and CPU seconds of one sweep batch, split into simulation, metrics and the rest; and its size.

    Simulation is the time in :func:`sloshride.vehicle.simulate._simulate_chunk`, metrics the time in
    :func:`sloshride.stages.ride.indicators` (both wrapped for the call), the rest is everything else in
    :func:`sloshride.stages.sweep.simulate_batch`.
    """
    tank, stage = config.from_block(Tank, "tank"), config.defaults("halfcar")  # the default run's tank and half-car
    params = ride.select_parameters(extraction.table4_parameters(extraction.paper_table(table4), tank=tank, attrs={}),
                                    method="paper_table4", fills=spec["fills"], tank=tank, allow_flagged=True,
                                    source=spec["source"])
    sim, met = _Clock(), _Clock()
    chunk, indicators = simulate_module._simulate_chunk, ride.indicators
    simulate_module._simulate_chunk, ride.indicators = sim.wrap(chunk), met.wrap(indicators)
    try:
        start, start_cpu = time.perf_counter(), time.process_time()
        ds = sweep.simulate_batch(params, spec, batch=batch, tank=tank, vehicle=VehicleParameters.from_config(),
                                  hold=stage["hold"], gravity_roll_stiffness=stage["gravity_roll_stiffness"],
                                  settle_band=stage["settle_band"], tyre_contact=stage["tyre_contact"],
                                  fixed_liquid_inertia=stage["fixed_liquid_inertia"])
        wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    finally:
        simulate_module._simulate_chunk, ride.indicators = chunk, indicators
    return {"scenarios": ds.road_case.size * ds.fill.size * ds.slosh.size, "wall": wall, "cpu": cpu,
            "sim_wall": sim.wall, "sim_cpu": sim.cpu, "metrics_wall": met.wall, "metrics_cpu": met.cpu}


def main_sweep(repeats: int = 3) -> float:
    """Time one sweep batch `repeats` times, print the report of the fastest; return its sim_fraction."""
    runs = [time_sweep_batch(SWEEP) for _ in range(repeats)]
    best = min(runs, key=lambda r: r["wall"])
    print(_machine())
    print(f"sweep batch 0 of {SWEEP['batches']}: {best['scenarios']} scenarios x {SWEEP['duration']:g} s, "
          f"dt = {SWEEP['dt']:g} s, paper Table 4 parameters; fastest of {repeats} runs")
    print(f"{'part':<12}{'wall s':>10}{'cpu s':>10}{'share':>8}")
    parts = {"simulation": ("sim_wall", "sim_cpu"), "metrics": ("metrics_wall", "metrics_cpu")}
    rest = (best["wall"] - best["sim_wall"] - best["metrics_wall"], best["cpu"] - best["sim_cpu"] - best["metrics_cpu"])
    rows = [(name, best[w], best[c]) for name, (w, c) in parts.items()] + [("rest", *rest),
                                                                           ("total", best["wall"], best["cpu"])]
    for name, w, c in rows:
        print(f"{name:<12}{w:>10.3f}{c:>10.3f}{w / best['wall']:>8.2f}")
    print(f"scenarios per second: {best['scenarios'] / best['wall']:.0f} wall, "
          f"{best['scenarios'] / best['cpu']:.0f} cpu")
    fraction = best["sim_wall"] / best["wall"]
    print(f"sim_fraction={fraction:.2f}")
    return fraction


def time_rollover() -> dict[str, float]:
    """Wall and CPU seconds of the rollover stage's parts (see the module docstring); ms per static threshold."""
    from .stages import rollover as rollover_stage
    from .vehicle import rollover

    tank, vehicle = config.from_block(Tank, "tank"), VehicleParameters.from_config()
    fills, omega, share = (0.1, 0.3, 0.5, 0.7, 0.9), 6.0, 0.4
    liquids = [LiquidParameters.from_tank(
        tank, f, sloshing_mass=share * float(tank.liquid_mass(f)), sloshing_height=tank.radius - GRAVITY / omega**2,
        stiffness=share * float(tank.liquid_mass(f)) * omega**2, damping=0.1 * share * float(tank.liquid_mass(f)),
        fixed_height=tank.radius) for f in fills]
    start, start_cpu = time.perf_counter(), time.process_time()
    n = 0
    for f, lq in zip(fills, liquids, strict=True):
        for model in rollover.LIQUID_MODELS:
            rollover.static_rollover_threshold(vehicle, rollover.liquid_model(model, tank, f, lq))
            n += 1
    static_wall, static_cpu = time.perf_counter() - start, time.process_time() - start_cpu
    settings = config.defaults("rollover")
    start, start_cpu = time.perf_counter(), time.process_time()
    rollover_stage.dynamic_thresholds(vehicle, liquids, config.defaults("")["manoeuvres"], dt=settings["dt"],
                                      settle=settings["settle"], tolerance=settings["tolerance"],
                                      max_amplitude=settings["max_amplitude"], gravity_roll_stiffness=True,
                                      fixed_liquid_inertia="point_mass")
    return {"static_ms": 1e3 * static_wall / n, "static_cpu_ms": 1e3 * static_cpu / n, "static_count": n,
            "dynamic_wall": time.perf_counter() - start, "dynamic_cpu": time.process_time() - start_cpu}


def main_rollover() -> float:
    """Print :func:`time_rollover`'s report; return the mean ms per static threshold."""
    r = time_rollover()
    print(_machine())
    print(f"static thresholds: {r['static_count']} (5 fills x 4 liquid models), {r['static_ms']:.2f} ms wall, "
          f"{r['static_cpu_ms']:.2f} ms cpu each")
    print(f"dynamic thresholds, 4 default manoeuvres x 5 fills x slosh off/on: {r['dynamic_wall']:.2f} s wall, "
          f"{r['dynamic_cpu']:.2f} s cpu")
    print(f"static_ms={r['static_ms']:.2f}")
    return r["static_ms"]


#: Spectral benchmark: the fine fill x speed map (fills of the Table 4 range, speeds in m/s) and the records of the
#: time-domain point measured (scaled to the ensemble's N).
MAP_FILLS, MAP_SPEEDS = np.linspace(0.1, 0.9, 100), np.linspace(0.5, 5.0, 100)
TIME_DOMAIN_RECORDS = 4


def time_spectral(repeats: int = 20) -> dict[str, float]:
    """Seconds of one expected-r.m.s. point (every output and estimate, one fill, slosh state and speed), of a
    100 x 100 fill x speed map of expected r.m.s. values (both slosh states) and of the same point in the time
    domain at the ensemble's N and T (``halfcar.ensemble`` defaults; :data:`TIME_DOMAIN_RECORDS` records timed,
    scaled to N), with the linear tyre and with the unilateral tyre."""
    from .stages import expected
    from .vehicle import road as road_module
    from .vehicle import spectral

    tank, stage = config.from_block(Tank, "tank"), config.defaults("halfcar")
    vehicle, ens = VehicleParameters.from_config(), stage["ensemble"]
    table = extraction.table4_parameters(extraction.paper_table(TABLE4), tank=tank, attrs={})
    point = ride.select_parameters(table, method="paper_table4", fills=[0.5], tank=tank, allow_flagged=True,
                                   source="paper_table4")
    system = expected.systems_at(point, 0.5, tank=tank, vehicle=vehicle, gravity_roll_stiffness=True,
                                 fixed_liquid_inertia=stage["fixed_liquid_inertia"])[1]
    tracks = spectral.TwoTrackRoad("E", vehicle.speed, coherence="isotropic", track_width=vehicle.track_width)
    one, _, _ = _timed(lambda: spectral.expected_indicators(system, tracks, duration=ens["duration"]), repeats)
    grid = ride.select_parameters(table, method="paper_table4", fills=MAP_FILLS, tank=tank, allow_flagged=True,
                                  source="paper_table4")
    start = time.perf_counter()
    expected.speed_map(grid, tank=tank, vehicle=vehicle, road_class="E", coherence="isotropic", speeds=MAP_SPEEDS,
                       gravity_roll_stiffness=True, fixed_liquid_inertia=stage["fixed_liquid_inertia"], attrs={})
    map_wall = time.perf_counter() - start
    roads = np.stack([road_module.two_track_profiles("E", vehicle.speed, ens["duration"], ens["dt"], seed,
                                                     track_width=vehicle.track_width)
                      for seed in range(1, TIME_DOMAIN_RECORDS + 1)])
    out = {"point": one, "map": map_wall}
    for contact in ("linear", "unilateral"):
        wall, _, _ = _timed(lambda contact=contact: simulate([system] * TIME_DOMAIN_RECORDS, roads, ens["dt"],
                                                             tyre_contact=contact), 2)
        out[contact] = wall * ens["seeds"] / TIME_DOMAIN_RECORDS
    return out


def main_spectral() -> float:
    """Print the spectral benchmark; return the seconds of one point."""
    ens = config.defaults("halfcar")["ensemble"]
    t = time_spectral()
    print(_machine())
    print("expected r.m.s. by random-vibration theory (sloshride.vehicle.spectral), paper Table 4 parameters, "
          "class E isotropic, 1.4 m/s")
    print(f"one point (all outputs, one fill, slosh state and speed), best of 20: {1e3 * t['point']:.2f} ms")
    print(f"{MAP_FILLS.size} x {MAP_SPEEDS.size} fill x speed map, both slosh states, one process: {t['map']:.1f} s")
    print(f"the same point in the time domain at the ensemble's N = {ens['seeds']}, T = {ens['duration']:g} s, "
          f"dt = {ens['dt']:g} s (simulation only, {TIME_DOMAIN_RECORDS} records timed, best of 2, scaled): linear "
          f"tyre {t['linear']:.1f} s, unilateral tyre {t['unilateral']:.1f} s")
    print(f"spectral_point_ms={1e3 * t['point']:.2f} map_s={t['map']:.1f} time_domain_linear_s={t['linear']:.1f}")
    return t["point"]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(prog="python -m sloshride.benchmark", description=__doc__.split("\n")[0])
    parser.add_argument("--sweep", action="store_true", help="time one ride-sweep batch instead (see module docstring)")
    parser.add_argument("--rollover", action="store_true", help="time the rollover stage's parts instead")
    parser.add_argument("--repeats", type=int, default=3, help="runs of the sweep batch; the fastest is reported")
    parser.add_argument("--spectral", action="store_true",
                        help="time expected values by random-vibration theory against the time domain instead")
    args = parser.parse_args()
    if args.spectral:
        main_spectral()
    else:
        main_sweep(args.repeats) if args.sweep else main_rollover() if args.rollover else main()
