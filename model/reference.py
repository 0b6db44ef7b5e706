"""Reference trajectories from symbolic x_r(t), y_r(t) (docs/model.md, "Reference and tracking error").

Heading, velocities and their derivatives come from CasADi differentiating the
position in t, so a user-given trajectory gets exactly the same treatment as
the built-in ones.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from .expression import parse
from .parameters import ConfigError

__all__ = ["from_position", "line", "eight", "from_expressions", "build", "build_named", "LINE",
           "EIGHT", "derivatives", "check_finite", "OUTPUTS", "GRID_POINTS", "heading_turns",
           "continuous_heading", "ContinuousHeading"]

#: The line scenario: straight line x_r = 1, y_r = 0.25 t (docs/model.md).
LINE = {"x0": 1.0, "speed": 0.25, "heading": math.pi / 2}
#: The eight scenario: Gerono lemniscate of amplitude A [m] and rate Omega [rad/s].
EIGHT = {"amplitude": 5.0, "rate": 2 * math.pi / 60}


#: Rows of the reference Function's output, in order.
OUTPUTS = ("x_r", "y_r", "theta_r", "v_r", "w_r", "dv_r/dt", "dw_r/dt")


def _derivative(expression: ca.SX, t: ca.SX) -> ca.SX:
    return ca.jacobian(expression, t)


def from_position(name: str, t: ca.SX, x_r: ca.SX, y_r: ca.SX) -> ca.Function:
    """Reference Function ``name(t) -> reference`` from x_r(t), y_r(t).

    theta_r = atan2(y_r', x_r'), v_r = |(x_r', y_r')|,
    w_r = (x_r' y_r'' - y_r' x_r'') / (x_r'^2 + y_r'^2), and d/dt of v_r, w_r.
    theta_r is returned in (-pi, pi]; the controller only uses it through the
    sine and cosine of theta_e, so its branch never changes the control.
    """
    dx, dy = _derivative(x_r, t), _derivative(y_r, t)
    ddx, ddy = _derivative(dx, t), _derivative(dy, t)
    speed_squared = dx**2 + dy**2
    v_r = ca.sqrt(speed_squared)
    w_r = (dx * ddy - dy * ddx) / speed_squared
    sample = ca.vertcat(x_r, y_r, ca.atan2(dy, dx), v_r, w_r,
                        _derivative(v_r, t), _derivative(w_r, t))
    # Dense: a straight line's second derivatives are structural zeros, and
    # the C of a sparse output leaves those entries of the caller's array unwritten.
    return ca.Function(name, [t], [ca.densify(sample)], ["t"], ["reference"])


def line(name: str = "wmr_reference_line") -> ca.Function:
    """Straight line of docs/model.md, given directly (theta_r, v_r, w_r constant)."""
    t = ca.SX.sym("t")
    sample = ca.vertcat(LINE["x0"] + 0 * t, LINE["speed"] * t, LINE["heading"],
                        LINE["speed"], 0, 0, 0)
    return ca.Function(name, [t], [sample], ["t"], ["reference"])


def eight(name: str = "wmr_reference_eight") -> ca.Function:
    """Gerono lemniscate x_r = A sin(W t), y_r = A sin(W t) cos(W t) (docs/model.md)."""
    t = ca.SX.sym("t")
    phase = EIGHT["rate"] * t
    amplitude = EIGHT["amplitude"]
    return from_position(name, t, amplitude * ca.sin(phase),
                         amplitude * ca.sin(phase) * ca.cos(phase))


def from_expressions(x_text: str, y_text: str,
                     name: str = "wmr_reference_expression") -> ca.Function:
    """Reference from user text such as ``"5*sin(0.1*t)"`` in the variable t [s].

    The texts are parsed by :func:`model.expression.parse` (a whitelist
    grammar, never executed); a text outside it raises
    :class:`model.expression.ExpressionError` naming the key and the column.
    """
    t = ca.SX.sym("t")
    return from_position(name, t, parse(x_text, "reference.x", t),
                         parse(y_text, "reference.y", t))


def derivatives(x_text: str, y_text: str, order: int = 3) -> ca.Function:
    """``f(t) -> (x_r, x_r', ..., y_r, y_r', ...)``, derivatives up to ``order``."""
    t = ca.SX.sym("t")
    rows = []
    for key, text in (("reference.x", x_text), ("reference.y", y_text)):
        value = parse(text, key, t)
        for _ in range(order + 1):
            rows.append(value)
            value = _derivative(value, t)
    return ca.Function("wmr_reference_derivatives", [t], [ca.vertcat(*rows)])


#: Most points of the finiteness grid of :func:`check_finite`.
GRID_POINTS = 20001
_CHECKED_NAMES = [f"d^{order}{axis}/dt^{order}" if order else axis
                  for axis in ("x_r", "y_r") for order in range(4)]


def check_finite(x_text: str, y_text: str, duration: float,
                 points: int = GRID_POINTS) -> None:
    """Raise ConfigError unless the reference is finite on a grid over [0, duration].

    Checked: x_r, y_r and their first three derivatives, and every output of
    the reference Function (theta_r, v_r, w_r and the rates of v_r, w_r, which
    divide by the speed), at ``points`` evenly spaced times including both
    ends [s]; the outputs also within the controller's input limits, and x_r,
    y_r continuous.  The message names the quantity and the first time it fails.
    """
    times = np.linspace(0.0, float(duration), int(points))
    checks = [(derivatives(x_text, y_text), _CHECKED_NAMES),
              (from_expressions(x_text, y_text), list(OUTPUTS))]
    with np.errstate(all="ignore"):
        for function, labels in checks:
            values = np.asarray(function.map(times.size)(times.reshape(1, -1)))
            bad = ~np.isfinite(values)
            if bad.any():
                column = int(np.argmax(bad.any(axis=0)))
                row = int(np.argmax(bad[:, column]))
                raise _refused(
                    x_text, y_text, f"{labels[row]} is "
                    f"{values[row, column]} at t = {times[column]:.9g} s; the reference, its "
                    f"first three derivatives and its rates (speed nonzero) must be finite "
                    f"on [0, {duration:g}] s")
            if function.name() == "wmr_reference_derivatives":
                _check_continuous(values, times, x_text, y_text)
            else:
                _check_guard(values, times, x_text, y_text)


def _refused(x_text: str, y_text: str, why: str) -> ConfigError:
    """The refusal of a reference: both texts, then ``why``."""
    return ConfigError(f"reference.x = {x_text!r}, reference.y = {y_text!r}: {why}")


def _refuse_first(flags: np.ndarray, x_text: str, y_text: str, why) -> None:
    """The refusal ``why(index)`` of a reference at the first sample ``flags`` marks, if any."""
    if flags.any():
        raise _refused(x_text, y_text, why(int(np.argmax(flags))))


def _check_guard(values: np.ndarray, times: np.ndarray, x_text: str, y_text: str) -> None:
    """ConfigError where a reference output leaves what the generated controller
    step accepts (its guard, :data:`model.limits.INPUT_LIMITS`): there the step
    would refuse every sample and the run would stop as if the plant diverged."""
    from .limits import ELEMENT_NAMES, INPUT_LIMITS

    for row, (name, (low, high, low_open)) in enumerate(zip(ELEMENT_NAMES["reference"],
                                                           INPUT_LIMITS["reference"])):
        value = values[row]
        outside = ((value <= low) if low_open else (value < low)) | (value > high)
        _refuse_first(outside, x_text, y_text, lambda column: (
            f"{name} is {value[column]:.6g} at t = {times[column]:.9g} s; the controller "
            f"accepts {name} in {'(' if low_open else '['}{low:g}, {high:g}] (its input "
            "limits), so the reference must stay inside them"))


def _check_continuous(values: np.ndarray, times: np.ndarray, x_text: str, y_text: str) -> None:
    """ConfigError where x_r or y_r moves between grid points by more than its
    derivatives allow (Taylor's bound, doubled): a jump such as the 2 pi of
    atan2(sin(3*t), cos(3*t)), whose symbolic derivative is smooth."""
    if times.size < 2:
        return
    step = times[1] - times[0]
    for axis, base in (("x_r", 0), ("y_r", 4)):
        value = values[base]
        allowed = sum(np.maximum(np.abs(values[base + order][:-1]),
                                 np.abs(values[base + order][1:])) * step ** order
                      for order in (1, 2, 3))
        moved = np.abs(np.diff(value))
        jumps = moved > 2.0 * allowed + 1e-9 * (1.0 + np.abs(value[:-1]))
        _refuse_first(jumps, x_text, y_text, lambda index: (
            f"{axis} jumps by {value[index + 1] - value[index]:.6g} m between "
            f"t = {times[index]:.9g} and {times[index + 1]:.9g} s, more than its derivatives "
            "allow; a reference must be continuous (a wrapped angle such as "
            "atan2(sin(w*t), cos(w*t)) is not)"))


def build(config) -> ca.Function:
    """The reference Function a :class:`model.parameters.Config` asks for."""
    return build_named(config.scenario.trajectory, config.reference.x, config.reference.y)


def build_named(trajectory: str, x_text: str = "", y_text: str = "") -> ca.Function:
    """``line``, ``eight``, or ``expression`` from the texts of x_r(t), y_r(t)."""
    if trajectory == "line":
        return line()
    if trajectory == "eight":
        return eight()
    return from_expressions(x_text, y_text)


def heading_turns(steps: np.ndarray) -> np.ndarray:
    """The whole turn that undoes each branch change of theta_r between samples [rad].

    The reference gives theta_r = atan2(y_r', x_r') in (-pi, pi] (the law
    needs only its sine and cosine); a step of more than pi between samples
    is a branch change: -2 pi for a jump up, +2 pi for a jump down, else 0.
    sim/c/run.c applies the same rule, so every simulator writes the same bits.
    """
    return np.where(steps > np.pi, -2 * np.pi, np.where(steps < -np.pi, 2 * np.pi, 0.0))


def continuous_heading(raw: np.ndarray) -> np.ndarray:
    """theta_r made continuous over a whole run, as the CSV columns state [rad]."""
    return raw + np.concatenate([[0.0], np.cumsum(heading_turns(np.diff(raw)))])


class ContinuousHeading:
    """:func:`continuous_heading` over consecutive chunks of one run, the same
    bits as on the whole run, so a streamed run never holds its whole column.

    ``turns(steps)``: the correction of each step between samples [rad]
    (:func:`heading_turns` by default).
    """

    def __init__(self, turns=heading_turns):
        self._turns = turns
        self.last, self.total = None, 0.0

    def __call__(self, raw: np.ndarray) -> np.ndarray:
        joined = raw if self.last is None else np.concatenate([[self.last], raw])
        jumps = self._turns(np.diff(joined))
        if self.last is None:
            jumps = np.concatenate([[0.0], jumps])
        # Sequential sums continued from the previous chunk (cumsum adds in order).
        totals = np.cumsum(np.concatenate([[self.total], jumps]))[1:]
        self.last, self.total = float(raw[-1]), float(totals[-1])
        return raw + totals
