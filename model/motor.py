"""DC gearmotor per wheel, eq. (43)-(50), with the driver's voltage limit."""

from __future__ import annotations

import casadi as ca

__all__ = ["voltage_from_torque", "torque_from_voltage", "effective_limit", "saturate_voltage"]


def voltage_from_torque(torque, wheel_speed, armature_resistance, torque_constant,
                        back_emf_constant, gear_ratio):
    """Inverse model (48): V = R_a/(N k_t) tau_w + k_b N omega_w [V]."""
    return (armature_resistance / (gear_ratio * torque_constant)) * torque \
        + back_emf_constant * gear_ratio * wheel_speed


def torque_from_voltage(voltage, wheel_speed, armature_resistance, torque_constant,
                        back_emf_constant, gear_ratio):
    """Forward model: tau_w = (N k_t / R_a)(V - k_b N omega_w) [N m]."""
    return (gear_ratio * torque_constant / armature_resistance) \
        * (voltage - back_emf_constant * gear_ratio * wheel_speed)


def effective_limit(bound):
    """A bound where 0 means none: the bound itself, or +inf.

    Clipping to +-inf is exact, so one scalar choice on the parameter replaces
    a choice per clipped element."""
    return ca.if_else(bound > 0, bound, ca.inf)


def saturate_voltage(voltage, voltage_limit):
    """Clip to +-V_max element-wise; ``voltage_limit = 0`` means no limit."""
    limit = effective_limit(voltage_limit)
    return ca.fmin(ca.fmax(voltage, -limit), limit)
