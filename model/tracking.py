"""Tracking error (5) and its dynamics (6), derived by the chain rule."""

from __future__ import annotations

import casadi as ca

from . import dynamics, names
from .symbols import vector

__all__ = ["tracking_error", "error_dynamics", "error_dynamics_closed_form", "wrap_angle"]


def wrap_angle(angle):
    """Angle wrapped to (-pi, pi] [rad]: angle + 2 pi floor((pi - angle) / (2 pi)),
    then one turn back where the rounding of the quotient left it above pi or
    at or below -pi (pi: the nearest value of the precision).

    An angle inside (-pi, pi], but for a few ulps next to -pi, comes back as
    itself (the floor is 0); no trigonometric call, so the float step wraps
    with a floor and two comparisons.
    """
    turned = angle + 2 * ca.pi * ca.floor((ca.pi - angle) * (1 / (2 * ca.pi)))
    turned = ca.if_else(turned > ca.pi, turned - 2 * ca.pi, turned)
    return ca.if_else(turned <= -ca.pi, turned + 2 * ca.pi, turned)


def tracking_error(pose: ca.SX, reference_pose: ca.SX) -> ca.SX:
    """q_e = Rot(-theta) (q_r - q), eq. (5); theta_e is not wrapped here."""
    theta = pose[2]
    difference = reference_pose - pose
    cos_t, sin_t = ca.cos(theta), ca.sin(theta)
    return ca.vertcat(cos_t * difference[0] + sin_t * difference[1],
                      -sin_t * difference[0] + cos_t * difference[1],
                      difference[2])


def error_dynamics(pose, velocity, reference_pose, reference_velocity) -> ca.SX:
    """q_e_dot by the chain rule through (5), with q_dot = S(theta) p (2) and
    q_r_dot = S(theta_r) p_r (4).  Equal to :func:`error_dynamics_closed_form`
    (tested); expressed in q, q_r, p, p_r."""
    pose_symbol = vector("q", names.POSE)
    reference_symbol = vector("q_r", names.POSE)
    error = tracking_error(pose_symbol, reference_symbol)
    rate = ca.jtimes(error, pose_symbol, dynamics.kinematics(pose_symbol[2], velocity)) \
        + ca.jtimes(error, reference_symbol,
                    dynamics.kinematics(reference_symbol[2], reference_velocity))
    return ca.substitute([rate], [pose_symbol, reference_symbol], [pose, reference_pose])[0]


def error_dynamics_closed_form(error, velocity, reference_velocity) -> ca.SX:
    """Closed form of (6): x_e' = w y_e - v + v_r cos(theta_e), y_e' = -w x_e + v_r sin(theta_e),
    theta_e' = w_r - w."""
    v, w = velocity[0], velocity[1]
    v_r, w_r = reference_velocity[0], reference_velocity[1]
    return ca.vertcat(w * error[1] - v + v_r * ca.cos(error[2]),
                      -w * error[0] + v_r * ca.sin(error[2]),
                      w_r - w)
