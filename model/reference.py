"""Reference trajectories from symbolic x_r(t), y_r(t) (docs/model.md, "Reference and tracking error").

Heading, velocities and their derivatives come from CasADi differentiating the
position in t, so a user-given trajectory gets exactly the same treatment as
the built-in ones.
"""

from __future__ import annotations

import math

import casadi as ca

__all__ = ["from_position", "line", "eight", "from_expressions", "build", "build_named", "LINE",
           "EIGHT"]

#: Spec section 6: straight line x_r = 1, y_r = 0.25 t.
LINE = {"x0": 1.0, "speed": 0.25, "heading": math.pi / 2}
#: Spec section 6: Gerono lemniscate of amplitude A [m] and rate Omega [rad/s].
EIGHT = {"amplitude": 5.0, "rate": 2 * math.pi / 60}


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
    return ca.Function(name, [t], [sample], ["t"], ["reference"])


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


_ALLOWED = {name: getattr(ca, name) for name in (
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
    "exp", "log", "sqrt", "fabs", "fmin", "fmax", "power")}
_ALLOWED.update(pi=math.pi, e=math.e)


def from_expressions(x_text: str, y_text: str,
                     name: str = "wmr_reference_expression") -> ca.Function:
    """Reference from user text such as ``"5*sin(0.1*t)"`` in the variable t.

    Only arithmetic, the functions in ``_ALLOWED`` and t are available.
    """
    t = ca.SX.sym("t")
    scope = dict(_ALLOWED, t=t)
    parts = []
    for label, text in (("reference.x", x_text), ("reference.y", y_text)):
        if "__" in text:
            raise ValueError(f"{label} = {text!r}: may not contain '__'")
        try:
            value = eval(compile(text, label, "eval"), {"__builtins__": {}}, scope)  # noqa: S307
        except Exception as error:  # any parse or name error is the user's to fix
            raise ValueError(f"{label} = {text!r}: not an expression in t: {error}") from None
        parts.append(ca.SX(value) + 0 * t)
    return from_position(name, t, *parts)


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

