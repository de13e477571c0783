"""Exact, batched simulation of many half-car scenarios at once.

Each scenario is a linear system ``x' = A x + B u`` (a
:class:`sloshride.vehicle.halfcar.HalfCarSystem`) driven by its own two road tracks
``u = (z_tL, z_tR)`` sampled at ``t_k = k dt``. Between samples the road is
held (:func:`hold_matrices`): constant (``zoh``), linear (``foh``, the
triangle hold, default) or cubic through the four nearest samples
(``cubic``); the state is then propagated *exactly* for that held input,

``x[k+1] = Ad x[k] + sum_o B_o u[k+o]``,

so the only error is the hold's interpolation of the road: O(dt) for ZOH,
O(dt^2) for FOH (none at all for a piecewise-linear road), O(dt^4) for the
cubic hold on a smooth road. FOH suits the rough AR(1) roads (no smoothness
to exploit); the cubic hold suits smooth inputs (harmonic roads, cosine bumps).

All scenarios are simulated together in block form (:func:`_run`): the
outputs of a block of L samples are one linear map of the block's initial
state and road window, and the block starts follow a recursion of N / L
steps, so a run costs a few large batched products and about
``2 sqrt(N / L)`` small ones. Large sweeps are cut into chunks of
scenarios; a ``reduce`` callback turns each chunk's time histories into
metrics, so memory stays bounded by the chunk.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from math import factorial

import numpy as np
from scipy.linalg import expm

from .. import lti
from .halfcar import LINEAR_OUTPUTS, OUTPUTS, STATE_NAMES, TYRE_CONTACTS, HalfCarSystem
from .liftoff import continue_switched

#: Road holds between samples.
HOLDS = ("zoh", "foh", "cubic")
#: Working memory aimed at per chunk when the chunk size is chosen automatically, bytes.
CHUNK_MEMORY = 256 * 2**20
#: Chunk size used when the road is a callable and no chunk size is given.
CALLABLE_CHUNK = 32
#: Allowed values of ``initial`` besides an explicit state array.
INITIAL_STATES = ("equilibrium", "zero")

Road = np.ndarray | Callable[[slice], np.ndarray]
Reduce = Callable[[dict[str, np.ndarray], slice], Mapping[str, np.ndarray]]


def hold_matrices(a: np.ndarray, b: np.ndarray, dt: float, *, hold: str
                  ) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """Exact discrete system ``x[k+1] = Ad x[k] + sum_o B_o u[k+o]`` for the road `hold`.

    Parameters
    ----------
    a, b : ndarray, shapes (S, n, n) and (S, n, m)
    dt : float
    hold : {"zoh", "foh", "cubic"}
        ``zoh``, ``foh``: :func:`sloshride.lti.discretise` (offsets (0,) and
        (0, 1)). ``cubic``: the input on ``[t_k, t_k+1]`` is the cubic through
        ``u[k-1] .. u[k+2]`` (offsets (-1, 0, 1, 2)); with ``tau = s / dt`` and
        Lagrange coefficients ``u(tau) = sum_j c_j tau^j``,
        ``x[k+1] = Ad x[k] + sum_j j! E_j c_j`` where ``E_j`` are blocks of
        ``expm([[A dt, B dt, 0, 0, 0], [0, 0, I, 0, 0], [0, 0, 0, I, 0],
        [0, 0, 0, 0, I], [0, 0, 0, 0, 0]])`` (the chain carries ``u`` and its
        tau-derivatives).

    Returns
    -------
    ad : ndarray (S, n, n)
    b_stack : ndarray (S, n, m * len(offsets))
        ``[B_o for o in offsets]`` side by side.
    offsets : tuple of int
    """
    if hold not in HOLDS:
        raise ValueError(f"hold={hold!r} is not known; allowed: {', '.join(HOLDS)}")
    if hold in lti.HOLDS:
        ad, b0, b1 = lti.discretise(a, b, dt, hold=hold)
        return (ad, b0, (0,)) if hold == "zoh" else (ad, np.concatenate([b0, b1], axis=-1), (0, 1))
    n, m = a.shape[-1], b.shape[-1]
    big = np.zeros(a.shape[:-2] + (n + 4 * m, n + 4 * m))
    big[..., :n, :n] = a * dt
    big[..., :n, n:n + m] = b * dt
    for j in range(3):
        big[..., n + j * m:n + (j + 1) * m, n + (j + 1) * m:n + (j + 2) * m] = np.eye(m)
    e = expm(big)
    blocks = [factorial(j) * e[..., :n, n + j * m:n + (j + 1) * m] for j in range(4)]
    b_stack = np.concatenate([sum(coef[j] * blocks[j] for j in range(4)) for coef in _CUBIC_COEFFICIENTS],
                             axis=-1)
    return e[..., :n, :n], b_stack, CUBIC_OFFSETS


#: Sample offsets of the cubic hold and the tau-polynomial coefficients (c0..c3) of the Lagrange
#: basis through tau = -1, 0, 1, 2, one row per offset.
CUBIC_OFFSETS = (-1, 0, 1, 2)
_CUBIC_COEFFICIENTS = ((0.0, -1 / 3, 1 / 2, -1 / 6), (1.0, -1 / 2, -1.0, 1 / 2),
                       (0.0, 1.0, 1 / 2, -1 / 2), (0.0, -1 / 6, 0.0, 1 / 6))


def _padded_road(u: np.ndarray, offsets: tuple[int, ...], length: int) -> np.ndarray:
    """Road samples from ``u[-lo]`` on, shape (S, m, length), zero past ``u[N-1+hi]``.

    The steps read ``lo = -min(offsets)`` samples before the start and
    ``hi = max(offsets) - 1`` past the end. Those are cubic extrapolations:
    they lie on the cubic through the four end samples, so the end intervals
    of the cubic hold get the one-sided cubic.
    """
    lo, hi = -min(offsets), max(offsets) - 1
    n_sys, m, n_time = u.shape
    out = np.empty((n_sys, m, length))
    out[:, :, lo:lo + n_time] = u
    if lo:
        out[:, :, :lo] = (4 * u[:, :, 0] - 6 * u[:, :, 1] + 4 * u[:, :, 2] - u[:, :, 3])[:, :, None]
    if hi > 0:
        out[:, :, lo + n_time:lo + n_time + hi] = (4 * u[:, :, -1] - 6 * u[:, :, -2] + 4 * u[:, :, -3]
                                                   - u[:, :, -4])[:, :, None]
    out[:, :, lo + n_time + max(hi, 0):] = 0.0
    return out


def _block_length(n: int, p: int, m: int, spread: int, n_time: int) -> int:
    """Block length L of :func:`_run`.

    Multiply-adds per sample: outputs ``p (n + m (L + spread))``, recursion
    forcing ``n m (L + spread) / L`` and recursion ``~2 n^2 / L``, least at
    ``L = sqrt((n m spread + 2 n^2) / (p m))``. The recursion's Python steps
    (``~2 sqrt(N / L)``) favour longer blocks, so L is at least 16, and a
    multiple of 8 (the fast BLAS kernels).
    """
    best = np.sqrt((n * m * spread + 2 * n * n) / (p * m))
    return int(min(max(16, 8 * round(best / 8)), n_time))


def _run(ad: np.ndarray, b_stack: np.ndarray, offsets: tuple[int, ...], c: np.ndarray, d: np.ndarray,
         u: np.ndarray, x0: np.ndarray, *, keep_states: bool) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Outputs ``y[k] = C x[k] + D u[k]`` of the recursion of :func:`hold_matrices`, and optionally states.

    Block form, exact up to round-off. With blocks of L samples and
    ``X_b = x[bL]``, every output in block b is a linear map of the block
    start and of the road window ``u[bL - lo .. bL + L - 1 + top]``:

    ``y[bL + j] = C Ad^j X_b + sum_w H_jw u[bL + w]``,
    ``H_jw = sum_o sum_(i < j, i + o = w) C Ad^(j-1-i) B_o + [w = j] D``,

    so all outputs are one batched product. The block starts obey
    ``X_(b+1) = Ad^L X_b + sum_w W_w u[bL + w]`` with
    ``W_w = sum_(o, 0 <= w - o < L) Ad^(L-1-w+o) B_o``, a recursion of N / L
    steps (:func:`_recurrence`). Returns lists of (S, N) arrays (views of
    one buffer, each row contiguous): the p outputs, then the n states if asked.
    """
    n_sys, n, _ = ad.shape
    m, n_time = u.shape[1], u.shape[2]
    if keep_states:
        c = np.concatenate([c, np.broadcast_to(np.eye(n), (n_sys, n, n))], axis=1)
        d = np.concatenate([d, np.zeros((n_sys, n, m))], axis=1)
    p = c.shape[1]
    lo, top = -min(offsets), max(offsets)
    block = _block_length(n, p, m, lo + top, n_time)
    n_blocks = -(-n_time // block)
    head_block = max(1, int(np.ceil(np.sqrt(n_blocks))))
    n_alloc = head_block * -(-n_blocks // head_block)  # block starts computed, >= n_blocks
    width = block + lo + top
    padded = _padded_road(u, offsets, (n_alloc - 1) * block + width)

    # operand rows b: [X_b (n) | u[c, bL + w - lo] for c, w (m * width)]
    operand = np.empty((n_sys, n_alloc, n + m * width))
    windows = np.lib.stride_tricks.sliding_window_view(padded, width, axis=2)[:, :, ::block][:, :, :n_alloc]
    operand[:, :, n:].reshape(n_sys, n_alloc, m, width)[...] = windows.transpose(0, 2, 1, 3)

    powers = np.empty((block + 1, n_sys, n, n))
    powers[0] = np.eye(n)
    for j in range(block):
        np.matmul(ad, powers[j], out=powers[j + 1])
    responses = [powers[:block] @ b_stack[:, :, q * m:(q + 1) * m] for q in range(len(offsets))]  # Ad^k B_o
    weights = np.zeros((n_sys, n, m, width))
    for q, o in enumerate(offsets):
        weights[:, :, :, o + lo:o + lo + block] += responses[q][::-1].transpose(1, 2, 3, 0)
    forcing = operand[:, :, n:] @ weights.reshape(n_sys, n, m * width).transpose(0, 2, 1)
    _recurrence(powers[block], forcing, x0, head_block, out=operand[:, :, :n])

    markov = np.zeros((n_sys, block, p, m, width))
    for q, o in enumerate(offsets):
        c_response = c @ responses[q]  # C Ad^k B_o, shape (L, S, p, m)
        for j in range(1, block):
            markov[:, j, :, :, o + lo:o + lo + j] += c_response[j - 1::-1].transpose(1, 2, 3, 0)
    for j in range(block):
        markov[:, j, :, :, j + lo] += d
    operator = np.concatenate([(c @ powers[:block]).transpose(1, 0, 2, 3),
                               markov.reshape(n_sys, block, p, m * width)], axis=3)
    # one product per output, written to its own rows: every output's history is contiguous in time
    # (reductions along time then read memory in order); sample bL + j of output i at y[i, :, b, j]
    y = np.empty((p, n_sys, n_alloc, block))
    for i in range(p):
        np.matmul(operand, operator[:, :, i].transpose(0, 2, 1), out=y[i])
    rows = list(y.reshape(p, n_sys, n_alloc * block)[:, :, :n_time])
    return rows[:p - n * keep_states], rows[p - n * keep_states:]


def _recurrence(phi: np.ndarray, forcing: np.ndarray, x0: np.ndarray, block: int, *, out: np.ndarray) -> None:
    """Write ``X_0 = x0``, ``X_(b+1) = phi X_b + f_b`` into `out` (S, B, n), rows ``X_b``; `forcing` (S, B, n).

    B must be a multiple of `block` (K). Two-level scan: block heads from
    ``Z_(c+1) = phi^K Z_c + sum_j phi^(K-1-j) f_(cK+j)`` (the sums as one
    batched product), then K steps taken for all blocks at once.
    """
    n_sys, n_steps, n = forcing.shape
    n_heads = n_steps // block
    f = forcing.reshape(n_sys, n_heads, block, n)
    powers = np.empty((block + 1, n_sys, n, n))
    powers[0] = np.eye(n)
    for j in range(block):
        np.matmul(phi, powers[j], out=powers[j + 1])
    # row vectors: Z^T_(c+1) = Z^T_c (phi^K)^T + sum_j f^T_(cK+j) (phi^(K-1-j))^T
    weights = powers[block - 1::-1].transpose(1, 0, 3, 2).reshape(n_sys, block * n, n)
    sums = f.reshape(n_sys, n_heads, block * n) @ weights
    phi_t, phi_block_t = phi.transpose(0, 2, 1), powers[block].transpose(0, 2, 1)
    heads = np.empty((n_sys, n_heads, n))
    z = x0[:, None, :]
    for h in range(n_heads):
        heads[:, h:h + 1] = z
        z = z @ phi_block_t + sums[:, h:h + 1]
    rows = out.reshape(n_sys, n_heads, block, n)
    x = heads
    for j in range(block):
        rows[:, :, j] = x
        x = x @ phi_t + f[:, :, j]


def equilibrium_state(systems: Sequence[HalfCarSystem], road0: np.ndarray) -> np.ndarray:
    """Static equilibrium states ``x`` (S, n) for constant road heights `road0` (S, 2).

    Solves ``K q = E u0`` on each system's active degrees of freedom (frozen ones stay 0).
    """
    k = np.stack([s.stiffness for s in systems])
    rhs = np.einsum("sij,sj->si", np.stack([s.road_input for s in systems]), road0)
    frozen = ~np.stack([s.active for s in systems])
    k[frozen[:, :, None] | frozen[:, None, :]] = 0.0
    k[frozen[:, :, None] & np.eye(k.shape[-1], dtype=bool)] = 1.0
    rhs[frozen] = 0.0
    q = np.linalg.solve(k, rhs[:, :, None])[:, :, 0]
    return np.concatenate([q, np.zeros_like(q)], axis=1)


def simulate(systems: Sequence[HalfCarSystem] | HalfCarSystem, road: Road, dt: float, *, hold: str = "foh",
             outputs: Sequence[str] | None = None, initial: str | np.ndarray = "equilibrium",
             states: bool = False, chunk_size: int | None = None, reduce: Reduce | None = None,
             tyre_contact: str = "linear") -> dict[str, np.ndarray]:
    """Simulate every scenario exactly for the held road input; return the outputs.

    Parameters
    ----------
    systems : sequence of HalfCarSystem (or one)
        One system per scenario.
    road : ndarray (S, 2, N) or callable
        Road displacements (left, right), m, at ``t_k = k dt``. A callable
        ``road(slice) -> ndarray (len, 2, N)`` gives the tracks of the
        scenarios in the slice, so a large sweep never holds all roads.
        Systems built with ``lateral=True`` take a third row, the lateral
        acceleration ``a_y`` (m/s^2): shape (S, 3, N).
    dt : float
        Sample interval, s (the paper uses 1 ms).
    hold : {"foh", "zoh", "cubic"}
        Road between samples: linear, constant, or cubic through the four
        nearest samples (needs N >= 4). See the module docstring.
    outputs : sequence of str, optional
        Names from :data:`sloshride.vehicle.halfcar.OUTPUTS`; default all.
    initial : {"equilibrium", "zero"} or ndarray (S, 10)
        Initial state: static equilibrium on the initial road heights
        (default), the flat-road equilibrium (zero deviations), or given
        (order :data:`sloshride.vehicle.halfcar.STATE_NAMES`).
    states : bool
        Also return the states as ``"state"``, shape (S, 10, N).
    chunk_size : int, optional
        Scenarios simulated together; default from :data:`CHUNK_MEMORY` (an
        array road) or :data:`CALLABLE_CHUNK` (a callable road).
    reduce : callable, optional
        ``reduce(chunk_outputs, slice) -> dict`` applied to each chunk's
        outputs (arrays with the scenario axis first); the returned arrays,
        concatenated over chunks, are the result instead of the histories.
    tyre_contact : {"linear", "unilateral"}
        ``linear``: the tyre is a spring that can pull the ground. ``unilateral``:
        it carries load only in compression (:mod:`sloshride.vehicle.liftoff`); the
        scenarios in which no tyre load turns negative are the linear ones,
        bit for bit, the others are continued exactly through each lift-off
        and landing (holds ``zoh`` and ``foh``).

    Returns
    -------
    dict of str to ndarray
        Shapes (S, N) for time histories, (S,) for static loads (see
        :data:`~sloshride.vehicle.halfcar.OUTPUTS`), or whatever `reduce` returns.
    """
    systems = [systems] if isinstance(systems, HalfCarSystem) else list(systems)
    names = _check_outputs(outputs)
    if not np.isfinite(dt) or dt <= 0:
        raise ValueError(f"dt={dt!r} must be a finite time step > 0 s")
    if hold not in HOLDS:
        raise ValueError(f"hold={hold!r} is not known; allowed: {', '.join(HOLDS)}")
    if tyre_contact not in TYRE_CONTACTS:
        raise ValueError(f"tyre_contact={tyre_contact!r} is not known; allowed: {', '.join(TYRE_CONTACTS)}")
    n_sys = len(systems)
    if n_sys == 0:
        raise ValueError("systems is empty; give at least one HalfCarSystem")
    min_time = 4 if hold == "cubic" else 2
    if callable(road):
        get_road, chunk = road, CALLABLE_CHUNK if chunk_size is None else chunk_size
    else:
        road_array = np.asarray(road, dtype=float)
        _check_road(road_array, n_sys, min_time, n_inputs=systems[0].b.shape[1])
        get_road = road_array.__getitem__
        per_scenario = 8 * road_array.shape[-1] * (3 * len(STATE_NAMES) + len(OUTPUTS) + 8)
        chunk = max(1, CHUNK_MEMORY // per_scenario) if chunk_size is None else chunk_size
    if not isinstance(chunk, int | np.integer) or chunk < 1:
        raise ValueError(f"chunk_size={chunk_size!r} must be a positive integer")
    x0 = _initial(initial, n_sys, len(STATE_NAMES))

    pieces: list[Mapping[str, np.ndarray]] = []
    for start in range(0, n_sys, chunk):
        sl = slice(start, min(start + chunk, n_sys))
        u = np.asarray(get_road(sl), dtype=float)
        _check_road(u, sl.stop - sl.start, min_time, what=f"road for scenarios {sl.start}..{sl.stop - 1}",
                    n_inputs=systems[0].b.shape[1])
        out = _simulate_chunk(systems[sl], u, dt, hold, names, x0 if isinstance(x0, str) else x0[sl], states,
                              tyre_contact)
        pieces.append(reduce(out, sl) if reduce is not None else out)
    return {key: np.concatenate([np.asarray(p[key]) for p in pieces]) for key in pieces[0]}


def _simulate_chunk(systems: Sequence[HalfCarSystem], u: np.ndarray, dt: float, hold: str,
                    names: Sequence[str], initial: str | np.ndarray, keep_states: bool,
                    tyre_contact: str = "linear") -> dict[str, np.ndarray]:
    ad, b_stack, offsets = hold_matrices(np.stack([s.a for s in systems]), np.stack([s.b for s in systems]), dt,
                                         hold=hold)
    if isinstance(initial, str):
        x0 = equilibrium_state(systems, u[:, :, 0]) if initial == "equilibrium" else np.zeros(ad.shape[:2])
    else:
        x0 = initial
    need = set(names)
    tyres = ("tyre_load_dynamic_left", "tyre_load_dynamic_right")
    if need & {"load_transfer_ratio", "tyre_contact_left", "tyre_contact_right"} or tyre_contact == "unilateral":
        need |= set(tyres)
    rows = [LINEAR_OUTPUTS.index(name) for name in LINEAR_OUTPUTS if name in need]
    c = np.stack([s.c_out[rows] for s in systems])
    d = np.stack([s.d_out[rows] for s in systems])
    y, x = _run(ad, b_stack, offsets, c, d, u, x0, keep_states=keep_states)

    static = np.stack([s.static_tyre_load for s in systems])
    loads = [static[:, i:i + 1] + y[rows.index(LINEAR_OUTPUTS.index(t))] for i, t in enumerate(tyres)
             if LINEAR_OUTPUTS.index(t) in rows]
    contact = np.stack(loads, axis=1) > 0 if loads else None
    if tyre_contact == "unilateral":
        contact = _continue_lifted(systems, u, dt, hold, rows, y, x, contact, ad, b_stack, offsets, c, d, x0)
    linear = {LINEAR_OUTPUTS[r]: y[i] for i, r in enumerate(rows)}
    derived = {"static_tyre_load_left": static[:, 0], "static_tyre_load_right": static[:, 1]}
    if "load_transfer_ratio" in need:
        left = static[:, :1] + linear["tyre_load_dynamic_left"]
        right = static[:, 1:] + linear["tyre_load_dynamic_right"]
        with np.errstate(invalid="ignore"):  # both tyres off the ground: 0 / 0 = NaN, undefined
            derived["load_transfer_ratio"] = (right - left) / (right + left)
    if contact is not None:
        derived["tyre_contact_left"] = contact[:, 0].astype(np.int8)
        derived["tyre_contact_right"] = contact[:, 1].astype(np.int8)
    out = {name: linear[name] if name in linear else derived[name] for name in names}
    if keep_states:
        out["state"] = np.stack(x, axis=1)
    return out


def _continue_lifted(systems: Sequence[HalfCarSystem], u: np.ndarray, dt: float, hold: str, rows: list[int],
                     y: list[np.ndarray], x: list[np.ndarray], contact: np.ndarray, ad: np.ndarray,
                     b_stack: np.ndarray, offsets: tuple[int, ...], c: np.ndarray, d: np.ndarray,
                     x0: np.ndarray) -> np.ndarray:
    """Replace the outputs of the scenarios whose linear tyre pulls by the unilateral-tyre solution.

    The linear path is exact up to the sample before each scenario's first
    negative tyre load; from there :func:`sloshride.vehicle.liftoff.continue_switched`
    takes over, with this module's block solver for the stretches on the
    ground (the outputs `y` and the states `x`, if kept, are written in place).
    """
    lifted = np.flatnonzero(~contact.all(axis=(1, 2)))
    if lifted.size == 0:
        return contact
    starts = np.maximum(np.argmax(~contact[lifted].all(axis=1), axis=1) - 1, 0)
    _, states = _run(ad[lifted], b_stack[lifted], offsets, c[lifted, :0], d[lifted, :0], u[lifted], x0[lifted],
                     keep_states=True)

    def predict(j: int, x_k: np.ndarray, k: int, k1: int) -> tuple[np.ndarray, np.ndarray]:
        i = lifted[j]
        ys, xs = _run(ad[i:i + 1], b_stack[i:i + 1], offsets, c[i:i + 1], d[i:i + 1], u[i:i + 1, :, k:k1 + 1],
                      x_k[None], keep_states=True)
        return np.stack([r[0] for r in ys]), np.stack([r[0] for r in xs])

    y_lifted = np.stack([row[lifted] for row in y], axis=1)
    x_lifted = np.stack(states, axis=1)
    contact[lifted] = continue_switched([systems[i] for i in lifted], u[lifted], dt, hold, rows, starts,
                                        y_lifted, x_lifted, predict).astype(bool)
    for rows_out, new in ((y, y_lifted), (x, x_lifted)):
        for i, row in enumerate(rows_out):
            row[lifted] = new[:, i]
    return contact


def _check_outputs(outputs: Sequence[str] | None) -> list[str]:
    if outputs is None:
        return list(OUTPUTS)
    names = [outputs] if isinstance(outputs, str) else list(outputs)
    unknown = [name for name in names if name not in OUTPUTS]
    if unknown or not names:
        raise ValueError(f"outputs={outputs!r} has unknown or no names {unknown}; allowed: {', '.join(OUTPUTS)}")
    return names


def _check_road(u: np.ndarray, n_sys: int, min_time: int, *, what: str = "road", n_inputs: int = 2) -> None:
    if u.ndim != 3 or u.shape[0] != n_sys or u.shape[1] != n_inputs or u.shape[2] < min_time:
        inputs = "track=2 (left, right)" if n_inputs == 2 else f"input={n_inputs} (left, right road, a_y)"
        raise ValueError(f"{what} has shape {u.shape}; expected (scenario={n_sys}, {inputs}, "
                         f"time>={min_time} for this hold)")
    if not np.all(np.isfinite(u)):
        raise ValueError(f"{what} contains non-finite values")


def _initial(initial: str | np.ndarray, n_sys: int, n: int) -> str | np.ndarray:
    if isinstance(initial, str):
        if initial not in INITIAL_STATES:
            raise ValueError(f"initial={initial!r} is not known; allowed: {', '.join(INITIAL_STATES)} "
                             f"or an array of shape ({n_sys}, {n})")
        return initial
    x0 = np.asarray(initial, dtype=float)
    if x0.shape != (n_sys, n):
        raise ValueError(f"initial has shape {x0.shape}; expected (scenario={n_sys}, state={n})")
    return x0
