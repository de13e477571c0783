"""Parameter-extraction stage: raw moment files -> moments -> Eq. 9 fits -> equivalent-model parameters.

Each function builds one result Dataset from the previous one; the
workflow scripts only read files and call these.
"""

from __future__ import annotations

import json
import logging
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .. import io
from ..config import FREE_DECAY
from ..io import moment_centre
from ..results import TIME_ATTRS, fill_coord, json_attr
from ..section import SECTION_KEYS
from ..slosh import equivalent, excitation, fitting
from ..tank import Tank
from ..theory import modes as theory
from ..theory import section_fem

log = logging.getLogger(__name__)


def reading_options(dataset: Mapping, *, excitation: str, fills: Sequence[float], axis_height: float) -> dict:
    """Keyword arguments of :func:`collect_moments` from a ``datasets.<name>`` entry (schema defaults filled in).

    The `forces` pattern, if given, is formatted like `moments` (excitation, fill with three decimals).
    """
    forces = dataset.get("forces")
    return {"fmt": dataset["format"], "time_column": dataset["time_column"],
            "moment_column": dataset["moment_column"], "moment_sign": dataset["moment_sign"],
            "series": dataset.get("series"), "run": dataset.get("run"),
            "moment_about": dataset.get("moment_about", "bottom_centre"), "axis_height": axis_height,
            "force_columns": dataset.get("force_columns"),
            "force_paths": [forces.format(excitation=excitation, fill=f"{float(f):.3f}") for f in fills]
            if forces else None}


def collect_moments(paths: Sequence[str], fills: Sequence[float], *, fmt: str, time_column: str | None,
                    moment_column: str | None, moment_sign: float, attrs: Mapping,
                    resample_dt: float | None = None, series: str | None = None, run: str | int | None = None,
                    moment_about: str | Sequence[float] = "bottom_centre", axis_height: float | None = None,
                    force_paths: Sequence[str] | None = None,
                    force_columns: Sequence[str] | None = None) -> xr.Dataset:
    """Read one moment file per fill onto a common uniform time grid, about the tank bottom centre.

    The grid has step `resample_dt` (default: the median step of the first
    file) and spans the times all files share; a file sampled differently is
    interpolated linearly onto it (an OpenFOAM run with adaptive time steps,
    say). Choose a step that divides the excitation's duration, so that the
    step's end lies on the grid. Moments taken about another point
    (`moment_about`) are moved to the bottom centre with the force history
    (:mod:`sloshride.io.moment_centre`). What the readers decided (restarts,
    runs, joins, the transfer) is in the attribute ``read_decisions`` (JSON).
    """
    centre = moment_centre.centre_in_tank_frame(moment_about, axis_height if axis_height is not None else np.nan)
    if not np.isfinite(centre).all():
        raise ValueError(f"moment_about = {moment_about!r} needs the tank's axis height")
    read = [read_moment(p, fmt=fmt, time_column=time_column, moment_column=moment_column, series=series,
                        run=run, centre=centre, moment_about=moment_about,
                        force_path=force_paths[i] if force_paths else None, force_columns=force_columns)
            for i, p in enumerate(paths)]
    series_list = [r[0] for r in read]
    dt = float(resample_dt) if resample_dt else float(np.median(np.diff(series_list[0].time)))
    start, stop = max(s.time[0] for s in series_list), min(s.time[-1] for s in series_list)
    if stop - start < 10 * dt:
        raise ValueError(f"the moment files share only {stop - start:.3g} s of time ({paths[0]} ...)")
    time = start + dt * np.arange(int(np.floor((stop - start) / dt + 1e-9)) + 1)
    ds_attrs = {"resample_dt_s": dt}
    values = np.stack([moment_sign * np.interp(time, s.time, v) for s, (_, v, _) in zip(series_list, read)])
    ds = xr.Dataset(
        {"moment": (("fill", "time"), values, {
            "units": "N m", "long_name": "moment of the liquid on the tank about the tank bottom centre",
            "sign_convention": "positive when it tips the tank towards +y (the direction of positive acceleration)"})},
        coords={"fill": fill_coord(fills), "time": ("time", time, TIME_ATTRS)},
        attrs=dict(attrs),
    )
    ds["source_file"] = ("fill", np.array([s.path for s in series_list], dtype=object), {"long_name": "raw file"})
    ds.attrs["source_headers"] = " | ".join(s.header.strip().replace("\n", " ") for s in series_list[:1])
    ds.attrs["read_decisions"] = json.dumps([r[2] for r in read], default=str)
    ds.attrs["moment_about"] = json.dumps({"setting": moment_about, "centre_tank_frame_m": list(centre),
                                           "transferred_to": "tank bottom centre (0, 0)"})
    ds.attrs.update(ds_attrs)
    return ds


def read_moment(path: str, *, fmt: str, time_column: str | None, moment_column: str | None,
                series: str | None, run, centre: tuple[float, float], moment_about,
                force_path: str | None = None, force_columns: Sequence[str] | None = None):
    """(series, moment about the bottom centre, record of the decisions) of one raw file."""
    s = io.read_series(path, fmt=fmt, time_column=time_column, value_column=moment_column, series=series, run=run)
    record = {"file": str(path), "column": s.column, "format": s.fmt, "header_centre": s.centre,
              "notes": list(s.notes)}
    if centre == (0.0, 0.0):
        if s.centre is not None:
            record["notes"].append(f"the header names CofR {s.centre} (mesh coordinates); moment_about = "
                                   f"{moment_about!r} takes the moments as about the tank bottom centre")
        return s, s.value, record
    fy, fz, source = _force_history(path, s, fmt=fmt, time_column=time_column, run=run, force_path=force_path,
                                    force_columns=force_columns, moment_about=moment_about)
    note = (f"moment moved from {moment_about!r} (y, z) = {centre} m to the bottom centre with the forces of "
            f"{source}: M_x,O = M_x,C + C_y F_z - C_z F_y")
    record["notes"].append(note)
    log.info("%s: %s", path, note)
    return s, moment_centre.moment_about_bottom_centre(s.value, fy, fz, centre), record


def _force_history(path: str, s: io.Series, *, fmt, time_column, run, force_path, force_columns, moment_about):
    """(F_y, F_z, where from) at the moment's times: from `force_path`, the moment file itself or force*.dat."""
    if force_columns is not None:
        names = list(force_columns)
    else:
        m = re.fullmatch(r"moment_(total|pressure|viscous|porous)_x", s.column)
        if not m:
            raise io.InputError(path, f"moment_about = {moment_about!r}: moving column {s.column!r} to the bottom "
                                "centre needs the lateral and vertical forces; name them in the dataset's "
                                "`force_columns: [F_y, F_z]` (and `forces` if they are in other files), or set "
                                "`moment_about: bottom_centre` if the moments are about it already", s.header_line)
        names = [f"force_{m.group(1)}_y", f"force_{m.group(1)}_z"]
    p = Path(path)
    candidates = [force_path] if force_path else [p]
    if not force_path and not p.is_dir() and p.name.startswith("moment"):
        candidates.append(p.with_name(p.name.replace("moment", "force", 1)))
    tried = []
    for src in candidates:
        if not Path(src).exists():
            tried.append(f"{src} (not found)")
            continue
        h = io.read_history(src, fmt=fmt, time_column=time_column, run=run, quantity="force")
        if all(h.aliases.get(n, n) in h.columns for n in names):
            t = h.data[:, h.time_index]
            if t.shape != s.time.shape or not np.array_equal(t, s.time):
                raise io.InputError(src, f"the force history's times ({t.size} rows, t = {t[0]:g}-{t[-1]:g} s) "
                                    f"differ from the moment's in {path} ({s.time.size} rows, t = {s.time[0]:g}-"
                                    f"{s.time[-1]:g} s); the transfer needs forces at the moment's times "
                                    "(dataset setting `forces`)")
            fy, fz = (h.column(h.index(n, (), "force", "force_columns")) for n in names)
            return fy, fz, str(src)
        tried.append(f"{src} (no columns {names})")
    raise io.InputError(path, f"moment_about = {moment_about!r}: the moment cannot be moved to the tank bottom "
                        f"centre (M_O = M_C + (C - O) x F) without the forces {names}; tried {'; '.join(tried)}. "
                        "Set the dataset's `forces` to the force files (e.g. .../force.dat), or "
                        "`moment_about: bottom_centre` if the moments are about it already", s.header_line)


def is_free_decay(moments: xr.Dataset) -> bool:
    """True if the moments are of a free-decay dataset (``excitations: [free_decay]``: no recorded excitation)."""
    return moments.attrs.get("excitation") == FREE_DECAY


def fit_origin(moments: xr.Dataset, spec: Mapping) -> float:
    """Time origin t0 of the Eq. 9 fit: the end of the excitation, or the first time of a free decay."""
    return float(moments.time[0]) if is_free_decay(moments) else excitation.end_time(spec)


def fit_dataset(moments: xr.Dataset, *, t0: float, options: Mapping, min_r2: float) -> xr.Dataset:
    """Eq. 9 fits of the free decay (t >= t0) for every fill; see :func:`sloshride.slosh.fitting.fit_moment`."""
    rows = []
    for fill in moments.fill.values:
        m = moments.moment.sel(fill=fill)
        res = fitting.fit_moment(m.time.values, m.values, t0=t0, options=options, min_r2=min_r2)
        if res.flags:
            log.warning("fill %.3f: Eq. 9 fit flagged: %s", fill, "; ".join(res.flags))
        rows.append(res)
    ds = xr.Dataset(coords={"fill": fill_coord(moments.fill.values)}, attrs=dict(moments.attrs))
    units = {"A": "N m", "B": "1/s", "C": "rad/s", "D": "N m"}
    for k in fitting.COEFFICIENTS:
        ds[k] = ("fill", [r.values[k] for r in rows], {"units": units[k], "long_name": f"Eq. 9 coefficient {k}"})
        ds[f"{k}_stderr"] = ("fill", [r.stderr[k] for r in rows],
                             {"units": units[k], "long_name": f"standard error of {k}"})
    ds["phi0"] = ("fill", [r.phi0 for r in rows], {
        "units": "rad", "long_name": "Eq. 9 phase, fixed (not fitted)",
        "comment": "Eq. 9 with phi0 free is not identifiable; A and D carry the phase at the time origin t0"})
    ds["r2"] = ("fill", [r.r2 for r in rows], {"units": "1", "long_name": "coefficient of determination"})
    ds["rmse"] = ("fill", [r.rmse for r in rows], {"units": "N m", "long_name": "root-mean-square residual"})
    ds["nrmse"] = ("fill", [r.nrmse for r in rows], {"units": "1", "long_name": "rmse / peak-to-peak moment"})
    ds["fit_ok"] = ("fill", np.array([r.ok for r in rows], dtype=np.int8),
                    {"units": "1", "long_name": "1 if the fit raised no flag", "flag_values": "0 1"})
    ds["fit_flags"] = ("fill", np.array(["; ".join(r.flags) for r in rows], dtype=object),
                       {"long_name": "reasons not to trust the fit (empty = none)"})
    ds.attrs.update(time_origin_s=t0, fit_options=json_attr(dict(options)))
    return ds


#: Method of a free-decay dataset: omega, xi from the Eq. 9 fit, m1, h1 from linear theory (first mode).
DECAY_THEORY_MASS = "decay_theory_mass"
THEORY_MASS_NOTE = "m1, h1 from linear theory (first mode), omega, xi from the free-decay fit"


def parameters_dataset(moments: xr.Dataset, fits: xr.Dataset, *, tank: Tank, spec: Mapping | None,
                       methods: Sequence[str], options: Mapping, min_r2: float, max_dt: float,
                       heights: str) -> xr.Dataset:
    """Equivalent-model parameters over (identification, fill), with stderr and flags (`heights`: constrained method).

    `spec` None means a free decay without a recorded excitation: the methods that need the excitation
    (``paper``: the step's end state; ``constrained``: the forcing) are skipped with a flag, and the method
    :data:`DECAY_THEORY_MASS` takes omega and xi from the fit (omega = |B + iC|, xi = -B/omega) and m1, h1 from
    linear theory (:func:`sloshride.theory.modes.first_mode_parameters`), flagged as such.
    """
    fills = moments.fill.values
    methods = list(methods) + ([DECAY_THEORY_MASS] if spec is None else [])
    results: dict[str, list] = {m: [] for m in methods}
    linear = theory.first_mode_parameters(fills, tank) if spec is None else None
    for fill in fills:
        mass, hg = float(tank.liquid_mass(fill)), float(tank.centroid_height(fill))
        fit = fits.sel(fill=fill)
        coeffs = {k: float(fit[k]) for k in fitting.COEFFICIENTS}
        fit_flags = [f"Eq. 9 fit: {fit.fit_flags.item()}"] if not int(fit.fit_ok) else []
        for method in methods:
            if spec is None and method in ("paper", "constrained"):
                p = dict.fromkeys(equivalent.PARAMETERS, np.nan)
                skipped = (f"skipped: the {method} method needs the excitation, and this dataset is a free "
                           f"decay without one (excitations: [{FREE_DECAY}])")
                se, fl = {}, [skipped]
                log.info("fill %.3f: method %s skipped (free decay without excitation)", fill, method)
                results[method].append((p, se, fl))
                continue
            if method == DECAY_THEORY_MASS:
                w = float(np.hypot(coeffs["B"], coeffs["C"]))
                lin = linear.sel(fill=fill)
                p = equivalent._params(w, -coeffs["B"] / w, float(lin.sloshing_mass), float(lin.sloshing_height),
                                       mass, hg)
                se = {}
                fl = fit_flags + equivalent._physical_flags(p, mass) + [THEORY_MASS_NOTE]
            elif method == "paper":
                p, fl = equivalent.paper_method(coeffs, phi0_fit=float(fit.phi0), spec=spec, liquid_mass=mass,
                                                centroid_height=hg, b_stderr=float(fit.B_stderr))
                se, fl = {}, fit_flags + fl
            elif method == "constrained":
                m = moments.moment.sel(fill=fill)
                w = float(np.hypot(coeffs["B"], coeffs["C"]))
                p, se, fl, _ = equivalent.constrained_method(
                    m.time.values, m.values, spec=spec, liquid_mass=mass, centroid_height=hg,
                    radius=tank.radius, guess={"natural_frequency": w, "damping_ratio": -coeffs["B"] / w},
                    options=options, min_r2=min_r2, max_dt=max_dt, heights=heights,
                    wall=None if tank.circular else section_wall(tank, fill))
            else:
                raise ValueError(f"method {method!r} is not known; allowed: paper, constrained")
            if fl:
                log.warning("fill %.3f, method %s: %s", fill, method, "; ".join(fl))
            results[method].append((p, se, fl))
    ds = assemble_parameters(results, fills, tank=tank, attrs=moments.attrs)
    ds.attrs.update(excitation=json_attr(dict(spec)) if spec is not None else FREE_DECAY,
                    constrained_heights=heights if tank.circular or heights != "circular" else SECTION_HEIGHTS)
    return ds


def assemble_parameters(results: Mapping[str, Sequence[tuple[Mapping, Mapping, Sequence[str]]]],
                        fills: Sequence[float], *, tank: Tank, attrs: Mapping) -> xr.Dataset:
    """Parameter Dataset over (identification, fill) from ``results[method][i] = (values, stderr, flags)``."""
    methods = list(results)
    ds = xr.Dataset(coords={"identification": ("identification", methods, {"long_name": "identification method"}),
                            "fill": fill_coord(fills)}, attrs=dict(attrs))
    for k, (unit, long_name) in equivalent.PARAMETERS.items():
        ds[k] = (("identification", "fill"), [[r[0][k] for r in results[m]] for m in methods],
                 {"units": unit, "long_name": long_name})
        ds[f"{k}_stderr"] = (("identification", "fill"), [[r[1].get(k, np.nan) for r in results[m]] for m in methods],
                             {"units": unit, "long_name": f"standard error of {k}"})
    flags = np.array([["; ".join(r[2]) for r in results[m]] for m in methods], dtype=object)
    ds["flags"] = (("identification", "fill"), flags,
                   {"long_name": "reasons not to use these parameters (empty = none)"})
    usable = [[not any(_blocking(f) for f in r[2]) for r in results[m]] for m in methods]
    ds["usable"] = (("identification", "fill"), np.array(usable, dtype=np.int8),
                    {"units": "1", "long_name": "1 if physically admissible and well fitted",
                     "comment": "unidentifiable-h0 and linear-theory-mass notes alone do not block use"})
    ds["liquid_mass"] = ("fill", tank.liquid_mass(fills), {"units": "kg", "long_name": "liquid mass"})
    ds["centroid_height"] = ("fill", tank.centroid_height(fills),
                             {"units": "m", "long_name": "liquid centre-of-mass height above the tank bottom"})
    ds.attrs.update(heights_reference="tank bottom centre", tank_height_m=tank.section.height)
    if tank.circular:
        ds.attrs["tank_radius_m"] = tank.radius
    else:
        ds.attrs["tank_section"] = json_attr({k: getattr(tank, k) for k in SECTION_KEYS if k != "radius"})
    return ds


def table4_parameters(table4: pd.DataFrame, *, tank: Tank, attrs: Mapping) -> xr.Dataset:
    """The paper's Table 4 as a parameter Dataset (method ``paper_table4``), flagged where unphysical.

    omega = sqrt(k1/m1) and xi = c1 / (2 sqrt(k1 m1)) are derived from the printed values. The
    printed m0 + m1 is about 3.4 % below the segment's liquid mass; the values are kept as printed.
    """
    rows = []
    for _, r in table4.iterrows():
        p = {"natural_frequency": float(np.sqrt(r.k1 / r.m1)),
             "damping_ratio": float(r.c1 / (2 * np.sqrt(r.k1 * r.m1))),
             "sloshing_mass": float(r.m1), "sloshing_height": float(r.h1), "stiffness": float(r.k1),
             "damping": float(r.c1), "fixed_mass": float(r.m0), "fixed_height": float(r.h0)}
        mass = float(tank.liquid_mass(r.fill))
        flags = equivalent.physical_flags(p, r.m1 + r.m0, 2 * tank.radius)
        if abs(r.m1 + r.m0 - mass) > 0.01 * mass:
            flags.append(f"m0 + m1 = {r.m1 + r.m0:.4g} kg differs from the liquid mass {mass:.4g} kg")
        rows.append((p, {}, flags))
    return assemble_parameters({"paper_table4": rows}, table4.fill.values, tank=tank, attrs=attrs)


def _blocking(flag: str) -> bool:
    return not (flag.startswith("h0 not identifiable") or flag == THEORY_MASS_NOTE)


def audit_table(params: xr.Dataset, table4: pd.DataFrame) -> pd.DataFrame:
    """Table 4 beside each method's parameters, with relative differences (the paper's values labelled)."""
    rows = []
    names = {"m1": "sloshing_mass", "h1": "sloshing_height", "k1": "stiffness", "c1": "damping",
             "m0": "fixed_mass", "h0": "fixed_height"}
    t4 = table4.set_index("fill")
    for method in params.identification.values:
        for fill in params.fill.values:
            p = params.sel({"identification": method, "fill": fill})
            paper_row = t4.loc[round(float(fill), 6)] if round(float(fill), 6) in t4.index else None
            for sym, var in names.items():
                ours = float(p[var])
                theirs = float(paper_row[sym]) if paper_row is not None else np.nan
                rows.append({"method": method, "fill": float(fill), "parameter": sym,
                             "unit": equivalent.PARAMETERS[var][0], "sloshride": ours, "paper_table4": theirs,
                             "relative_difference": (ours - theirs) / theirs if theirs else np.nan,
                             "flags": str(p.flags.item())})
    return pd.DataFrame(rows)


def paper_table(path: str) -> pd.DataFrame:
    """Read one of the paper's transcribed tables (``data/paper/*.csv``, '#' comment lines)."""
    return pd.read_csv(path, comment="#")


#: The constrained method's height ties for a non-circular section (``constrained_heights`` attr), in place of
#: the circular wall's h0 = R, h1 = R - g/omega^2 (:func:`sloshride.slosh.equivalent.constrained_method`).
SECTION_HEIGHTS = "section theory: h1 = a1 - g/omega^2, h0 = (m z_M - m1 a1) / (m - m1) (wall arm a1, metacentre z_M)"


def section_wall(tank: Tank, fill: float) -> tuple[float, float]:
    """(wall-pressure arm a1, metacentre height z_M) of a non-circular section from linear theory, m."""
    p = section_fem.first_mode(tank.section, fill, gravity=theory.GRAVITY, viscosity=theory.WATER_VISCOSITY)
    return p["wall_arm"], p["metacentre_height"]
