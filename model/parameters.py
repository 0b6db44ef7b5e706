"""Validated parameter sets of the robot, motor, gains and scenario.

A :class:`Config` is what a TOML scenario file (spec section 8) or a preset
describes.  It flattens into the two parameter vectors whose orders are fixed
by :data:`model.names.CONTROLLER_PARAMETERS` and
:data:`model.names.PLANT_PARAMETERS`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from wmr_asmc.util.errors import InputError

from . import names

__all__ = [
    "ConfigError",
    "Robot",
    "Motor",
    "Kinematic",
    "Sliding",
    "Adaptive",
    "Safety",
    "Plant",
    "Scenario",
    "Simulation",
    "Reference",
    "Config",
    "TRAJECTORIES",
    "CONTROLLERS",
]

TRAJECTORIES = ("line", "eight", "expression")
CONTROLLERS = ("smc", "asmc")


class ConfigError(InputError):
    """A configuration value is missing, of the wrong type or out of range.

    The message always names the dotted key (``robot.mass``) and the allowed
    range, so a user can fix the file without reading the code.
    """


@dataclass(frozen=True)
class Robot:
    """Nominal robot, eq. (8)-(11); the controller's E is built from it."""

    mass: float = 5.0               #: m [kg]
    inertia: float = 2.5            #: I [kg m^2]
    wheel_separation: float = 0.06  #: 2R [m]
    wheel_radius: float = 0.15      #: r [m]


@dataclass(frozen=True)
class Motor:
    """DC gearmotor of each wheel, eq. (43)-(50)."""

    armature_resistance: float = 2.18  #: R_a [ohm]
    torque_constant: float = 0.0116    #: k_t [N m/A]
    back_emf_constant: float = 0.0116  #: k_b [V s/rad]
    gear_ratio: float = 30.0           #: N [-]
    voltage_limit: float = 0.0         #: V_max [V]; 0 = no saturation


@dataclass(frozen=True)
class Kinematic:
    """Kinematic controller gains, eq. (7)."""

    k1: float = 1.0  #: [1/s]
    k2: float = 5.0  #: [1/m^2]
    k3: float = 2.0  #: [1/m]


@dataclass(frozen=True)
class Sliding:
    """PI sliding surface (14), boundary layer (29), SMC gain (28)."""

    beta: float = 5.0                               #: [1/s]
    epsilon: float = 0.05                           #: [m/s, rad/s]
    switching_gain: tuple[float, float] = (1.0, 1.0)  #: K [m/s^2, rad/s^2]


@dataclass(frozen=True)
class Adaptive:
    """Adaptive switching gain, eq. (30), (42)."""

    rho: tuple[float, float] = (50.0, 50.0)     #: [1/s^2] (Gamma_hat' = rho s sat(s))
    gamma0: tuple[float, float] = (0.0, 0.0)    #: Gamma_hat(0)
    gamma_max: tuple[float, float] = (0.0, 0.0)  #: bound; 0 = unbounded


@dataclass(frozen=True)
class Safety:
    """What a real robot needs and the paper omits (all off = paper law)."""

    anti_windup: bool = False                        #: freeze integrators in saturation
    integral_limit: tuple[float, float] = (0.0, 0.0)  #: |integral| bound; 0 = unbounded


@dataclass(frozen=True)
class Plant:
    """The true world, as far as it differs from the nominal model."""

    mass_scale: float = 1.0     #: true m / nominal m
    inertia_scale: float = 1.0  #: true I / nominal I


@dataclass(frozen=True)
class Reference:
    """User-given reference x_r(t), y_r(t) for ``trajectory = "expression"``."""

    x: str = "t"    #: x_r(t) [m], CasADi expression in t
    y: str = "0*t"  #: y_r(t) [m], CasADi expression in t


@dataclass(frozen=True)
class Scenario:
    """Which run: trajectory, controller, duration, start, perturbations."""

    trajectory: str = "eight"
    controller: str = "asmc"
    duration: float = 60.0                       #: [s]
    q0: tuple[float, float, float] = (-5.0, -1.0, 0.0)  #: [m, m, rad]
    disturbance: bool = True                     #: tau_d on
    payload: bool = False                        #: +payload_factor m and I from payload_time
    disturbance_amplitude: float = 0.5           #: [m/s^2, rad/s^2]
    disturbance_frequency: float = 1.0           #: [rad/s]
    payload_time: float = 10.0                   #: [s]
    payload_factor: float = 0.5                  #: [-]


@dataclass(frozen=True)
class Simulation:
    """Integration settings."""

    dt: float = 0.001          #: plant RK4 step [s]
    control_rate: float = 0.0  #: [Hz]; 0 = continuous-time controller


@dataclass(frozen=True)
class Config:
    """Everything one run needs; build it with :func:`model.config.load`."""

    preset: str = "paper"
    robot: Robot = field(default_factory=Robot)
    motor: Motor = field(default_factory=Motor)
    kinematic: Kinematic = field(default_factory=Kinematic)
    sliding: Sliding = field(default_factory=Sliding)
    adaptive: Adaptive = field(default_factory=Adaptive)
    safety: Safety = field(default_factory=Safety)
    plant: Plant = field(default_factory=Plant)
    reference: Reference = field(default_factory=Reference)
    scenario: Scenario = field(default_factory=Scenario)
    sim: Simulation = field(default_factory=Simulation)

    # -- derived values -------------------------------------------------
    @property
    def sample_period(self) -> float:
        """Controller period T_s [s]; the plant step in continuous mode."""
        rate = self.sim.control_rate
        return 1.0 / rate if rate > 0 else self.sim.dt

    @property
    def steps_per_sample(self) -> int:
        """Plant RK4 steps per controller sample (1 in continuous mode)."""
        return max(1, round(self.sample_period / self.sim.dt))

    def controller_vector(self) -> list[float]:
        """Values in the order of :data:`model.names.CONTROLLER_PARAMETERS`."""
        r, mo, k, s, a, sa = (self.robot, self.motor, self.kinematic,
                              self.sliding, self.adaptive, self.safety)
        values = {
            "mass": r.mass, "inertia": r.inertia,
            "wheel_separation": r.wheel_separation, "wheel_radius": r.wheel_radius,
            "armature_resistance": mo.armature_resistance,
            "torque_constant": mo.torque_constant,
            "back_emf_constant": mo.back_emf_constant,
            "gear_ratio": mo.gear_ratio, "voltage_limit": mo.voltage_limit,
            "k1": k.k1, "k2": k.k2, "k3": k.k3,
            "beta": s.beta, "epsilon": s.epsilon,
            "switching_gain_1": s.switching_gain[0],
            "switching_gain_2": s.switching_gain[1],
            "rho_1": a.rho[0], "rho_2": a.rho[1],
            "gamma_max_1": a.gamma_max[0], "gamma_max_2": a.gamma_max[1],
            "integral_limit_1": sa.integral_limit[0],
            "integral_limit_2": sa.integral_limit[1],
            "anti_windup": 1.0 if sa.anti_windup else 0.0,
            "sample_period": self.sample_period,
        }
        return [float(values[n]) for n in names.CONTROLLER_PARAMETERS]

    def plant_vector(self) -> list[float]:
        """Values in the order of :data:`model.names.PLANT_PARAMETERS`."""
        r, mo, sc = self.robot, self.motor, self.scenario
        values = {
            "mass": r.mass * self.plant.mass_scale,
            "inertia": r.inertia * self.plant.inertia_scale,
            "wheel_separation": r.wheel_separation, "wheel_radius": r.wheel_radius,
            "armature_resistance": mo.armature_resistance,
            "torque_constant": mo.torque_constant,
            "back_emf_constant": mo.back_emf_constant, "gear_ratio": mo.gear_ratio,
            "disturbance_amplitude": sc.disturbance_amplitude if sc.disturbance else 0.0,
            "disturbance_frequency": sc.disturbance_frequency,
            "payload_time": sc.payload_time,
            "payload_factor": sc.payload_factor if sc.payload else 0.0,
        }
        return [float(values[n]) for n in names.PLANT_PARAMETERS]

    def initial_controller_state(self) -> list[float]:
        """z(0) in the order of :data:`model.names.CONTROLLER_STATE`."""
        gamma0 = (self.adaptive.gamma0 if self.scenario.controller == "asmc"
                  else self.sliding.switching_gain)
        return [0.0, 0.0, float(gamma0[0]), float(gamma0[1])]

    def with_values(self, **sections) -> "Config":
        """A copy with whole sections or fields replaced, e.g.
        ``cfg.with_values(scenario={"controller": "smc"})``."""
        updates = {}
        for section, values in sections.items():
            current = getattr(self, section)
            updates[section] = replace(current, **values) if isinstance(values, dict) else values
        return replace(self, **updates)


def section_fields(section_type) -> dict[str, object]:
    """Field name -> default of one section dataclass."""
    return {f.name: f.default for f in fields(section_type)}


def is_finite(value: float) -> bool:
    return isinstance(value, (int, float)) and math.isfinite(value)
