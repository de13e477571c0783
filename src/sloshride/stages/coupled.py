"""Coupled half-car / liquid reference: tank motion, load decomposition and waveform relaxation.

Method and derivations: ``docs/model/coupled.md``. Axes are those of the CFD
case and the half-car (``docs/model/halfcar.md``): x along the tank, y
lateral (positive towards the right wheel), z up; the tank frame is the
body frame with origin O, the tank bottom centre, which is the half-car's
roll centre. The roll angle ``theta`` is a rotation about +x (right side up).

Tank motion (:class:`TankMotion`). The body frame rotates about O with
``Omega = (theta', 0, 0)``, ``dOmega/dt = (theta'', 0, 0)``; O has the inertial
acceleration ``a_O = (a_y, a_z)`` (the half-car: ``a_y = 0``, ``a_z = Z_b''``).
With ``R(theta)`` the rotation about x, gravity and ``a_O`` in the tank frame are
``R^T (0, -g)`` and ``R^T a_O``; the effective gravity felt in the tank frame is

``g_eff = R^T ((0, -g) - a_O)``
``= (-(g + a_z) sin(theta) - a_y cos(theta), -(g + a_z) cos(theta) + a_y sin(theta))``          (C1)

and a fluid particle at ``r`` (tank frame) feels in addition
``-Omega x (Omega x r) - dOmega/dt x r - 2 Omega x u``.

Loads (:class:`LiquidLoads`): the force ``(F_y, F_z)`` (tank-frame components)
and the moment ``M_x`` about O (positive about +x, i.e. in the sense of
``theta``; the tipping moment of the conventions is ``-M_x``) that the liquid
exerts on the tank, static weight included. Rigid part (:func:`rigid_part`):
the liquid frozen at rest, mass ``m``, centroid ``r_c = (0, h_c)``, roll inertia
``J`` about O:

``F = m (g_eff - dOmega/dt x r_c - Omega x (Omega x r_c))``,   ``M_x = -m h_c g_eff,y - J theta''``   (C2)

and its first-order (linear) part, which is what the linear half-car with
the slosh off carries,

``F_y = m (h_c theta'' - g theta - a_y)``, ``F_z = -m (g + a_z)``, ``M_x = m h_c (g theta + a_y) - J theta''``.   (C3)

The sloshing part is the total minus (C3); its vertical force and moment
are the generalised forces ``(Q_Z, Q_theta)`` the half-car (slosh off) needs
(:func:`sloshing_part`). :func:`couple` iterates half-car and fluid to the
coupled solution (waveform relaxation).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from itertools import pairwise
from pathlib import Path

import numpy as np

from .. import GRAVITY, lti
from ..cfd.case import CaseSettings, CaseSpec, run_case
from ..cfd.post import read_forces_dat, to_physical_forces
from ..tank import segment_area
from ..vehicle import simulate
from ..vehicle.halfcar import DEFAULT_FIXED_LIQUID_INERTIA, HalfCarSystem, LiquidParameters, fixed_part_inertia
from ..vehicle.metrics import rms
from .validation_equivalent import compare_moments

#: Default admissible roll range of a tank motion, degrees (config key ``coupled.max_roll_angle``).
MAX_ROLL_ANGLE = 30.0
#: Relaxation schemes of :func:`couple`.
SCHEMES = ("aitken", "constant", "iqn_ils")
#: Load components, tank frame (``roll_moment`` about O, about +x).
LOAD_NAMES = ("lateral_force", "vertical_force", "roll_moment")
#: Generalised-force channels of the half-car's external input, in this order.
EXTERNAL_DOFS = ("body_displacement", "roll_angle")


class CouplingError(RuntimeError):
    """A coupled case that did not converge; ``history`` holds every iteration's record."""

    def __init__(self, message: str, history: list[dict]):
        super().__init__(message)
        self.history = history


# --------------------------------------------------------------------------- motion
@dataclass(frozen=True)
class TankMotion:
    """Planar rigid motion of the tank frame about O, on a uniform time grid (physical units).

    ``heave_acceleration`` and ``lateral_acceleration`` are the inertial
    vertical and lateral accelerations of O (m/s^2); roll angle, rate and
    acceleration in rad, rad/s, rad/s^2.
    """

    time: np.ndarray
    roll_angle: np.ndarray
    roll_rate: np.ndarray
    roll_acceleration: np.ndarray
    heave_acceleration: np.ndarray
    lateral_acceleration: np.ndarray | None = None
    g: float = GRAVITY

    def __post_init__(self) -> None:
        n = np.asarray(self.time).shape
        for name in ("roll_angle", "roll_rate", "roll_acceleration", "heave_acceleration", "lateral_acceleration"):
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.asarray(value, dtype=float)
            if arr.shape != n or not np.all(np.isfinite(arr)):
                raise ValueError(f"TankMotion.{name} has shape {arr.shape} (or non-finite values); "
                                 f"expected finite values of the time grid's shape {n}")

    @classmethod
    def from_halfcar(cls, time: np.ndarray, outputs: Mapping[str, np.ndarray], *, g: float = GRAVITY) -> TankMotion:
        """Motion of the half-car body from its outputs (:data:`sloshride.vehicle.halfcar.OUTPUTS`, one scenario).

        O is the roll centre, which does not move laterally (``a_y = 0``);
        ``body_acceleration`` is ``Z_b''``.
        """
        return cls(time=np.asarray(time, dtype=float), roll_angle=np.asarray(outputs["roll_angle"], dtype=float),
                   roll_rate=np.asarray(outputs["roll_rate"], dtype=float),
                   roll_acceleration=np.asarray(outputs["roll_acceleration"], dtype=float),
                   heave_acceleration=np.asarray(outputs["body_acceleration"], dtype=float), g=g)

    @property
    def a_y(self) -> np.ndarray:
        return np.zeros_like(self.time) if self.lateral_acceleration is None else np.asarray(self.lateral_acceleration)

    def effective_gravity(self) -> tuple[np.ndarray, np.ndarray]:
        """Tank-frame components ``(g_y, g_z)`` of gravity minus the acceleration of O, Eq. (C1)."""
        s, c = np.sin(self.roll_angle), np.cos(self.roll_angle)
        vertical = self.g + self.heave_acceleration
        return -vertical * s - self.a_y * c, -vertical * c + self.a_y * s


def check_roll_range(motion: TankMotion, *, case: str, max_roll_angle: float = MAX_ROLL_ANGLE) -> None:
    """``ValueError`` naming `case` and ``coupled.max_roll_angle`` if ``|theta|`` leaves the admissible range."""
    if not np.isfinite(max_roll_angle) or not 0 < max_roll_angle < 90:
        raise ValueError(f"coupled.max_roll_angle={max_roll_angle!r} must lie in (0, 90) degrees")
    worst = int(np.argmax(np.abs(motion.roll_angle)))
    angle = float(np.degrees(motion.roll_angle[worst]))
    if abs(angle) > max_roll_angle:
        raise ValueError(f"coupled case {case!r}: the tank motion reaches a roll angle of {angle:.2f} deg at "
                         f"t = {motion.time[worst]:.4g} s, outside the admissible range |theta| <= "
                         f"coupled.max_roll_angle = {max_roll_angle:g} deg")


def motion_table(motion: TankMotion, *, case: str, origin: Sequence[float] = (0.0, 0.0),
                 max_roll_angle: float = MAX_ROLL_ANGLE) -> np.ndarray:
    """Rows ``(t, ax, ay, az, wx, wy, wz, dwx, dwy, dwz)`` of a ``tabulatedAccelerationSource`` table.

    Physical units (the case writer scales them). OpenFOAM (v1912,
    ``tabulatedAccelerationSourceTemplates.C``) sets the solver's gravity to
    ``g0 - a`` with ``g0`` the fixed ``constant/g`` = (0, 0, -g), and adds the
    centrifugal, Euler and Coriolis forces with the cell centres' positions
    relative to the mesh origin (docs/model/coupled.md). The table therefore
    carries ``a = g0 - g_eff(origin)``: the rotated gravity and the
    acceleration of the mesh origin, Eq. (C1). `origin` is the mesh origin's
    position ``(y, z)`` in the tank frame relative to O (m, physical); for
    the case generator's mesh it is O itself, ``(0, 0)``. For another origin
    P the acceleration of P is that of O plus ``dOmega/dt x (P - O) + Omega x
    (Omega x (P - O))``. ``Omega`` and ``dOmega/dt`` are ``(theta', 0, 0)`` and
    ``(theta'', 0, 0)``.
    """
    check_roll_range(motion, case=case, max_roll_angle=max_roll_angle)
    gy, gz = motion.effective_gravity()
    py, pz = (float(v) for v in origin)
    w, dw = motion.roll_rate, motion.roll_acceleration
    # acceleration of P relative to O, tank frame: dw x r = (-dw r_z, dw r_y), Omega x (Omega x r) = -w^2 r
    gy = gy - (-dw * pz - w**2 * py)
    gz = gz - (dw * py - w**2 * pz)
    n = motion.time.size
    table = np.zeros((n, 10))
    table[:, 0] = motion.time
    table[:, 2], table[:, 3] = -gy, -motion.g - gz
    table[:, 4], table[:, 7] = w, dw
    return table


# --------------------------------------------------------------------------- loads
@dataclass(frozen=True)
class LiquidLoads:
    """Force (tank-frame ``y``, ``z``, N) and moment about O (about +x, N m) of the liquid on the tank."""

    time: np.ndarray
    lateral_force: np.ndarray
    vertical_force: np.ndarray
    roll_moment: np.ndarray

    def stack(self) -> np.ndarray:
        """Array (3, N) in the order of :data:`LOAD_NAMES`."""
        return np.stack([np.asarray(getattr(self, k), dtype=float) for k in LOAD_NAMES])

    @property
    def tipping_moment(self) -> np.ndarray:
        """The conventions' tipping moment (positive towards +y): ``-roll_moment``."""
        return -np.asarray(self.roll_moment)


def rigid_part(motion: TankMotion, liquid: LiquidParameters, *, linear: bool) -> LiquidLoads:
    """Loads of the liquid frozen at rest (mass m at ``(0, h_c)``, inertia J about O): Eq. (C2), or (C3) if `linear`."""
    m, hc, j = liquid.liquid_mass, liquid.centroid_height, liquid.rigid_roll_inertia
    th, w, dw = motion.roll_angle, motion.roll_rate, motion.roll_acceleration
    if linear:
        lateral_g = -motion.g * th - motion.a_y
        return LiquidLoads(motion.time, m * (hc * dw + lateral_g), -m * (motion.g + motion.heave_acceleration),
                           -m * hc * lateral_g - j * dw)
    gy, gz = motion.effective_gravity()
    return LiquidLoads(motion.time, m * (gy + dw * hc), m * (gz + w**2 * hc), -m * hc * gy - j * dw)


def sloshing_part(total: LiquidLoads, motion: TankMotion, liquid: LiquidParameters) -> LiquidLoads:
    """Total liquid loads minus the linear rigid part (C3) the slosh-off half-car already carries."""
    rigid = rigid_part(motion, liquid, linear=True)
    return LiquidLoads(motion.time, *(total.stack() - rigid.stack()))


def resample_loads(loads: LiquidLoads, time: np.ndarray, *, case: str, source: str = "fluid") -> LiquidLoads:
    """Loads linearly interpolated on `time`; ``ValueError`` naming `case` if they miss part of its span.

    A CFD history (adaptive time steps) must cover ``[time[0], time[-1]]``
    to within a thousandth of the grid step (the solver prints times to 10
    significant digits); no extrapolation beyond that.
    """
    t = np.asarray(loads.time, dtype=float)
    tol = 1e-3 * float(time[1] - time[0])
    if t.size < 2 or t[0] > time[0] + tol or t[-1] < time[-1] - tol:
        span = f"[{t[0]:.6g}, {t[-1]:.6g}] s" if t.size else "no times"
        raise ValueError(f"coupled case {case!r}: the {source} output covers {span}; the motion needs "
                         f"[{time[0]:.6g}, {time[-1]:.6g}] s (missing time range)")
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"coupled case {case!r}: the {source} output times are not increasing")
    return LiquidLoads(np.asarray(time), *(np.interp(time, t, v) for v in loads.stack()))


# --------------------------------------------------------------------------- stand-in fluid
@dataclass(frozen=True)
class EquivalentFluid:
    """The linear equivalent model as a "fluid": tank motion -> total liquid loads.

    Fixed part: mass ``m0`` at ``h0`` with roll inertia ``J0`` about O
    (`fixed_inertia` in kg m^2, else the half-car's
    :func:`~sloshride.vehicle.halfcar.fixed_part_inertia` of
    `fixed_liquid_inertia`: ``(m0 / m) J`` or ``m0 h0^2``), loads (C3) with these
    values. Sloshing mass ``m1`` at ``h1``:
    ``m1 (y1'' + a1) + c1 y1' + k1 y1 = 0`` with ``a1 = a_y - h1 theta'' + g theta``
    (docs/model/halfcar.md, row 5), started at its static value
    ``-a1(0) m1 / k1``; it adds ``F_y = k1 y1 + c1 y1'`` and
    ``M_x = -h1 (k1 y1 + c1 y1') - m1 g y1``. Exact for the first-order hold of
    ``a1`` (:mod:`sloshride.lti`). A test stand-in for the CFD.
    """

    liquid: LiquidParameters
    fixed_inertia: float | None = None
    fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA

    def __call__(self, motion: TankMotion) -> LiquidLoads:
        lq, g = self.liquid, motion.g
        m0, h0, m1, h1 = lq.fixed_mass, lq.fixed_height, lq.sloshing_mass, lq.sloshing_height
        j0 = (fixed_part_inertia(lq, self.fixed_liquid_inertia) if self.fixed_inertia is None
              else self.fixed_inertia)
        th, dw, ay = motion.roll_angle, motion.roll_acceleration, motion.a_y
        lateral_g = -g * th - ay
        fy = m0 * (h0 * dw + lateral_g)
        fz = -lq.liquid_mass * (g + motion.heave_acceleration)
        mx = -m0 * h0 * lateral_g - j0 * dw
        if m1 > 0:
            a1 = ay - h1 * dw + g * th
            y1, v1 = self._slosh(motion.time, a1, m1, lq.stiffness, lq.damping)
            spring = lq.stiffness * y1 + lq.damping * v1
            fy, mx = fy + spring, mx - h1 * spring - m1 * g * y1
        return LiquidLoads(motion.time, fy, fz, mx)

    @staticmethod
    def _slosh(time: np.ndarray, a1: np.ndarray, m1: float, k1: float, c1: float) -> tuple[np.ndarray, np.ndarray]:
        a = np.array([[0.0, 1.0], [-k1 / m1, -c1 / m1]])
        b = np.array([[0.0], [-1.0]])
        ad, b0, b1 = lti.discretise(a, b, float(time[1] - time[0]), hold="foh")
        x = lti.simulate(ad, b0, b1, a1[:, None], np.array([-a1[0] * m1 / k1, 0.0]))
        return x[:, 0], x[:, 1]


# --------------------------------------------------------------------------- OpenFOAM fluid
@dataclass
class OpenFOAMFluid:
    """The interFoam tank as a "fluid": tank motion -> total liquid loads (physical units).

    Each call is one CFD run (`sloshride.cfd.case`, ``motion`` excitation) in
    ``work_dir/iter_<k>``: the motion's table (:func:`motion_table`, one guard
    node appended), ``end_time`` = the motion's last time, the liquid
    starting at rest in the hydrostatic state of the initial effective
    gravity (``initial_roll``). The ``forces`` output (walls, about O) is
    mapped to the physical tank (``cfd_post.to_physical_forces``): lateral
    ``total_y``, vertical ``total_z``, roll moment ``total_x``. The solver
    writes no row at t = 0; there the liquid is at rest and hydrostatic, so
    the loads are ``F = m g_eff(0)``, ``M_x = -R F_y`` (pressure acts through
    the circle's centre). The history is then put on the motion's grid by
    :func:`resample_loads`, which refuses an output missing part of the span.

    `runner` is ``run_case(spec, case_dir, log=...) -> wall time`` (default
    `sloshride.cfd.case.run_case` with `run_options`); ``runs`` records the
    case directory and wall time of every call.
    """

    tank_radius: float
    tank_length: float
    density: float
    fill: float
    settings: CaseSettings
    work_dir: str | Path
    case: str
    max_roll_angle: float = MAX_ROLL_ANGLE
    runner: Callable | None = None
    run_options: Mapping = field(default_factory=dict)
    runs: list = field(default_factory=list)

    def spec(self, motion: TankMotion) -> CaseSpec:
        """The `CaseSpec` of a run under `motion` (checks the roll range and the start at rest)."""
        if abs(motion.roll_rate[0]) > 1e-12 or abs(motion.roll_acceleration[0]) > 1e-12:
            raise ValueError(f"coupled case {self.case!r}: the motion must start with zero roll rate and "
                             f"acceleration (the CFD liquid starts at rest); got {motion.roll_rate[0]!r} rad/s, "
                             f"{motion.roll_acceleration[0]!r} rad/s^2 (use ramped_window)")
        table = motion_table(motion, case=self.case, max_roll_angle=self.max_roll_angle)
        guard = table[-1].copy()
        guard[0] += table[-1, 0] - table[-2, 0]
        gy, gz = motion.effective_gravity()
        settings = replace(self.settings, end_time=float(motion.time[-1]))
        return CaseSpec(radius=self.tank_radius, length=self.tank_length, density=self.density, fill=self.fill,
                        excitation="motion", settings=settings,
                        excitation_params={"table": np.vstack([table, guard]),
                                           "initial_roll": float(np.arctan2(-gy[0], -gz[0]))})

    def __call__(self, motion: TankMotion) -> LiquidLoads:
        spec = self.spec(motion)
        case_dir = Path(self.work_dir) / f"iter_{len(self.runs) + 1:02d}"
        case_dir.parent.mkdir(parents=True, exist_ok=True)
        runner = self.runner or (lambda sp, d, log: run_case(sp, d, log=log, **self.run_options))
        wall = runner(spec, case_dir, log=case_dir.parent / f"{case_dir.name}.log")
        self.runs.append({"case_dir": str(case_dir), "wall_time": float(wall)})
        post = case_dir / "postProcessing" / "forces" / "0"
        for name in ("force.dat", "moment.dat"):
            if not (post / name).is_file():
                raise ValueError(f"coupled case {self.case!r}: the OpenFOAM output {post / name} is missing")
        force = to_physical_forces(read_forces_dat(post / "force.dat"), spec, kind="force")
        moment = to_physical_forces(read_forces_dat(post / "moment.dat"), spec, kind="moment")
        if not np.array_equal(force["time"].to_numpy(), moment["time"].to_numpy()):
            raise ValueError(f"coupled case {self.case!r}: force.dat and moment.dat in {post} have different times")
        mass = self.density * self.tank_length * float(segment_area(self.fill, self.tank_radius))
        gy, gz = motion.effective_gravity()
        later = force["time"].to_numpy() > motion.time[0]
        t = np.concatenate([[motion.time[0]], force["time"].to_numpy()[later]])
        fy = np.concatenate([[mass * gy[0]], force["total_y"].to_numpy()[later]])
        fz = np.concatenate([[mass * gz[0]], force["total_z"].to_numpy()[later]])
        mx = np.concatenate([[-self.tank_radius * mass * gy[0]], moment["total_x"].to_numpy()[later]])
        return resample_loads(LiquidLoads(t, fy, fz, mx), motion.time, case=self.case, source="OpenFOAM")


# --------------------------------------------------------------------------- half-car with external loads
def external_input_matrix(system: HalfCarSystem) -> np.ndarray:
    """State-space input matrix (10, 2) of generalised forces ``(Q_Z, Q_theta)`` on ``Z_b`` and ``theta``.

    ``x' = A x + B u + B_ext Q`` with ``B_ext = [[0], [M^-1 E_ext]]`` on the
    active degrees of freedom, ``E_ext`` the unit columns of ``Z_b`` and
    ``theta`` (the same construction as the road input of
    :func:`sloshride.vehicle.halfcar.build_system`).
    """
    n = system.mass.shape[0]
    idx = np.flatnonzero(system.active)
    e_ext = np.zeros((n, 2))
    e_ext[0, 0] = e_ext[1, 1] = 1.0
    b = np.zeros((2 * n, 2))
    b[n + idx] = np.linalg.solve(system.mass[np.ix_(idx, idx)], e_ext[idx])
    return b


@dataclass(frozen=True)
class HalfCarSolution:
    """States (N, 10), their rates (N, 10) and the tank motion of one half-car run."""

    state: np.ndarray
    rate: np.ndarray
    motion: TankMotion


def simulate_with_loads(system: HalfCarSystem, road: np.ndarray, dt: float, external: np.ndarray) -> HalfCarSolution:
    """Half-car `system` on `road` (2, N) with generalised forces `external` (N, 2) = ``(Q_Z, Q_theta)``.

    Exact for first-order holds of road and loads (:func:`sloshride.lti.discretise`);
    starts in the static equilibrium under the initial road and loads
    (``K q = E u(0) + E_ext Q(0)`` on the active degrees of freedom), as
    :func:`sloshride.vehicle.simulate.simulate` does for the road alone.
    """
    b_ext = external_input_matrix(system)
    b_all = np.hstack([system.b, b_ext])
    u = np.hstack([np.asarray(road, dtype=float).T, np.asarray(external, dtype=float)])
    ad, b0, b1 = lti.discretise(system.a, b_all, dt, hold="foh")
    x0 = simulate.equilibrium_state([system], u[None, 0, :2])[0]
    n = system.mass.shape[0]
    idx = np.flatnonzero(system.active)
    load0 = np.zeros(n)
    load0[[0, 1]] = u[0, 2:]
    x0[idx] += np.linalg.solve(system.stiffness[np.ix_(idx, idx)], load0[idx])
    x = lti.simulate(ad, b0, b1, u, x0)
    rate = x @ system.a.T + u @ b_all.T
    time = np.arange(x.shape[0]) * dt
    motion = TankMotion(time=time, roll_angle=x[:, 1], roll_rate=x[:, n + 1], roll_acceleration=rate[:, n + 1],
                        heave_acceleration=rate[:, n], g=system.g)
    return HalfCarSolution(state=x, rate=rate, motion=motion)


# --------------------------------------------------------------------------- waveform relaxation
@dataclass(frozen=True)
class CoupledResult:
    """Converged coupled solution: the half-car run, the fluid's total loads and every iteration's record."""

    solution: HalfCarSolution
    loads: LiquidLoads
    external: np.ndarray
    history: list[dict] = field(default_factory=list)

    @property
    def iterations(self) -> int:
        return len(self.history)


def _check_coupling_settings(tolerance: float, max_iterations: int, relaxation: float, scheme: str) -> None:
    if not np.isfinite(tolerance) or tolerance <= 0:
        raise ValueError(f"coupled.tolerance={tolerance!r} must be a number > 0")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int | np.integer) or max_iterations < 1:
        raise ValueError(f"coupled.max_iterations={max_iterations!r} must be an integer >= 1")
    if not np.isfinite(relaxation) or not 0 < relaxation <= 1:
        raise ValueError(f"coupled.relaxation={relaxation!r} must lie in (0, 1] (0 would never update the loads)")
    if scheme not in SCHEMES:
        raise ValueError(f"coupled.scheme={scheme!r} is not known; allowed: {', '.join(SCHEMES)}")


def _relative_rms(change: np.ndarray, reference: np.ndarray) -> float:
    scale = float(rms(reference))
    return float(rms(change)) / scale if scale > 0 else float(rms(change))


#: Relative singular-value cut-off of the IQN-ILS least squares (directions weaker than this are not used).
IQN_RCOND = 1e-3


def iqn_ils_update(residuals: Sequence[np.ndarray], answers: Sequence[np.ndarray]) -> np.ndarray:
    """Next loads of the IQN-ILS method from every iteration's (scaled) residual and answer.

    ``V = [r_2 - r_1, ..., r_k - r_(k-1)]``, ``W = [S_2 - S_1, ..., S_k - S_(k-1)]``;
    ``c = argmin |V c + r_k|`` (:func:`numpy.linalg.lstsq`, ``rcond = IQN_RCOND``);
    returns ``S_k + W c``. For an affine fluid map it is the secant (Broyden-like)
    step: exact once ``V`` spans the residual's changes.
    """
    v = np.stack([(b - a).ravel() for a, b in pairwise(residuals)], axis=1)
    w = np.stack([(b - a).ravel() for a, b in pairwise(answers)], axis=1)
    c, *_ = np.linalg.lstsq(v, -residuals[-1].ravel(), rcond=IQN_RCOND)
    return answers[-1] + (w @ c).reshape(answers[-1].shape)


def couple(system: HalfCarSystem, road: np.ndarray, dt: float, fluid: Callable[[TankMotion], LiquidLoads], *,
           case: str, tolerance: float = 0.01, max_iterations: int = 20, relaxation: float = 0.5,
           scheme: str = "aitken", initial: np.ndarray | None = None) -> CoupledResult:
    """Waveform relaxation of the half-car (liquid rigid) and a fluid supplying the sloshing part.

    Iteration k: the half-car `system` (slosh off, gravity roll stiffness
    on) runs with the generalised forces ``Q_k`` (N, 2) (:func:`simulate_with_loads`);
    `fluid` turns its tank motion into the total liquid loads; their
    sloshing part ``S_k`` (:func:`sloshing_part`, the vertical force and the
    roll moment) is the fluid's answer, the residual ``r_k = S_k - Q_k``.
    Recorded per iteration: ``roll_change`` = r.m.s. of the roll history's
    change from the previous iteration over its r.m.s. (NaN at k = 1),
    ``roll_residual`` = the same for the change an unrelaxed update would
    make, ``theta[S_k] - theta[Q_k]`` (equal to the next ``roll_change``
    when the relaxation is 1, and not made small by a small relaxation),
    the roll's r.m.s. (rad) and the relaxation factor used. Converged when ``roll_residual <
    tolerance``; the result is then the pair (motion of ``Q_k``, loads).
    Update ``Q_(k+1) = Q_k + w_k r_k`` with ``w_k = relaxation`` (``constant``)
    or Aitken's dynamic factor ``w_k = -w_(k-1) r_(k-1).(r_k - r_(k-1)) /
    |r_k - r_(k-1)|^2`` (``aitken``, first ``w_1 = relaxation``), or
    (``iqn_ils``, the interface quasi-Newton method with a least-squares
    model of the inverse Jacobian, Degroote et al. 2009) from the second
    iteration on ``Q_(k+1) = S_k + W c`` with ``c`` minimising
    ``|V c + r_k|``, the columns of ``V`` and ``W`` the changes of ``r`` and
    of ``S`` between successive iterations (singular values below
    :data:`IQN_RCOND` of the largest dropped: their directions are CFD noise),
    first step as ``constant``. Force and moment columns are scaled by the
    liquid's weight ``m g`` and ``m g B / 2`` in Aitken's products and in
    ``V``. `initial` is ``Q_1`` (default 0: the frozen liquid).

    Raises :class:`CouplingError` naming `case` when ``max_iterations`` pass
    without convergence or a history turns non-finite, with the history.
    """
    _check_coupling_settings(tolerance, max_iterations, relaxation, scheme)
    if system.slosh or not system.gravity_roll_stiffness:
        raise ValueError(f"coupled case {case!r}: the half-car must carry the rigid liquid (slosh=False) with "
                         "gravity_roll_stiffness=True (the fluid always feels gravity)")
    n_time = np.asarray(road).shape[-1]
    q = np.zeros((n_time, 2)) if initial is None else np.array(initial, dtype=float)
    if q.shape != (n_time, 2):
        raise ValueError(f"coupled case {case!r}: initial loads have shape {q.shape}; expected ({n_time}, 2)")
    history: list[dict] = []
    previous_roll, previous_residual, weight = None, None, relaxation
    residuals, answers = [], []  # scaled residuals and answers of every iteration (iqn_ils)
    # Aitken's dot products in comparable units: the liquid's weight and its moment at half-track (a
    # column scaled by its own size would let the solver noise of a near-zero vertical force dominate)
    weight_force = max(system.liquid.liquid_mass, 1.0) * system.g
    scale = np.array([weight_force, weight_force * system.vehicle.track_width / 2])
    for k in range(1, max_iterations + 1):
        run = simulate_with_loads(system, road, dt, q)
        loads = fluid(run.motion)
        s = sloshing_part(loads, run.motion, system.liquid)
        answer = np.stack([s.vertical_force, s.roll_moment], axis=1)
        residual = answer - q
        roll = run.motion.roll_angle
        record = {"iteration": k, "relaxation": float(weight), "roll_rms": float(rms(roll)),
                  "roll_change": float("nan") if previous_roll is None else _relative_rms(roll - previous_roll, roll)}
        if not (np.all(np.isfinite(answer)) and np.all(np.isfinite(roll))):
            record["roll_residual"] = float("nan")
            history.append(record)
            raise CouplingError(f"coupled case {case!r} diverged: non-finite loads or roll at iteration {k}", history)
        target = simulate_with_loads(system, road, dt, answer).motion.roll_angle
        record["roll_residual"] = _relative_rms(target - roll, target)
        history.append(record)
        if record["roll_residual"] < tolerance:
            return CoupledResult(solution=run, loads=loads, external=q, history=history)
        r = residual / scale
        if scheme == "iqn_ils":
            residuals.append(r)
            answers.append(answer)
            q = q + relaxation * residual if k == 1 else iqn_ils_update(residuals, answers)
            previous_roll, weight = roll, float("nan")  # from Q_3 on no relaxation factor is used
            continue
        if scheme == "aitken" and previous_residual is not None:
            dr = r - previous_residual
            denom = float(np.sum(dr * dr))
            if denom > 0:
                weight = -weight * float(np.sum(previous_residual * dr)) / denom
        previous_roll, previous_residual = roll, r
        q = q + weight * residual
    steps = ", ".join(f"{h['roll_residual']:.3g}" for h in history)
    raise CouplingError(f"coupled case {case!r} did not converge within coupled.max_iterations={max_iterations}: "
                        f"roll residual per iteration [{steps}], tolerance {tolerance:g}", history)


# --------------------------------------------------------------------------- cases and comparison
def check_cases(fills: Sequence[float], roads: Sequence[str], *, configured_fills: Sequence[float],
                configured_roads: Sequence[str]) -> list[tuple[float, str]]:
    """Coupled cases fill x road; ``ValueError`` naming the key for a fill or road that is not configured."""
    known = np.asarray(configured_fills, dtype=float)
    for i, f in enumerate(fills):
        if not np.any(np.isclose(known, f, rtol=0, atol=1e-9)):
            raise ValueError(f"coupled.fills[{i}] = {f!r} is not a configured fill (config key `fills`: "
                             f"{[float(x) for x in known]})")
    for i, r in enumerate(roads):
        if r not in configured_roads:
            raise ValueError(f"coupled.roads[{i}] = {r!r} is not a configured road (config key `roads`: "
                             f"{', '.join(configured_roads)})")
    return [(float(f), str(r)) for f in fills for r in roads]


def largest_roll_window(time: np.ndarray, roll: np.ndarray, *, window: float) -> slice:
    """Samples of the `window`-long span centred on the largest ``|roll|`` (shifted to stay in the record)."""
    dt = float(time[1] - time[0])
    n = round(window / dt) + 1
    if n > time.size:
        raise ValueError(f"coupled.window={window!r} s is longer than the record ({time[-1] - time[0]:.6g} s)")
    centre = int(np.argmax(np.abs(roll)))
    start = min(max(centre - n // 2, 0), time.size - n)
    return slice(start, start + n)


def ramped_window(tracks: np.ndarray, window: slice, *, dt: float, ramp: float) -> np.ndarray:
    """Road tracks (2, n) of `window`, their deviations faded in by ``(1 - cos(pi t / ramp)) / 2`` over `ramp` s.

    ``u_w(t) = w(t) u(t0 + t)`` with ``w`` rising from 0 to 1 on ``[0, ramp]``:
    the window starts on a flat road, so the half-car starts at rest in its
    flat-road equilibrium and the CFD with a level liquid at rest, exactly
    the initial state both assume; the same ramped window drives every
    model compared.
    """
    u = np.array(tracks, dtype=float)[:, window]
    n_ramp = round(ramp / dt)
    if not 0 < n_ramp < u.shape[1]:
        raise ValueError(f"coupled.ramp={ramp!r} s must be positive and shorter than the window "
                         f"({(u.shape[1] - 1) * dt:.6g} s)")
    t = np.arange(n_ramp) * dt
    u[:, :n_ramp] *= 0.5 * (1.0 - np.cos(np.pi * t / ramp))
    return u


def compare_loads(time: np.ndarray, model: LiquidLoads, reference: LiquidLoads, *, period: float
                  ) -> dict[str, dict[str, float]]:
    """NRMSE, correlation, peak error and lag of each load of `model` against `reference`.

    Per component :func:`sloshride.stages.validation_equivalent.compare_moments` (NRMSE over
    the reference's range, peak error relative to its peak, lag by
    cross-correlation within half a `period`).
    """
    return {name: compare_moments(time, np.asarray(getattr(model, name)), np.asarray(reference.time),
                                  np.asarray(getattr(reference, name)), period=period)
            for name in ("lateral_force", "roll_moment")}
