"""``PROVENANCE.md`` of the coupled CFD histories (data/raw/coupled): solver, settings, exact checks, cases.

Above both :mod:`sloshride.stages.coupled_study` (the cases) and :mod:`sloshride.stages.coupled_resolution`
(the mesh and scale check, whose table it includes), so neither imports the other back.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from .coupled_resolution import markdown_table

#: What the files of data/raw/coupled hold (:func:`write_provenance`'s default `files`).
ROAD_FILES = ("- Files `<road>/fill_<F>.nc`: per iteration the motion given to the CFD (roll angle, rate, "
              "acceleration, heave acceleration of O) and the CFD's total liquid loads on the tank (lateral and "
              "vertical force, tank frame, N; moment about O, about +x, N m), resampled linearly from the solver's "
              "adaptive steps onto the half-car's 1 ms grid (stored as float32 in data/raw/coupled); the road input; "
              "the convergence record (roll residual: r.m.s. change an unrelaxed update makes to the roll / its "
              "r.m.s.).")


def _window_start(ds: xr.Dataset) -> str:
    """A road case's window start in its record, s; a manoeuvre's case is its whole record."""
    return f"{float(ds.attrs['window_start']):.3f}" if "window_start" in ds.attrs else "whole record"


def write_provenance(path: str | Path, cases: Mapping[str, xr.Dataset], runs: Mapping[str, list[dict]],
                     checks: list[dict], *, settings: Mapping, coupled: Mapping, date: str,
                     resolution: list[dict] = (), data_dir: str = "data/raw/coupled", target: str = "coupled",
                     files: str = ROAD_FILES, method: str = "docs/model/coupled.md", output_dir: str | None = None
                     ) -> None:
    """``PROVENANCE.md`` of coupled CFD histories: solver, mesh, scale, settings, exact checks, per-case runs.

    `runs` maps a case name to its iterations' :func:`run_statistics` (plus ``wall_time``); `resolution` is
    the mesh/scale check's rows (:func:`sloshride.stages.coupled_resolution.run_check`). `data_dir`,
    `target`, `files`, `method` and `output_dir` name the committed folder, the Snakemake target that made it,
    what its files hold, where the method is written and where the target wrote (defaults: the road cases of
    data/raw/coupled, written to ``coupled.output_dir``).
    """
    first = next(iter(runs.values()))[0]
    lines = [
        f"# Provenance of {data_dir}",
        "",
        (f"Generated {date} by `snakemake -j2 {target}` (workflow/rules/coupled_cfd.smk, sloshride.coupling, "
        f"sloshride.stages.coupled_study, sloshride.cfd.case); method in {method}. Copied by hand from "
        f"`{output_dir or coupled.get('output_dir')}` after the exact checks below passed."),
        "",
        ("**These are simulations, not measurements**: OpenFOAM interFoam, 2D laminar VOF (one cell across the tank "
        "length), water/air, no surface tension, at geometric scale "
        f"{settings.get('scale')} (Froude-Reynolds similarity, docs/model/cfd.md), cell edge "
        f"{1000 * float(settings.get('cell_size')):g} mm (physical), {first['cells']} cells."),
        "",
        (f"- Solver: OpenFOAM {first['openfoam_build']} (Debian package `openfoam`, v1912), interFoam, "
        "`tabulatedAccelerationSource` driven by the tank motion (rotated gravity and O's acceleration in the "
        "linear column, roll rate and acceleration about the mesh origin O = tank bottom centre)."),
        f"- CFD settings (`cfd.settings`): `{dict(settings)}`; `end_time` = each case's window.",
        f"- Coupling (`coupled`): `{dict(coupled)}`.",
        ("- Half-car: linear tyre (`sloshride.coupling.halfcar.simulate_with_loads`); the column `lift-off` gives "
        "the time a tyre of the unilateral half-car (`halfcar.tyre_contact: unilateral`, slosh on, motion source) "
        "is off the ground in the same window: where it is > 0 the linear tyre is outside its range."),
        files,
        "",
        "## Exact checks (sloshride.coupled_checks, same mesh and scale)",
        "",
        "| check | result | wall (s) |",
        "|---|---|---|",
    ]
    for c in checks:
        result = "; ".join(f"{k} = {v:.2e}" if isinstance(v, float) else f"{k} = {v}" for k, v in c.items()
                           if k not in ("check", "wall_time_s"))
        lines.append(f"| {c['check']} | {result} | {c['wall_time_s']:.0f} |")
    lines += ["", "## Cases", "",
              ("| case | status | iterations | roll residual per iteration | lift-off (s) | window start (s) | "
              "steps per run | dt median (s) | max volume drift | max abs(a - a_table) (m/s^2) | "
              "wall per run (s) | case wall (s) |"),
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for key, ds in cases.items():
        r = runs[key]
        lines.append(
            f"| {key} | {ds.attrs['status']} | {ds.sizes['iteration']} | "
            f"{', '.join(f'{v:.4f}' for v in ds.roll_residual.values)} | "
            f"{float(ds.attrs.get('lift_off_time_unilateral', np.nan)):.3f} | "
            f"{_window_start(ds)} | {', '.join(str(x['steps']) for x in r)} | "
            f"{np.median([x['dt_median'] for x in r]):.2e} | {max(x['volume_drift'] for x in r):.1e} | "
            f"{max(x['acceleration_error'] for x in r):.1e} | "
            f"{', '.join(f'{w:.0f}' for w in ds.wall_time.values)} | "
            f"{float(ds.attrs.get('total_wall_time', np.nan)):.0f} |")
    if resolution:
        lines += ["", "## Mesh and scale check (sloshride.coupled_resolution)", "",
                  ("Each case's one-way run (iteration 1: the same motion) again with one setting changed; errors "
                   "of the sloshing loads against the run above, and the change they make to the one-way "
                   "half-car's r.m.s. roll and peak |LTR|."), "", *markdown_table(list(resolution))]
    total = sum(float(ds.attrs.get("total_wall_time", 0.0)) for ds in cases.values())
    lines += ["", (f"Sum of case wall times: {total:.0f} s (two cases at a time on a shared 2-core machine, "
              "solver at nice 10).")]
    Path(path).write_text("\n".join(lines) + "\n")
