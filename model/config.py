"""TOML scenario files (spec section 8): presets, loading, validation.

Every key is optional; the preset fills the rest.  An unknown key, a wrong
type or a value out of range raises :class:`model.parameters.ConfigError`
naming the dotted key and the allowed range.  Nothing here writes files.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .parameters import (CONTROLLERS, TRAJECTORIES, Adaptive, Config, ConfigError,
                         Kinematic, Motor, Plant, Reference, Robot, Safety, Scenario,
                         Simulation, Sliding)

__all__ = ["PRESETS", "SCENARIOS", "load", "from_mapping", "from_toml", "scenario"]


@dataclass(frozen=True)
class Field:
    """How one key is checked: its kind and the allowed interval."""

    kind: str                   # "real", "bool", "text", "choice", "pair", "triple"
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False      # True: value must be > low, else >= low
    choices: tuple[str, ...] = ()
    unit: str = ""

    def describe(self) -> str:
        if self.kind == "bool":
            return "true or false"
        if self.kind == "text":
            return "a string"
        if self.kind == "choice":
            return "one of " + ", ".join(f'"{c}"' for c in self.choices)
        low = "(" if self.low_open else "["
        interval = f"{low}{self.low:g}, {self.high:g}]".replace("inf]", "inf)")
        count = {"pair": "2 numbers each in ", "triple": "3 numbers each in "}.get(self.kind, "a number in ")
        return count + interval + (f" {self.unit}" if self.unit else "")

    def check(self, key: str, value: Any) -> Any:
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise ConfigError(f"{key} = {value!r}: must be {self.describe()}")
            return value
        if self.kind in ("text", "choice"):
            if not isinstance(value, str) or (self.kind == "choice" and value not in self.choices):
                raise ConfigError(f"{key} = {value!r}: must be {self.describe()}")
            return value
        if self.kind in ("pair", "triple"):
            size = 2 if self.kind == "pair" else 3
            if not isinstance(value, (list, tuple)) or len(value) != size:
                raise ConfigError(f"{key} = {value!r}: must be {self.describe()}")
            return tuple(self._number(key, item) for item in value)
        return self._number(key, value)

    def _number(self, key: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key} = {value!r}: must be {self.describe()}")
        value = float(value)
        too_low = value <= self.low if self.low_open else value < self.low
        if not math.isfinite(value) or too_low or value > self.high:
            raise ConfigError(f"{key} = {value!r}: must be {self.describe()}")
        return value


POSITIVE = dict(low=0.0, low_open=True)
NONNEGATIVE = dict(low=0.0)

#: section -> (dataclass, key -> Field).  The public contract of spec section 8
#: plus documented extensions; keys are never renamed.
SCHEMA: dict[str, tuple[type, dict[str, Field]]] = {
    "robot": (Robot, {
        "mass": Field("real", **POSITIVE, high=1e4, unit="kg"),
        "inertia": Field("real", **POSITIVE, high=1e4, unit="kg m^2"),
        "wheel_separation": Field("real", **POSITIVE, high=100.0, unit="m"),
        "wheel_radius": Field("real", **POSITIVE, high=10.0, unit="m"),
    }),
    "motor": (Motor, {
        "armature_resistance": Field("real", **POSITIVE, high=1e4, unit="ohm"),
        "torque_constant": Field("real", **POSITIVE, high=1e3, unit="N m/A"),
        "back_emf_constant": Field("real", **NONNEGATIVE, high=1e3, unit="V s/rad"),
        "gear_ratio": Field("real", **POSITIVE, high=1e5),
        "voltage_limit": Field("real", **NONNEGATIVE, high=1e4, unit="V (0 = no saturation)"),
    }),
    "kinematic": (Kinematic, {
        "k1": Field("real", **POSITIVE, high=1e4, unit="1/s"),
        "k2": Field("real", **POSITIVE, high=1e4, unit="1/m^2"),
        "k3": Field("real", **POSITIVE, high=1e4, unit="1/m"),
    }),
    "sliding": (Sliding, {
        "beta": Field("real", **POSITIVE, high=1e4, unit="1/s"),
        "epsilon": Field("real", **POSITIVE, high=1e4),
        "switching_gain": Field("pair", **POSITIVE, high=1e6),
    }),
    "adaptive": (Adaptive, {
        "rho": Field("pair", **POSITIVE, high=1e8),
        "gamma0": Field("pair", **NONNEGATIVE, high=1e6),
        "gamma_max": Field("pair", **NONNEGATIVE, high=1e6, unit="(0 = unbounded)"),
    }),
    "safety": (Safety, {
        "anti_windup": Field("bool"),
        "integral_limit": Field("pair", **NONNEGATIVE, high=1e6, unit="(0 = unbounded)"),
    }),
    "plant": (Plant, {
        "mass_scale": Field("real", **POSITIVE, high=100.0),
        "inertia_scale": Field("real", **POSITIVE, high=100.0),
    }),
    "reference": (Reference, {
        "x": Field("text"),
        "y": Field("text"),
    }),
    "scenario": (Scenario, {
        "trajectory": Field("choice", choices=TRAJECTORIES),
        "controller": Field("choice", choices=CONTROLLERS),
        "duration": Field("real", **POSITIVE, high=1e6, unit="s"),
        "q0": Field("triple", low=-1e6, high=1e6, unit="m, m, rad"),
        "disturbance": Field("bool"),
        "payload": Field("bool"),
        "disturbance_amplitude": Field("real", **NONNEGATIVE, high=1e4),
        "disturbance_frequency": Field("real", **NONNEGATIVE, high=1e4, unit="rad/s"),
        "payload_time": Field("real", **NONNEGATIVE, high=1e6, unit="s"),
        "payload_factor": Field("real", low=-0.9, high=10.0),
    }),
    "sim": (Simulation, {
        "dt": Field("real", **POSITIVE, high=0.1, unit="s"),
        "control_rate": Field("real", **NONNEGATIVE, high=1e6, unit="Hz (0 = continuous)"),
    }),
}

#: Section 6 of the spec.  Gains are the project's choice (README, "Gains").
_GAINS = {
    "kinematic": {"k1": 1.0, "k2": 5.0, "k3": 2.0},
    "sliding": {"beta": 5.0, "epsilon": 0.05, "switching_gain": [1.0, 1.0]},
    "adaptive": {"rho": [50.0, 50.0], "gamma0": [0.0, 0.0]},
}


def _with_gains(sections: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """The preset's own keys merged over the default gains, key by key."""
    merged = {section: dict(values) for section, values in _GAINS.items()}
    for section, values in sections.items():
        merged.setdefault(section, {}).update(values)
    return merged


PRESETS: dict[str, dict[str, dict[str, Any]]] = {
    "paper": _with_gains({
        "robot": {"mass": 5.0, "inertia": 2.5, "wheel_separation": 0.06, "wheel_radius": 0.15},
        "motor": {"voltage_limit": 0.0},
        "adaptive": {"gamma_max": [0.0, 0.0]},
        "safety": {"anti_windup": False, "integral_limit": [0.0, 0.0]},
    }),
    "realistic": _with_gains({
        "robot": {"mass": 5.0, "inertia": 2.5, "wheel_separation": 0.30, "wheel_radius": 0.03},
        "motor": {"armature_resistance": 2.18, "torque_constant": 0.0116,
                  "back_emf_constant": 0.0116, "gear_ratio": 30.0, "voltage_limit": 12.0},
        "adaptive": {"gamma_max": [50.0, 50.0]},
        "safety": {"anti_windup": True, "integral_limit": [2.0, 2.0]},
    }),
}

#: Per-trajectory defaults the user did not set (spec section 6).
_TRAJECTORY_DEFAULTS = {
    "line": {"duration": 20.0, "q0": (0.0, 0.0, 0.0)},
    "eight": {"duration": 60.0, "q0": (-5.0, -1.0, 0.0)},
    "expression": {"duration": 20.0, "q0": (0.0, 0.0, 0.0)},
}

#: Named scenarios of the CLI (``--scenario NAME``).
SCENARIOS: dict[str, dict[str, dict[str, Any]]] = {
    "line": {"scenario": {"trajectory": "line"}},
    "eight": {"scenario": {"trajectory": "eight"}},
    "payload": {"scenario": {"trajectory": "eight", "payload": True}},
    "line-undisturbed": {"scenario": {"trajectory": "line", "disturbance": False}},
    "eight-undisturbed": {"scenario": {"trajectory": "eight", "disturbance": False}},
    "eight-realistic": {"preset": "realistic", "scenario": {"trajectory": "eight"}},
}


def from_mapping(data: dict[str, Any]) -> Config:
    """Validate a parsed TOML mapping and fill it from its preset."""
    if not isinstance(data, dict):
        raise ConfigError("the configuration must be a TOML table")
    preset_name = data.get("preset", "paper")
    if not isinstance(preset_name, str) or preset_name not in PRESETS:
        raise ConfigError(f"preset = {preset_name!r}: must be one of "
                          + ", ".join(f'"{p}"' for p in PRESETS))
    for key in data:
        if key != "preset" and key not in SCHEMA:
            raise ConfigError(f"{key}: unknown section; allowed: preset, " + ", ".join(SCHEMA))
    config = Config(preset=preset_name)
    user_scenario = data.get("scenario", {}) if isinstance(data.get("scenario"), dict) else {}
    for section, (section_type, keys) in SCHEMA.items():
        values = dict(PRESETS[preset_name].get(section, {}))
        given = data.get(section, {})
        if not isinstance(given, dict):
            raise ConfigError(f"{section}: must be a table [{section}]")
        for key, value in given.items():
            if key not in keys:
                raise ConfigError(f"{section}.{key}: unknown key; allowed: " + ", ".join(keys))
            values[key] = value
        checked = {key: keys[key].check(f"{section}.{key}", value) for key, value in values.items()}
        if section == "scenario":
            trajectory = checked.get("trajectory", Scenario.trajectory)
            for key, default in _TRAJECTORY_DEFAULTS[trajectory].items():
                if key not in user_scenario:
                    checked[key] = default
        config = replace(config, **{section: replace(section_type(), **checked)})
    _check_consistency(config)
    return config


def _check_consistency(config: Config) -> None:
    """Checks that involve more than one key."""
    sim = config.sim
    if sim.control_rate > 0:
        ratio = (1.0 / sim.control_rate) / sim.dt
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise ConfigError(
                f"sim.control_rate = {sim.control_rate:g}: the period 1/control_rate must be a "
                f"whole multiple (>= 1) of sim.dt = {sim.dt:g} s")
    if config.scenario.duration < sim.dt:
        raise ConfigError(f"scenario.duration = {config.scenario.duration:g}: must be >= sim.dt")
    samples = config.scenario.duration / config.sample_period
    if abs(samples - round(samples)) > 1e-9 * max(1.0, samples):
        raise ConfigError(
            f"scenario.duration = {config.scenario.duration:g}: must be a whole number of "
            f"sample periods ({config.sample_period:g} s), or the run would end early")
    if config.scenario.trajectory == "expression":
        from .reference import check_finite
        check_finite(config.reference.x, config.reference.y, config.scenario.duration)


def from_toml(text: str, source: str = "<string>") -> Config:
    """Parse TOML text; a syntax error names the source and line."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{source}: not valid TOML: {error}") from None
    return from_mapping(data)


def load(path: str | Path) -> Config:
    """Read and validate a TOML scenario file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise ConfigError(f"{path}: cannot read: {error}") from None
    return from_toml(text, str(path))


def scenario(name: str, controller: str | None = None, preset: str | None = None) -> Config:
    """A named scenario of :data:`SCENARIOS`, optionally for one controller."""
    if name not in SCENARIOS:
        raise ConfigError(f"scenario {name!r}: must be one of " + ", ".join(SCENARIOS))
    data = {section: dict(values) if isinstance(values, dict) else values
            for section, values in SCENARIOS[name].items()}
    if controller is not None:
        data.setdefault("scenario", {})["controller"] = controller
    if preset is not None:
        data["preset"] = preset
    return from_mapping(data)
