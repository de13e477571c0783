"""Linear 4-DOF half-car of the sprayer (paper Eqs. 16-21, Table 7) coupled with the equivalent slosh model.

Derivation, sign conventions and the list of departures from the paper's
Eqs. 22-24 are in ``docs/model/halfcar.md``. In short: the body rolls about
the roll centre O (the tank bottom centre; with ``vehicle.tank_height = e > 0``
about an axis ``e`` below O, and every liquid height ``h`` below reads ``h + e``),
``Z_b`` is the vertical displacement of O, the roll angle ``theta`` is positive when the right side
(+y, at ``y = +B/2``) goes up, so that ``Z_L = Z_b - B theta / 2`` and
``Z_R = Z_b + B theta / 2`` (Eqs. 20-21). The generalised coordinates are

``q = (Z_b, theta, Z_wL, Z_wR, y1)``

with ``y1`` the sloshing mass's lateral displacement relative to the body.
Lagrange's equations, linearised about the static equilibrium, give

``M q'' + C q' + K q = E u``,   ``u = (z_tL, z_tR)``  (road displacements),

with (``m_b = m_frame + m_liquid``, ``kappa`` the gravity roll stiffness)::

    M = [[m_b, 0,              0,    0,    0      ],
         [0,   I_s + m1 h1^2,  0,    0,   -m1 h1  ],
         [0,   0,              m_w,  0,    0      ],
         [0,   0,              0,    m_w,  0      ],
         [0,  -m1 h1,          0,    0,    m1     ]]
    K = [[2 k_s,  0,                    -k_s,       -k_s,       0   ],
         [0,      k_s B^2 / 2 - kappa,   k_s B / 2, -k_s B / 2, m1 g],
         [-k_s,   k_s B / 2,             k_s + k_t,  0,         0   ],
         [-k_s,  -k_s B / 2,             0,          k_s + k_t, 0   ],
         [0,      m1 g,                  0,          0,         k1  ]]

C is K's suspension part with ``c_s`` for ``k_s`` plus ``c1`` on ``y1``;
``E = k_t`` on the wheel rows. With the slosh OFF the liquid is a rigid part
of the body and ``y1`` is frozen at 0 (its rows of the state matrix are zero).

The state is ``x = (q, q')`` (:data:`STATE_NAMES`); :data:`OUTPUTS` lists the
outputs with units.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from .. import GRAVITY, config
from ..tank import Tank, check_fill

#: Allowed interpretations of the paper's sprung mass and inertia (Table 7).
SPRUNG_MASS_MODES = ("frame_plus_liquid", "total")
#: Tyre contact laws: a spring that can pull (``linear``) or one that carries load only in compression.
TYRE_CONTACTS = ("linear", "unilateral")
#: Roll inertia of the equivalent model's fixed mass (config ``halfcar.fixed_liquid_inertia``): its share
#: ``(m0 / m) J`` of the frozen liquid's inertia, or the point mass ``m0 h0^2`` (docs/model/halfcar.md).
FIXED_LIQUID_INERTIAS = ("proportional", "point_mass")
#: Library default of the fixed part's inertia: the config schema's ``halfcar.fixed_liquid_inertia``.
DEFAULT_FIXED_LIQUID_INERTIA = config.defaults("halfcar")["fixed_liquid_inertia"]

#: Generalised coordinates, in the order of the mass, damping and stiffness matrices.
DOF_NAMES = ("body_displacement", "roll_angle", "wheel_displacement_left", "wheel_displacement_right",
             "slosh_displacement")
#: State vector x = (q, q').
STATE_NAMES = DOF_NAMES + tuple(name + "_rate" for name in DOF_NAMES)
#: Road inputs u.
INPUT_NAMES = ("road_left", "road_right")

#: Outputs of :func:`sloshride.vehicle.simulate.simulate`: name -> (units, long name, dims).
#: Every dynamic quantity is a deviation from the static equilibrium.
OUTPUTS = {
    "body_acceleration": ("m/s^2", "vertical acceleration of the body at the roll centre O", ("scenario", "time")),
    "roll_angle": ("rad", "body roll angle, positive when the right side goes up", ("scenario", "time")),
    "roll_rate": ("rad/s", "body roll rate", ("scenario", "time")),
    "roll_acceleration": ("rad/s^2", "body roll acceleration", ("scenario", "time")),
    "suspension_deflection_left": ("m", "dynamic deflection of the left suspension, positive in compression",
                                   ("scenario", "time")),
    "suspension_deflection_right": ("m", "dynamic deflection of the right suspension, positive in compression",
                                    ("scenario", "time")),
    "tyre_load_dynamic_left": ("N", "dynamic load of the left tyre, k_t (z_tL - Z_wL), positive = more load",
                               ("scenario", "time")),
    "tyre_load_dynamic_right": ("N", "dynamic load of the right tyre, k_t (z_tR - Z_wR), positive = more load",
                                ("scenario", "time")),
    "slosh_displacement": ("m", "lateral displacement of the sloshing mass relative to the tank (0 with slosh off)",
                           ("scenario", "time")),
    "load_transfer_ratio": ("1", "load transfer ratio (F_zR - F_zL) / (F_zR + F_zL), static + dynamic loads",
                            ("scenario", "time")),
    "tyre_contact_left": ("1", ("1 while the left tyre's total load (static + dynamic) is > 0, 0 while it is off "
                                "the ground (or, with the linear tyre, pulling it)"), ("scenario", "time")),
    "tyre_contact_right": ("1", ("1 while the right tyre's total load (static + dynamic) is > 0, 0 while it is "
                                 "off the ground (or, with the linear tyre, pulling it)"), ("scenario", "time")),
    "static_tyre_load_left": ("N", "static load of the left tyre", ("scenario",)),
    "static_tyre_load_right": ("N", "static load of the right tyre", ("scenario",)),
}
#: Outputs that are linear in (x, u): rows of the output matrices C and D, in this order.
LINEAR_OUTPUTS = tuple(name for name, (_, _, dims) in OUTPUTS.items()
                       if dims == ("scenario", "time") and name != "load_transfer_ratio"
                       and not name.startswith("tyre_contact_"))


def _require(condition: bool, name: str, value: object, allowed: str) -> None:
    if not condition:
        raise ValueError(f"{name}={value!r} is not allowed; {allowed}")


@dataclass(frozen=True)
class VehicleParameters:
    """Half-car parameters (config.yaml ``halfcar.vehicle``). Build with :meth:`from_config`.

    The fields have no defaults here: the defaults (the paper's Table 7, units corrected) are written once, in
    the config schema's ``halfcar.vehicle`` block (:mod:`sloshride.config`; ``sloshride defaults
    halfcar.vehicle`` prints them), and :meth:`from_config` fills in every key a mapping leaves out. A new
    parameter is a field here and a key with its default in the schema.

    Parameters
    ----------
    sprung_mass : float
        ``m_b``, kg (Table 7: 103.7). Meaning set by `sprung_mass_mode`.
    sprung_roll_inertia : float
        ``I_b`` about the roll centre O, kg m^2 (Table 7: 89.7, printed "kg m^3").
    unsprung_mass : float
        ``m_wL = m_wR``, kg (Table 7: 15.8).
    suspension_stiffness, suspension_damping : float
        ``k_s`` N/m (Table 7: 16 000, printed "kg m^-1") and ``c_s`` N s/m (Table 7: 500), each side.
    tyre_stiffness : float
        ``k_t``, N/m (Table 7: 20 000). Table 7 gives no tyre damping; the tyre is a spring.
    track_width : float
        ``B``, m (Table 7: 0.75, printed "wheelbase").
    speed : float
        Travel speed, m/s; used to build roads, not by the dynamics.
    frame_cog_height : float
        Height of the frame's centre of mass above the roll axis, m (the paper is silent; 0).
    tank_height : float
        Height ``e`` of the tank bottom O above the body's roll axis, m (0: the paper's roll centre O).
    roll_centre_height : float
        Height ``h_rc`` of the roll axis P above the ground, m (Table 7 gives none; an assumption,
        docs/model/rollover.md). Used by the lateral loading only (:func:`lateral_input`).
    unsprung_mass_height : float
        Height ``h_w`` of the unsprung masses' centres above the ground, m (an assumption, as
        `roll_centre_height`). Used by the lateral loading only.
    sprung_mass_mode : {"frame_plus_liquid", "total"}
        ``"frame_plus_liquid"``: `sprung_mass` and `sprung_roll_inertia` are the
        frame's, the liquid is added per fill. ``"total"``: they are the whole
        sprung body's; the frame gets what the liquid leaves.
    """

    sprung_mass: float
    sprung_roll_inertia: float
    unsprung_mass: float
    suspension_stiffness: float
    suspension_damping: float
    tyre_stiffness: float
    track_width: float
    speed: float
    frame_cog_height: float
    sprung_mass_mode: str
    tank_height: float  # height e of the tank bottom O above the roll axis, m (build_system)
    roll_centre_height: float  # height h_rc of the roll axis above the ground, m (lateral_input)
    unsprung_mass_height: float  # height h_w of the unsprung masses above the ground, m (lateral_input)

    @classmethod
    def from_config(cls, settings: Mapping[str, object] | None = None, /, **overrides: object) -> VehicleParameters:
        """The vehicle of `settings` (config ``halfcar.vehicle``, any key may be left out) and `overrides`.

        Every key neither gives is the schema's default (:func:`sloshride.config.from_block`); so
        ``from_config()`` is the paper's Table 7 vehicle and ``from_config(suspension_damping=0.0)`` the
        same vehicle undamped. An unknown key is a ``ValueError`` naming it and the known ones.
        """
        return config.from_block(cls, "halfcar.vehicle", settings, **overrides)

    def __post_init__(self) -> None:
        for name in ("sprung_mass", "sprung_roll_inertia", "unsprung_mass", "suspension_stiffness",
                     "tyre_stiffness", "track_width", "speed"):
            value = getattr(self, name)
            _require(np.isfinite(value) and value > 0, f"vehicle.{name}", value, "allowed: a finite number > 0")
        _require(np.isfinite(self.suspension_damping) and self.suspension_damping >= 0,
                 "vehicle.suspension_damping", self.suspension_damping, "allowed: a finite number >= 0")
        _require(np.isfinite(self.frame_cog_height), "vehicle.frame_cog_height", self.frame_cog_height,
                 "allowed: a finite height in m")
        for name in ("roll_centre_height", "unsprung_mass_height"):
            value = getattr(self, name)
            _require(np.isfinite(value) and value >= 0, f"vehicle.{name}", value,
                     "allowed: a finite height >= 0 m above the ground")
        _require(self.sprung_mass_mode in SPRUNG_MASS_MODES, "vehicle.sprung_mass_mode", self.sprung_mass_mode,
                 f"allowed: {', '.join(SPRUNG_MASS_MODES)}")

    def frame_mass(self, liquid: LiquidParameters) -> float:
        """Frame mass ``m_frame`` (paper's ``m_b2``), kg, for the liquid load `liquid`."""
        return self._frame_share("sprung_mass", "kg", liquid.liquid_mass, "liquid mass", liquid)

    def frame_roll_inertia(self, liquid: LiquidParameters) -> float:
        """Frame roll inertia about O, kg m^2, for the liquid load `liquid`."""
        return self._frame_share("sprung_roll_inertia", "kg m^2", liquid.rigid_roll_inertia,
                                 "liquid's rigid roll inertia", liquid)

    def _frame_share(self, name: str, unit: str, liquid_part: float, what: str, liquid: LiquidParameters) -> float:
        """`name` itself (frame_plus_liquid) or what the liquid leaves of it (total)."""
        value = getattr(self, name)
        if self.sprung_mass_mode == "frame_plus_liquid":
            return value
        rest = value - liquid_part
        if rest < 0:
            raise ValueError(f"vehicle.{name}={value!r} {unit} with sprung_mass_mode='total' is less than the "
                             f"{what} {liquid_part:.4g} {unit} at {liquid.describe()}; "
                             f"use sprung_mass_mode='frame_plus_liquid' or a larger {name.replace('_', ' ')}")
        return rest


@dataclass(frozen=True)
class LiquidParameters:
    """The liquid load: its rigid properties and its equivalent slosh model (one mode).

    Heights are above the tank bottom O, inertias about O. ``m0 + m1`` must
    equal the liquid mass. With the slosh off only `liquid_mass`,
    `rigid_roll_inertia` and `centroid_height` are used.

    Parameters
    ----------
    liquid_mass, rigid_roll_inertia, centroid_height : float
        ``m``, kg; roll inertia of the frozen liquid about O, kg m^2; height of its centroid, m.
    fixed_mass, fixed_height : float
        ``m0``, kg, and ``h0``, m.
    sloshing_mass, sloshing_height : float
        ``m1``, kg, in [0, m], and ``h1``, m.
    stiffness, damping : float
        ``k1``, N/m (> 0 when m1 > 0), and ``c1``, N s/m (>= 0).
    fill : float or None
        The fill fraction these values belong to; used in messages only.
    """

    liquid_mass: float
    rigid_roll_inertia: float
    centroid_height: float
    fixed_mass: float
    fixed_height: float
    sloshing_mass: float
    sloshing_height: float
    stiffness: float
    damping: float
    fill: float | None = None

    def __post_init__(self) -> None:
        where = f" ({self.describe()})"
        for name in ("liquid_mass", "rigid_roll_inertia", "sloshing_mass", "stiffness", "damping"):
            value = getattr(self, name)
            _require(np.isfinite(value) and value >= 0, f"liquid.{name}", value,
                     f"allowed: a finite number >= 0{where}")
        for name in ("centroid_height", "fixed_height", "sloshing_height"):
            value = getattr(self, name)
            _require(np.isfinite(value), f"liquid.{name}", value, f"allowed: a finite height in m{where}")
        m = self.liquid_mass
        _require(self.sloshing_mass <= m, "liquid.sloshing_mass", self.sloshing_mass,
                 f"allowed: 0 <= m1 <= liquid_mass = {m!r} kg{where}")
        _require(np.isfinite(self.fixed_mass) and abs(self.fixed_mass + self.sloshing_mass - m) <= 1e-9 * max(m, 1.0),
                 "liquid.fixed_mass",
                 self.fixed_mass, f"allowed: m0 = liquid_mass - m1 = {m - self.sloshing_mass!r} kg{where}")
        _require(self.sloshing_mass == 0 or self.stiffness > 0, "liquid.stiffness", self.stiffness,
                 f"allowed: k1 > 0 when the sloshing mass m1 = {self.sloshing_mass!r} kg > 0{where}")

    def describe(self) -> str:
        """Short label for messages, e.g. ``"fill 0.5"``."""
        return "fill unknown" if self.fill is None else f"fill {self.fill!r}"

    @classmethod
    def from_tank(cls, tank: Tank, fill: float, *, sloshing_mass: float = 0.0, sloshing_height: float = 0.0,
                  stiffness: float = 0.0, damping: float = 0.0, fixed_height: float | None = None
                  ) -> LiquidParameters:
        """Liquid of `tank` at `fill` with the given equivalent model; ``m0 = m - m1``.

        `fixed_height` defaults to the centroid height, which with ``m1 = 0``
        makes the equivalent model the rigid (frozen) liquid.
        """
        f = float(check_fill(fill))
        m = float(tank.liquid_mass(f))
        hc = float(tank.centroid_height(f))
        return cls(liquid_mass=m, rigid_roll_inertia=float(tank.rigid_roll_inertia(f)), centroid_height=hc,
                   fixed_mass=m - sloshing_mass, fixed_height=hc if fixed_height is None else fixed_height,
                   sloshing_mass=sloshing_mass, sloshing_height=sloshing_height, stiffness=stiffness,
                   damping=damping, fill=f)


@dataclass(frozen=True)
class HalfCarSystem:
    """Continuous linear model ``M q'' + C q' + K q = E u`` and its state space ``x' = A x + B u``.

    Build with :func:`build_system`. ``y = C_out x + D_out u`` gives the
    :data:`LINEAR_OUTPUTS`; ``active`` flags the degrees of freedom that move
    (the slosh coordinate is frozen when the slosh is off or ``m1 = 0``).
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    road_input: np.ndarray
    active: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c_out: np.ndarray
    d_out: np.ndarray
    static_tyre_load: np.ndarray
    slosh: bool
    gravity_roll_stiffness: bool
    g: float
    fixed_liquid_inertia: str
    vehicle: VehicleParameters = field(repr=False)
    liquid: LiquidParameters = field(repr=False)

    @property
    def lateral(self) -> bool:
        """True for the lateral half-car (inputs ``z_tL, z_tR, a_y``; ``build_system(..., lateral=True)``)."""
        return self.road_input.shape[1] == 3


def fixed_part_inertia(liquid: LiquidParameters, fixed_liquid_inertia: str) -> float:
    """Roll inertia ``J0`` about O of the equivalent model's fixed mass, kg m^2 (docs/model/halfcar.md).

    ``"proportional"``: ``J0 = (m0 / m) J`` (its mass share of the frozen
    liquid's inertia ``J``; 0 for an empty tank). ``"point_mass"``:
    ``J0 = m0 h0^2``, the fixed mass as a point at ``h0`` (Abramson/Dodge);
    with the circular-wall heights ``h0 = R`` this is ``m0 R^2``, what an
    inviscid liquid in a circular tank transmits (its moment about O is
    ``-R F_y``: the wall does not spin it).
    """
    _require(fixed_liquid_inertia in FIXED_LIQUID_INERTIAS, "halfcar.fixed_liquid_inertia", fixed_liquid_inertia,
             f"allowed: {', '.join(FIXED_LIQUID_INERTIAS)}")
    lq = liquid
    if fixed_liquid_inertia == "point_mass":
        return lq.fixed_mass * lq.fixed_height**2
    return lq.rigid_roll_inertia * lq.fixed_mass / lq.liquid_mass if lq.liquid_mass > 0 else 0.0


def build_system(vehicle: VehicleParameters, liquid: LiquidParameters, *, slosh: bool,
                 gravity_roll_stiffness: bool = True, g: float = GRAVITY,
                 fixed_liquid_inertia: str = DEFAULT_FIXED_LIQUID_INERTIA, lateral: bool = False) -> HalfCarSystem:
    """Assemble the linearised half-car with the liquid rigid (``slosh=False``) or sloshing.

    Slosh off: the liquid is rigid, mass ``m`` at ``h_c``, roll inertia
    ``J = liquid.rigid_roll_inertia``. Slosh on: a fixed part of mass ``m0``
    at ``h0`` with roll inertia ``J0`` about O (:func:`fixed_part_inertia` of
    `fixed_liquid_inertia`: ``(m0 / m) J`` or ``m0 h0^2``) plus the sloshing
    point mass ``m1`` at ``h1``. The body rolls about an axis ``e = vehicle.tank_height``
    below O: every liquid height becomes ``h + e`` and every liquid inertia
    about O moves to the axis by the parallel-axis theorem (:func:`_about_roll_axis`);
    the frame's mass, inertia and centre-of-mass height are taken as given
    (about the axis). With ``gravity_roll_stiffness=True`` the weight of every
    mass at height h above the axis gives ``-g sum(m h) theta`` (the
    ``kappa`` of the module docstring); with False and ``slosh=False`` the
    model is exactly the paper's Eqs. 16-21 with ``m_b = m_frame + m`` and
    ``I_b = I_frame + J``. The terms ``m1 g`` coupling ``y1`` and ``theta``
    are part of the slosh model and always kept.

    With ``lateral=True`` the system has a third input, the lateral acceleration ``a_y`` (m/s^2) of the
    vehicle: ``E`` gains the column :func:`lateral_input`, so ``u = (z_tL, z_tR, a_y)``; the first two
    columns (and the road-only model) are unchanged.
    """
    lq, e = liquid, vehicle.tank_height
    _require(np.isfinite(e), "vehicle.tank_height", e, "allowed: a finite height in m")
    m_frame = vehicle.frame_mass(liquid)
    i_frame = vehicle.frame_roll_inertia(replace(liquid, rigid_roll_inertia=_about_roll_axis(
        lq.rigid_roll_inertia, lq.liquid_mass, lq.centroid_height, e)))  # "total": the liquid's share about the axis
    j0 = fixed_part_inertia(lq, fixed_liquid_inertia)  # checks the option whatever `slosh` is
    if slosh:
        m0, m1, h1, k1, c1 = lq.fixed_mass, lq.sloshing_mass, lq.sloshing_height + e, lq.stiffness, lq.damping
        i_liquid = _about_roll_axis(j0, m0, lq.fixed_height, e)
        gravity_moment = m0 * (lq.fixed_height + e) + m1 * h1
    else:
        m0, m1, h1, k1, c1 = lq.liquid_mass, 0.0, 0.0, 0.0, 0.0
        i_liquid = _about_roll_axis(lq.rigid_roll_inertia, lq.liquid_mass, lq.centroid_height, e)
        gravity_moment = lq.liquid_mass * (lq.centroid_height + e)
    i_rigid = i_frame + i_liquid
    _require(i_rigid > 0, "roll inertia of the rigid sprung parts", i_rigid,
             f"allowed: > 0 kg m^2 (frame plus fixed liquid, {lq.describe()})")
    kappa = g * (m_frame * vehicle.frame_cog_height + gravity_moment) if gravity_roll_stiffness else 0.0
    m_b = m_frame + m0 + m1
    m_w, half = vehicle.unsprung_mass, vehicle.track_width / 2

    mass = np.diag([m_b, i_rigid + m1 * h1**2, m_w, m_w, m1])
    mass[1, 4] = mass[4, 1] = -m1 * h1
    # suspension deflection (extension) Z_side - Z_w = S q, rows left, right
    s = np.array([[1.0, -half, -1.0, 0.0, 0.0], [1.0, half, 0.0, -1.0, 0.0]])
    stiffness = vehicle.suspension_stiffness * s.T @ s
    damping = vehicle.suspension_damping * s.T @ s
    stiffness[[2, 3], [2, 3]] += vehicle.tyre_stiffness
    stiffness[1, 1] -= kappa
    stiffness[1, 4] = stiffness[4, 1] = m1 * g
    stiffness[4, 4] = k1
    damping[4, 4] = c1
    road_input = np.zeros((5, 2))
    road_input[2, 0] = road_input[3, 1] = vehicle.tyre_stiffness
    if lateral:
        raised = m_frame * vehicle.frame_cog_height + gravity_moment
        road_input = np.hstack([road_input, lateral_input(vehicle, raised_moment=raised, sprung_mass=m_b,
                                                          sloshing_mass=m1)[:, None]])

    active = np.array([True, True, True, True, slosh and m1 > 0])
    a, b = _state_space(mass, damping, stiffness, road_input, active)
    c_out, d_out = _output_matrices(a, b, vehicle)
    static = _static_equilibrium(stiffness, active, vehicle, m_b, g)
    return HalfCarSystem(mass=mass, damping=damping, stiffness=stiffness, road_input=road_input, active=active,
                         a=a, b=b, c_out=c_out, d_out=d_out, static_tyre_load=static["tyre_load"], slosh=slosh,
                         gravity_roll_stiffness=gravity_roll_stiffness, g=g, vehicle=vehicle, liquid=liquid,
                         fixed_liquid_inertia=fixed_liquid_inertia)


def lateral_input(vehicle: VehicleParameters, *, raised_moment: float, sprung_mass: float,
                  sloshing_mass: float) -> np.ndarray:
    """Generalised forces on ``q = (Z_b, theta, Z_wL, Z_wR, y1)`` per unit lateral acceleration ``a_y``, (5,).

    ``a_y`` > 0 accelerates the vehicle towards +y (a turn towards the right side); in the vehicle's frame
    every mass feels the inertial force ``-m a_y`` at its height (docs/model/rollover.md). With
    ``S = raised_moment = sum m h`` of the sprung masses above the roll axis P (``h1`` for the sloshing
    mass) the potential ``a_y sum m y`` gives ``Q_theta = S a_y`` and ``Q_y1 = -m1 a_y`` (the sloshing
    spring driven by the tank's lateral acceleration, as in the CFD excitation). The sprung mass's force
    ``m_b a_y`` passes the roll centre, at ``h_rc`` above the ground, and the unsprung masses' ``m_w a_y``
    act at ``h_w``: their moment ``M_u = a_y (m_b h_rc + 2 m_w h_w)`` goes straight to the tyres as the
    vertical pair ``Q_wL = -M_u / B``, ``Q_wR = +M_u / B`` (more load on the left, the outside of the turn).
    """
    moment = sprung_mass * vehicle.roll_centre_height + 2 * vehicle.unsprung_mass * vehicle.unsprung_mass_height
    pair = moment / vehicle.track_width
    return np.array([0.0, raised_moment, -pair, pair, -sloshing_mass])


def _about_roll_axis(inertia: float, mass: float, height: float, offset: float) -> float:
    """Roll inertia about the roll axis, `offset` below O, of a part with `inertia` about O and centroid `height`.

    Parallel-axis theorem (docs/model/halfcar.md, "Tank above the roll axis"):
    ``J_axis = J_O + 2 m h e + m e^2``.
    """
    return inertia + 2.0 * mass * height * offset + mass * offset**2


def _state_space(mass: np.ndarray, damping: np.ndarray, stiffness: np.ndarray, road_input: np.ndarray,
                 active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``A = [[0, I], [-M^-1 K, -M^-1 C]]``, ``B = [[0], [M^-1 E]]`` on the active DOFs; frozen rows zero."""
    n = mass.shape[0]
    idx = np.flatnonzero(active)
    sub = np.ix_(idx, idx)
    a, b = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, road_input.shape[1]))
    a[idx, n + idx] = 1.0
    solve = np.linalg.solve(mass[sub], np.hstack([stiffness[sub], damping[sub], road_input[idx]]))
    k = idx.size
    a[np.ix_(n + idx, idx)] = -solve[:, :k]
    a[np.ix_(n + idx, n + idx)] = -solve[:, k:2 * k]
    b[n + idx] = solve[:, 2 * k:]
    return a, b


def _output_matrices(a: np.ndarray, b: np.ndarray, vehicle: VehicleParameters) -> tuple[np.ndarray, np.ndarray]:
    """Rows of ``y = C x + D u`` for :data:`LINEAR_OUTPUTS`."""
    n = a.shape[0] // 2
    half, kt = vehicle.track_width / 2, vehicle.tyre_stiffness
    c, d = np.zeros((len(LINEAR_OUTPUTS), 2 * n)), np.zeros((len(LINEAR_OUTPUTS), b.shape[1]))
    rows = dict(zip(LINEAR_OUTPUTS, range(len(LINEAR_OUTPUTS))))
    c[rows["body_acceleration"]], d[rows["body_acceleration"]] = a[n], b[n]
    c[rows["roll_angle"], 1] = 1.0
    c[rows["roll_rate"], n + 1] = 1.0
    c[rows["roll_acceleration"]], d[rows["roll_acceleration"]] = a[n + 1], b[n + 1]
    # compression = Z_w - Z_side, Z_side = Z_b -/+ B theta / 2 (Eqs. 20-21)
    c[rows["suspension_deflection_left"], [0, 1, 2]] = [-1.0, half, 1.0]
    c[rows["suspension_deflection_right"], [0, 1, 3]] = [-1.0, -half, 1.0]
    c[rows["tyre_load_dynamic_left"], 2], d[rows["tyre_load_dynamic_left"], 0] = -kt, kt
    c[rows["tyre_load_dynamic_right"], 3], d[rows["tyre_load_dynamic_right"], 1] = -kt, kt
    c[rows["slosh_displacement"], 4] = 1.0
    return c, d


def contact_system(system: HalfCarSystem, contact: tuple[bool, bool]
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Affine state space of `system` with each tyre in contact or off the ground.

    The unilateral tyre carries ``F_t = max(0, F_s + k_t (z_t - Z_w))`` (``F_s``
    its static load, ``Z_w`` the wheel's deviation from equilibrium). While a
    tyre is off the ground its force is 0, so in the deviation coordinates its
    row loses ``k_t`` in K and E and gains the constant force ``-F_s`` that the
    static tyre load no longer balances::

        M q'' + C q' + K_c q = E_c u + f_c,   f_c = -F_s on the lifted wheel's row.

    The constant enters as a third input held at 1: ``x' = A x + B [u; 1]``,
    ``y = C_out x + D_out [u; 1]``; the lifted tyre's dynamic load output is
    ``-F_s`` (total load 0). With both tyres in contact this is `system`'s own
    ``(A, [B, 0], C_out, [D_out, 0])``.

    Parameters
    ----------
    contact : (bool, bool)
        Left and right tyre in contact.

    Returns
    -------
    a (10, 10), b (10, 3), c_out (p, 10), d_out (p, 3) with p = len(LINEAR_OUTPUTS).
    """
    stiffness, road_input = system.stiffness.copy(), system.road_input.copy()
    force = np.zeros(5)
    kt = system.vehicle.tyre_stiffness
    for side, touching in enumerate(contact):
        if not touching:
            stiffness[2 + side, 2 + side] -= kt
            road_input[2 + side, side] = 0.0
            force[2 + side] = -system.static_tyre_load[side]
    a, b = _state_space(system.mass, system.damping, stiffness, np.hstack([road_input, force[:, None]]),
                        system.active)
    c_out, d_out = _output_matrices(a, b, system.vehicle)
    for side, touching in enumerate(contact):
        if not touching:
            row = LINEAR_OUTPUTS.index(("tyre_load_dynamic_left", "tyre_load_dynamic_right")[side])
            c_out[row], d_out[row] = 0.0, 0.0
            d_out[row, -1] = -system.static_tyre_load[side]
    return a, b, c_out, d_out


def static_deflection(system: HalfCarSystem) -> dict[str, np.ndarray]:
    """Static equilibrium of `system` under gravity, from ``K q = Q_g``.

    ``Q_g`` is the sprung weight ``-m_b g`` on ``Z_b`` and the wheel weights
    ``-m_w g`` on ``Z_wL``, ``Z_wR``. Returns the compressions (m, positive)
    ``"suspension"`` and ``"tyre"`` and the ``"tyre_load"`` (N), each as
    (left, right), and the displacement ``"q"`` (m) from the unloaded springs.
    For the laterally centred body this is ``m_b g / (2 k_s)`` per suspension
    and ``(m_b / 2 + m_w) g / k_t`` per tyre.
    """
    return _static_equilibrium(system.stiffness, system.active, system.vehicle, float(system.mass[0, 0]), system.g)


def _static_equilibrium(stiffness: np.ndarray, active: np.ndarray, vehicle: VehicleParameters,
                        sprung_mass: float, g: float) -> dict[str, np.ndarray]:
    idx = np.flatnonzero(active)
    weight = -g * np.array([sprung_mass, 0.0, vehicle.unsprung_mass, vehicle.unsprung_mass, 0.0])
    q = np.zeros(5)
    q[idx] = np.linalg.solve(stiffness[np.ix_(idx, idx)], weight[idx])
    half = vehicle.track_width / 2
    suspension = q[[2, 3]] - (q[0] + np.array([-half, half]) * q[1])
    tyre = -q[[2, 3]]
    return {"q": q, "suspension": suspension, "tyre": tyre, "tyre_load": vehicle.tyre_stiffness * tyre}
