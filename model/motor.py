"""DC gearmotor per wheel, eq. (43)-(50), with the driver's voltage limit."""

from __future__ import annotations

import casadi as ca

__all__ = ["voltage_from_torque", "torque_from_voltage", "saturate_voltage"]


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


def saturate_voltage(voltage, voltage_limit):
    """Clip to +-V_max element-wise; ``voltage_limit = 0`` means no limit."""
    clipped = ca.fmin(ca.fmax(voltage, -voltage_limit), voltage_limit)
    return ca.if_else(voltage_limit > 0, clipped, voltage)
