"""Post-processing of the interFoam tank cases into the raw dataset (physical units).

Reads a case's ``postProcessing`` output (``forces``, ``liquidVolume``,
``surface`` sets) and its solver log, maps everything back to the physical
tank with `sloshride.cfd.case.Similarity`, and writes
``data/raw/openfoam/<excitation>/``:

* ``fill_<F:.3f>.dat``: moment about O (N m, whole tank length) in the
  OpenFOAM ``forces`` moment.dat format,
  ``t (total_x total_y total_z) (pressure_...) (viscous_...)``;
* ``force_<F:.3f>.dat``: the force (N), same format;
* ``surface_<F:.3f>.csv``: ``time,y,elevation`` of the free surface.

Axes are OpenFOAM's: ``x`` along the tank, ``y`` lateral, ``z`` up. The
tipping moment of the shared conventions (positive when it tips the tank
towards +y) is ``-total_x``: a lateral force ``F_y`` at height ``h`` has
``M_x = -h F_y``.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike
from scipy.optimize import curve_fit, least_squares

from sloshride.cfd.case import (
    CaseSpec,
    cell_polygons,
    harmonic_acceleration,
    openfoam_spline,
    polygon_area,
    polygon_centroid,
    step_acceleration,
    surface_line_positions,
    surface_line_spans,
)

#: Column and sign of the tipping moment in ``fill_<F>.dat`` (sloshride M = sign x column).
MOMENT_COLUMN = "total_x"
MOMENT_SIGN = -1.0

FORCE_HEADER = "# Time (total_x total_y total_z) (pressure_x pressure_y pressure_z) (viscous_x viscous_y viscous_z)"
_COLUMNS = ("total_x", "total_y", "total_z", "pressure_x", "pressure_y", "pressure_z",
            "viscous_x", "viscous_y", "viscous_z")


def read_forces_dat(path: str | Path) -> pd.DataFrame:
    """Read an OpenFOAM ``forces`` ``force.dat``/``moment.dat`` file into columns ``time, total_x, ...``.

    Rows repeated with the same time (the function object writes the first
    step twice) are dropped, keeping the last.
    """
    rows = []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        values = [float(v) for v in re.sub(r"[()]", " ", line).split()]
        if len(values) != 10:
            raise ValueError(f"{path}: expected 10 numbers per row (t and three vectors), "
                             f"got {len(values)} in {line!r}")
        rows.append(values)
    frame = pd.DataFrame(rows, columns=("time",) + _COLUMNS)
    return frame.drop_duplicates("time", keep="last").reset_index(drop=True)


def write_forces_dat(path: str | Path, frame: pd.DataFrame, *, title: str) -> None:
    """Write ``frame`` (columns ``time, total_x, ...``) in the OpenFOAM ``forces`` format."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"# {title}", FORCE_HEADER]
    values = frame[["time", *_COLUMNS]].to_numpy()
    for r in values:
        vec = ["(" + " ".join(f"{x:.10e}" for x in r[1 + 3 * k:4 + 3 * k]) + ")" for k in range(3)]
        lines.append(f"{r[0]:.8f}\t" + "\t".join(vec))
    path.write_text("\n".join(lines) + "\n")


def to_physical_forces(frame: pd.DataFrame, spec: CaseSpec, *, kind: str) -> pd.DataFrame:
    """Map a model-scale force or moment table to physical units (whole tank length).

    ``kind`` is ``"force"`` (divide by ``s^3``) or ``"moment"`` (``s^4``);
    time is divided by ``sqrt(s)``. The case's slab is ``s L`` thick, so the
    result is for the tank's length ``L``.
    """
    sim = spec.similarity
    factors = {"force": sim.force_factor(), "moment": sim.moment_factor()}
    if kind not in factors:
        raise ValueError(f"kind={kind!r} is not one of {tuple(factors)}")
    out = frame.copy()
    out["time"] = frame["time"] / np.sqrt(sim.scale)
    out[list(_COLUMNS)] = frame[list(_COLUMNS)] / factors[kind]
    return out


def tipping_moment(moment: pd.DataFrame) -> np.ndarray:
    """Tipping moment about O of the shared conventions: ``MOMENT_SIGN * moment[MOMENT_COLUMN]``."""
    return MOMENT_SIGN * moment[MOMENT_COLUMN].to_numpy()


def surface_elevation(case_dir: str | Path, spec: CaseSpec) -> pd.DataFrame:
    """Free-surface elevation above the tank bottom at the monitoring times, physical units.

    Along each vertical sampling line at lateral position ``y`` the solver
    samples ``alpha.water`` at ``N`` equally spaced points (the midpoints of
    ``N`` equal intervals between the wall's bottom ``z_b(y)`` and top,
    `sloshride.cfd.case.surface_line_spans`); the equivalent level is ``z_b + sum(alpha) dz`` (midpoint
    rule for ``z_b + integral alpha dz``). Points that fell outside the
    polygonal mesh near the wall take the value of their nearest sampled
    neighbour. Columns ``time, y, elevation``.
    """
    sim = spec.similarity
    base = Path(case_dir) / "postProcessing" / "surface"
    written = {float(d.name): d for d in base.iterdir() if d.is_dir()}
    wanted = np.asarray(spec.settings.monitoring_times)
    rows = []
    n = spec.settings.surface_points
    for t_phys in wanted:
        t_model = float(sim.time(t_phys))
        match = [d for t, d in written.items() if abs(t - t_model) <= 1e-6 * max(1.0, t_model)]
        if not match:
            raise ValueError(f"monitoring time {t_phys} s (model {t_model}) not among the written "
                             f"sample times {sorted(written)} in {base}")
        for j, (y, (_, centre, half)) in enumerate(zip(surface_line_positions(spec), surface_line_spans(spec),
                                                        strict=True)):
            dz = 2 * half / n
            z_grid = centre - half + dz * (np.arange(n) + 0.5)
            data = np.loadtxt(match[0] / f"line{j:03d}_alpha.water.xy", ndmin=2)
            alpha = np.interp(z_grid, data[:, 2], data[:, 3])
            level = centre - half + dz * float(np.clip(alpha, 0, 1).sum())
            rows.append((t_phys, y, level / sim.scale))
    return pd.DataFrame(rows, columns=["time", "y", "elevation"])


def read_alpha(case_dir: str | Path, time_dir: str) -> np.ndarray:
    """The cell values of ``<case>/<time_dir>/alpha.water`` (ascii, a nonuniform or uniform internalField)."""
    path = Path(case_dir) / time_dir / "alpha.water"
    text = path.read_text()
    uniform = re.search(r"internalField\s+uniform\s+(\S+);", text)
    if uniform:
        return np.array([float(uniform[1])])
    body = re.search(r"internalField\s+nonuniform\s+List<scalar>\s+(\d+)\s*\((.*?)\)\s*;", text, re.S)
    if body is None:
        raise ValueError(f"{path}: no ascii internalField of alpha.water")
    values = np.array(body[2].split(), dtype=float)
    if values.size != int(body[1]):
        raise ValueError(f"{path}: internalField lists {values.size} values, its header says {body[1]}")
    return values


def liquid_centroid(case_dir: str | Path, spec: CaseSpec, time_dir: str) -> tuple[float, float]:
    """Centroid ``(y, z)`` (physical m, tank frame from O) of the liquid at a written time of a case:
    ``sum(alpha A c) / sum(alpha A)`` over the cells (their in-plane polygons' areas A and centroids c)."""
    polys = cell_polygons(case_dir)
    alpha = read_alpha(case_dir, time_dir)
    alpha = np.broadcast_to(alpha, (len(polys),)) if alpha.size == 1 else alpha
    area = np.array([polygon_area(p) for p in polys])
    centre = np.array([polygon_centroid(p) for p in polys])
    weight = alpha * area
    y, z = weight @ centre / weight.sum()
    return float(y) / spec.similarity.scale, float(z) / spec.similarity.scale


def liquid_volume(case_dir: str | Path, spec: CaseSpec) -> pd.DataFrame:
    """Liquid volume history (``volIntegrate(alpha.water)``), physical time and m^3."""
    path = Path(case_dir) / "postProcessing" / "liquidVolume" / "0" / "volFieldValue.dat"
    data = np.loadtxt(path, comments="#", ndmin=2)
    sim = spec.similarity
    return pd.DataFrame({"time": data[:, 0] / np.sqrt(sim.scale),
                         "volume": data[:, 1] / sim.scale**3})


def logged_acceleration(log: str | Path, spec: CaseSpec) -> pd.DataFrame:
    """Lateral acceleration the solver used at each step (from its log), physical time.

    Parses the ``Time = t accelerations: ((ax ay az) ...)`` lines that
    ``tabulated6DoFAcceleration`` prints; ``expected`` is the intended
    excitation (`sloshride.slosh.excitation.step_acceleration`, the step's end included, or
    ``harmonic_acceleration``) at the same time.
    """
    pattern = re.compile(r"Time = (\S+) accelerations: \(\((\S+) (\S+) (\S+)\)")
    rows = [(float(m[1]), float(m[3])) for m in pattern.finditer(Path(log).read_text())]
    if not rows:
        raise ValueError(f"no 'accelerations:' lines in {log}; is it an interFoam log?")
    t_model, a = np.array(rows).T
    t = t_model / np.sqrt(spec.settings.scale)
    # The log prints 10 significant digits: compare at times rounded to 1e-9 s so
    # that the step's end (sampled at exactly `duration`) is not misread.
    t_exact = np.round(t, 9)
    p = spec.excitation_params
    if spec.excitation == "step":
        expected = step_acceleration(t_exact, acceleration=p["acceleration"],
                                     duration=p["duration"], include_end=True)
    elif spec.excitation == "harmonic":
        expected = harmonic_acceleration(t_exact, amplitude=p["amplitude"],
                                         frequency=p["frequency"])
    elif spec.excitation == "motion":  # the lateral column as the solver interpolates it
        table_t, table_a = spec.table()
        expected = openfoam_spline(t_exact, table_t, table_a)
    else:
        expected = np.zeros_like(t)
    return pd.DataFrame({"time": t, "acceleration": a, "expected": expected})


def zero_crossing_frequency(t: np.ndarray, moment: np.ndarray, *, t_start: float) -> float:
    """Angular frequency ``2 pi / T`` of the free oscillation after ``t_start``, rad/s.

    ``T`` is the mean interval between the upward zero crossings of the
    de-meaned moment (linearly interpolated onto a uniform grid of 20 000
    points): ``T = (t_last - t_first) / (n - 1)`` for ``n`` crossings. The
    first mode dominates the crossings even where wall impacts and higher
    modes spoil a single damped-cosine fit (`free_decay_fit`), e.g. F = 0.9.
    """
    grid = np.linspace(t_start, t[-1], 20000)
    y = np.interp(grid, t, moment)
    y = y - y.mean()
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if i.size < 2:
        raise ValueError(f"zero_crossing_frequency: {i.size} upward zero crossing(s) after "
                         f"t_start={t_start}; at least 2 are needed")
    crossings = grid[i] - y[i] / (y[i + 1] - y[i]) * (grid[1] - grid[0])
    return float(2 * np.pi * (crossings.size - 1) / (crossings[-1] - crossings[0]))


def free_decay_fit(t: np.ndarray, moment: np.ndarray, *, t_start: float
                   ) -> tuple[float, float, float]:
    """Angular frequency, decay rate and amplitude of the free oscillation after ``t_start``.

    Least-squares fit of ``c + A exp(-sigma (t - t_start)) cos(omega (t - t_start) + phi)``
    to the moment (a quick first-mode estimate; higher modes are left in the
    residual), started from the FFT peak of the de-meaned signal resampled
    uniformly. Returns ``(omega, sigma, A)`` in rad/s, 1/s and the moment's units.
    """
    sel = t > t_start
    tt, mm = t[sel] - t_start, moment[sel]
    grid = np.linspace(0, tt[-1], 4096)
    uniform = np.interp(grid, tt, mm)
    spectrum = np.abs(np.fft.rfft(uniform - uniform.mean()))
    freqs = np.fft.rfftfreq(grid.size, grid[1] - grid[0])
    k = int(np.argmax(spectrum[1:])) + 1
    omega0 = 2 * np.pi * freqs[k]
    amp0 = np.ptp(mm) / 2

    def model(x, c, a, sigma, omega, phi):
        return c + a * np.exp(-sigma * x) * np.cos(omega * x + phi)

    best = None
    for phi0 in np.linspace(-np.pi, np.pi, 8, endpoint=False):
        try:
            p, _ = curve_fit(model, tt, mm, p0=(mm.mean(), amp0, 0.05, omega0, phi0), maxfev=20000)
        except RuntimeError:
            continue
        cost = float(np.sum((model(tt, *p) - mm) ** 2))
        if best is None or cost < best[0]:
            best = (cost, p)
    if best is None:
        raise ValueError("free_decay_fit: the damped-cosine fit did not converge")
    _c, a, sigma, omega, _phi = best[1]
    return float(abs(omega)), float(sigma), float(abs(a))


def modal_frequencies(t: np.ndarray, moment: np.ndarray, guesses: ArrayLike, *, t_start: float) -> np.ndarray:
    """Angular frequencies (rad/s) of ``K`` free modes in the moment after ``t_start``, by least squares.

    Fits ``c + sum_k exp(-sigma_k tau) (a_k cos omega_k tau + b_k sin omega_k tau)``, ``tau = t - t_start``,
    by variable projection: for given ``(omega_k, sigma_k)`` the amplitudes ``c, a_k, b_k`` are the linear
    least-squares solution, and `scipy.optimize.least_squares` moves the ``2 K`` nonlinear parameters from
    ``omega_k = guesses[k]``, ``sigma_k = 0``. For a tank whose chambers slosh at different frequencies (an
    off-centre wall), where the zero crossings (`zero_crossing_frequency`) mix them; the guesses are the linear
    theory's. Each fitted mode must stay nearer its own guess than half the way to any other (and than half its
    guess) and carry at least ``1e-3`` of the largest amplitude, else ``ValueError``. Returns the fitted
    frequencies in the order of `guesses`.
    """
    guesses = np.asarray(guesses, dtype=float)
    sel = t > t_start
    tau, y = t[sel] - t_start, moment[sel]

    def basis(p: np.ndarray) -> np.ndarray:
        omega, sigma = p[: guesses.size], p[guesses.size:]
        decay = np.exp(-np.outer(tau, sigma))
        phase = np.outer(tau, omega)
        return np.column_stack([np.ones_like(tau), decay * np.cos(phase), decay * np.sin(phase)])

    def residual(p: np.ndarray) -> np.ndarray:
        phi = basis(p)
        return phi @ np.linalg.lstsq(phi, y, rcond=None)[0] - y

    x0 = np.concatenate([guesses, np.zeros_like(guesses)])
    fit = least_squares(residual, x0, bounds=(np.concatenate([0.5 * guesses, np.zeros_like(guesses)]),
                                              np.concatenate([1.5 * guesses, np.full_like(guesses, np.inf)])),
                        x_scale=np.concatenate([guesses, np.full_like(guesses, 0.1)]))
    omega = fit.x[: guesses.size]
    coef = np.linalg.lstsq(basis(fit.x), y, rcond=None)[0]
    amplitude = np.hypot(coef[1:1 + guesses.size], coef[1 + guesses.size:])
    others = np.abs(guesses[:, None] - guesses[None, :]) + np.diag(np.full(guesses.size, np.inf))
    reach = 0.5 * np.minimum(others.min(axis=1), guesses)
    if not fit.success or np.any(np.abs(omega - guesses) >= reach) or np.any(amplitude <= 1e-3 * amplitude.max()):
        raise ValueError(f"modal_frequencies: from {guesses} rad/s the fit found {omega} rad/s with amplitudes "
                         f"{amplitude}; a mode must stay nearer its own guess than half the way to another's and "
                         "carry at least 1e-3 of the largest amplitude: no mode separated")
    return omega


def write_raw_dataset(case_dir: str | Path, spec: CaseSpec, out_dir: str | Path, *,
                      log: str | Path) -> dict:
    """Write ``fill_``, ``force_`` and ``surface_`` files for one case; return check numbers.

    The returned dict holds the largest deviation of the acceleration in the
    solver ``log`` from the intended one (``acceleration_error``, m/s^2), the
    relative liquid-volume drift, the largest ``|M_p - R F_p,y|`` over the
    peak ``|M|`` (pressure parts: the inviscid identity of the shared
    conventions; None for a non-circular section, where it does not hold),
    the peak tipping moment (N m) and the number of rows.
    """
    case = Path(case_dir)
    out = Path(out_dir)
    tag = f"{spec.fill:.3f}"
    forces = case / "postProcessing" / "forces" / "0"
    moment = to_physical_forces(read_forces_dat(forces / "moment.dat"), spec, kind="moment")
    force = to_physical_forces(read_forces_dat(forces / "force.dat"), spec, kind="force")
    write_forces_dat(out / f"fill_{tag}.dat", moment,
                     title=f"Moment about O (bottom centre), N m, tank length {spec.length} m; "
                           f"fill {tag}, {spec.excitation}; tipping moment = "
                           f"{MOMENT_SIGN:+.0f} x {MOMENT_COLUMN}")
    write_forces_dat(out / f"force_{tag}.dat", force,
                     title=f"Force of the liquid and air on the tank wall, N, tank length "
                           f"{spec.length} m; fill {tag}, {spec.excitation}")
    surface_elevation(case, spec).to_csv(out / f"surface_{tag}.csv", index=False,
                                         float_format="%.6f")
    vol = liquid_volume(case, spec)["volume"].to_numpy()
    m_tip = tipping_moment(moment)
    m_pressure = MOMENT_SIGN * moment["pressure_x"].to_numpy()
    # pressure normals pass through the centre of a circle only: no such identity for an ellipse
    identity = (float(np.max(np.abs(m_pressure - spec.radius * force["pressure_y"].to_numpy()))
                      / max(np.max(np.abs(m_tip)), 1e-300)) if spec.circular else None)
    acc = logged_acceleration(log, spec)
    return {"rows": int(len(moment)),
            "acceleration_error": float(np.max(np.abs(acc["acceleration"] - acc["expected"]))),
            "volume_drift": float(np.max(np.abs(vol - vol[0])) / vol[0]),
            "moment_identity": identity,
            "peak_moment": float(m_tip[np.argmax(np.abs(m_tip))])}


def run_summary(log: str | Path, spec: CaseSpec) -> dict:
    """OpenFOAM build, cell count, time-step statistics (physical s) and wall time from a run log."""
    text = Path(log).read_text()
    build = re.search(r"^Build\s*:\s*(.+)$", text, re.M)
    cells = re.search(r"nCells:\s*(\d+)|^\s*cells:\s*(\d+)", text, re.M)  # blockMesh | checkMesh (gmsh case)
    dts = np.array([float(v) for v in re.findall(r"^deltaT = (\S+)$", text, re.M)])
    clock = re.findall(r"ClockTime = (\S+) s", text)
    if build is None or cells is None or dts.size == 0:
        raise ValueError(f"{log} does not look like a complete mesh (blockMesh or checkMesh) + interFoam log")
    root = np.sqrt(spec.settings.scale)
    return {"openfoam_build": build[1].strip(), "cells": int(cells[1] or cells[2]), "steps": int(dts.size),
            "dt_min": float(dts.min() / root), "dt_median": float(np.median(dts) / root),
            "dt_max": float(dts.max() / root),
            "clock_time": float(clock[-1]) if clock else float("nan")}


def write_provenance(path: str | Path, cases: list[dict], *, settings: dict, tank: dict,
                     excitations: dict, date: str, stretch: tuple[float, float] = (1.0, 1.0),
                     gmsh: bool = False) -> None:
    """Write ``PROVENANCE.md`` of the raw OpenFOAM dataset (titled by its folder's name).

    ``cases`` holds one dict per case with keys ``excitation, fill, wall_time``
    and those of `run_summary` and `write_raw_dataset`; ``tank`` is the section
    block (its ``compartments``: the walls), ``stretch`` its `CaseSpec.stretch` and ``gmsh`` whether it was
    meshed by gmsh (`CaseSpec.gmsh`) rather than as the O-grid.
    """
    first = cases[0]
    mapped = ("" if tuple(stretch) == (1.0, 1.0) else
              f", mapped onto the ellipse by `transformPoints -scale '(1 {stretch[0]:.12g} {stretch[1]:.12g})'`"
              " about O (the exact affine image of the circle's mesh)")
    if tank.get("compartments"):
        mapped += (f", with the compartment wall at y = {tank['compartments']} m (`topoSet` + `createBaffles`: the "
                   "plane of faces at y = 0 made a wall of both chambers, part of the patch `walls`)")
    mesh = f"blockMesh O-grid of the circular cross-section{mapped}"
    if gmsh:
        walls = (f", with the compartment walls at y = {tank['compartments']} m (each a line of faces of the "
                 "conformal mesh, made a wall of both chambers by `topoSet` + `createBaffles`, part of the patch "
                 "`walls`)" if tank.get("compartments") else "")
        mesh = (f"gmsh (sloshride.cfd.section_mesh: quadrilaterals, Frontal-Delaunay for quads + Blossom, curved "
                f"pieces as chords of at most one cell) of the section, converted by `gmshToFoam`{walls}")
    lines = [
        f"# Provenance of data/raw/{Path(path).parent.name}",
        "",
        f"Generated {date} by `snakemake cfd` (workflow/rules/cfd.smk, sloshride.cfd.case, "
        "sloshride.cfd.post); method in docs/model/cfd.md.",
        "",
        f"- Solver: OpenFOAM ({first['openfoam_build']}, Debian package `openfoam`), interFoam "
        "(VOF, MULES), laminar, no surface tension, water/air.",
        f"- Tank: {tank}. Excitations: {excitations} (tank-frame lateral acceleration, "
        "`tabulatedAccelerationSource`; harmonic a = -A (2 pi f)^2 sin(2 pi f t), the derivative "
        "of Eq. 15's velocity).",
        f"- Mesh: {mesh}, one cell thick (front/back "
        f"empty), {first['cells']} cells; settings below.",
        f"- Similarity: run at geometric scale s = {settings.get('scale')}: lengths x s, time x "
        "sqrt(s), kinematic viscosities x s^1.5; forces / s^3 and moments / s^4 map back to the "
        "physical tank of length L (slab thickness s L).",
        "- Time step: adjustable, maxCo / maxAlphaCo / maxDeltaT from the settings; a time step "
        "ends at every write time, hence exactly at the end of the step excitation.",
        f"- Settings (`cfd.settings`): `{settings}`. The default resolution comes from the "
        "mesh-convergence study (three resolutions, F = 0.5 step) in docs/model/cfd.md.",
        "- Units: time in physical s; moments in N m and forces in N for the whole tank "
        "length; surface elevation in m above the tank bottom at lateral position y (m from "
        "the centre line).",
        "",
        "## Moment sign",
        "",
        f"Files `fill_<F>.dat` hold the moment about O (bottom centre of the tank, N m) in "
        "OpenFOAM axes: x along the tank, y lateral, z up. The tipping moment of "
        "docs/model.md, Conventions (positive when it tips the tank towards +y) is "
        f"**sloshride moment = {'-' if MOMENT_SIGN < 0 else '+'}{MOMENT_COLUMN}** "
        f"(dataset config: `moment_column: {MOMENT_COLUMN}`, `moment_sign: {MOMENT_SIGN:+.0f}`).",
        "Check: a full tank under the step gives total_x = +m a h_c, i.e. tipping moment -m a h_c "
        "(= -m0 h0 a with m0 = m, h0 = h_c, the full section's centroid height: R for the circle).",
        "",
        "## Cases",
        "",
        "| excitation | fill | cells | steps | dt median (s) | wall (s) | peak tipping moment (N m) "
        "| max abs(a - a_intended) (m/s^2) | volume drift | max abs(M_p - R F_p,y) / peak |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in sorted(cases, key=lambda c: (c["excitation"], c["fill"])):
        lines.append(f"| {c['excitation']} | {c['fill']:.3f} | {c['cells']} | {c['steps']} | "
                     f"{c['dt_median']:.2e} | {c['wall_time']:.0f} | {c['peak_moment']:.2f} | "
                     f"{c['acceleration_error']:.1e} | {c['volume_drift']:.1e} | "
                     + ("n/a (not circular)" if c["moment_identity"] is None else f"{c['moment_identity']:.1e}")
                     + " |")
    Path(path).write_text("\n".join(lines) + "\n")
