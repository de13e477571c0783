"""Waveform iteration of the half-car (liquid rigid) and a fluid: constant, Aitken and IQN-ILS relaxation.

:func:`couple` iterates whole histories: the half-car's tank motion goes to the fluid, the sloshing part
of the fluid's loads comes back as generalised forces, until the roll an update would make changes by
less than the tolerance (docs/model/coupled.md).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import pairwise

import numpy as np

from ..vehicle.halfcar import HalfCarSystem
from ..vehicle.metrics import rms
from .halfcar import HalfCarSolution, external_from, simulate_with_loads
from .loads import LiquidLoads, sloshing_part
from .motion import TankMotion

#: Relaxation schemes of :func:`couple`.
SCHEMES = ("aitken", "constant", "iqn_ils")


class CouplingError(RuntimeError):
    """A coupled case that did not converge; ``history`` holds every iteration's record."""

    def __init__(self, message: str, history: list[dict]):
        super().__init__(message)
        self.history = history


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
           case: str, tolerance: float, max_iterations: int, relaxation: float, scheme: str,
           initial: np.ndarray | None = None, sloshing_reference: str = "linear") -> CoupledResult:
    """Waveform relaxation of the half-car (liquid rigid) and a fluid supplying the sloshing part.

    Iteration k: the half-car `system` (slosh off, gravity roll stiffness
    on) runs with the generalised forces ``Q_k`` (N, 2) (:func:`~sloshride.coupling.halfcar.simulate_with_loads`);
    `fluid` turns its tank motion into the total liquid loads; their
    sloshing part ``S_k`` (:func:`~sloshride.coupling.loads.sloshing_part`, the vertical force and the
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
    ``V``. `initial` is ``Q_1`` (default 0: the frozen liquid). `sloshing_reference` is the frozen liquid
    subtracted from the fluid's loads (:func:`~sloshride.coupling.loads.sloshing_part`: ``linear`` C3 or
    ``exact`` C2).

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
        s = sloshing_part(loads, run.motion, system.liquid, reference=sloshing_reference)
        answer = external_from(s)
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
