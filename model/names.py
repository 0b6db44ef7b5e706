"""Ordered names of every vector the model exchanges.

These lists are the single source of sizes and orders: the CasADi Functions are
built from them, the generated C dimension header is written from them, and the
simulation's CSV columns are derived from them.  Reordering an entry is an ABI
change of the generated C.
"""

__all__ = [
    "PLANT_STATE",
    "POSE",
    "VELOCITY",
    "REFERENCE",
    "TRACKING_ERROR",
    "WHEELS",
    "CONTROLLER_STATE",
    "CONTROLLER_PARAMETERS",
    "PLANT_PARAMETERS",
    "MOTOR_PARAMETERS",
    "CSV_COLUMNS",
    "TRUTH",
    "LYAPUNOV_SAMPLE",
    "METRICS_ACCUMULATOR",
    "METRICS",
]

#: Posture q = [x, y, theta] (2) [m, m, rad].
POSE = ["x", "y", "theta"]
#: Body velocities p = [v, w] (2) [m/s, rad/s].
VELOCITY = ["v", "w"]
#: Plant state: posture then body velocities.
PLANT_STATE = POSE + VELOCITY
#: One reference sample: posture, velocities and their time derivatives.
REFERENCE = ["x_r", "y_r", "theta_r", "v_r", "w_r", "v_r_dot", "w_r_dot"]
#: Tracking error in the robot frame (5).
TRACKING_ERROR = ["x_e", "y_e", "theta_e"]
#: Per-wheel vectors (torques, voltages, wheel speeds): right then left.
WHEELS = ["right", "left"]
#: Controller state: integral of e_c (14) and the adaptive gain estimate (30).
CONTROLLER_STATE = ["integral_v", "integral_w", "gamma_1", "gamma_2"]

#: What the controller knows: nominal robot and motor, gains, safety limits.
CONTROLLER_PARAMETERS = [
    "mass",                 # nominal m [kg]
    "inertia",              # nominal I [kg m^2]
    "wheel_separation",     # 2R [m]
    "wheel_radius",         # r [m]
    "armature_resistance",  # R_a [ohm]
    "torque_constant",      # k_t [N m/A]
    "back_emf_constant",    # k_b [V s/rad]
    "gear_ratio",           # N [-]
    "voltage_limit",        # V_max [V]; 0 = no saturation
    "k1",                   # kinematic gain (7) [1/s]
    "k2",                   # kinematic gain (7) [1/m^2]
    "k3",                   # kinematic gain (7) [1/m]
    "beta",                 # PI surface gain (14) [1/s]
    "epsilon",              # boundary layer (29) [m/s, rad/s]
    "switching_gain_1",     # SMC K1 (28) [m/s^2]
    "switching_gain_2",     # SMC K2 (28) [rad/s^2]
    "rho_1",                # adaptation gain (30) [1/s^2]
    "rho_2",                # adaptation gain (30) [1/s^2]
    "gamma_max_1",          # bound on gamma_1 [m/s^2]; 0 = unbounded (paper)
    "gamma_max_2",          # bound on gamma_2 [rad/s^2]; 0 = unbounded (paper)
    "integral_limit_1",     # bound on |integral_v| [m]; 0 = unbounded (paper)
    "integral_limit_2",     # bound on |integral_w| [rad]; 0 = unbounded (paper)
    "anti_windup",          # 1 = freeze integral and gamma while V saturates
    "sample_period",        # controller period T_s [s] (sampled step only)
]

#: What the simulated world is: true robot, motor, disturbance and payload.
PLANT_PARAMETERS = [
    "mass",                   # true m before the payload [kg]
    "inertia",                # true I before the payload [kg m^2]
    "wheel_separation",       # 2R [m]
    "wheel_radius",           # r [m]
    "armature_resistance",    # R_a [ohm]
    "torque_constant",        # k_t [N m/A]
    "back_emf_constant",      # k_b [V s/rad]
    "gear_ratio",             # N [-]
    "disturbance_amplitude",  # tau_d amplitude [m/s^2, rad/s^2]
    "disturbance_frequency",  # tau_d angular frequency [rad/s]
    "payload_time",           # when m and I step up [s]
    "payload_factor",         # relative step of m and I (0.5 = +50 %)
]

#: The motor constants of (48) in the order the motor Functions take them.
MOTOR_PARAMETERS = ["armature_resistance", "torque_constant", "back_emf_constant", "gear_ratio"]

#: Spec section 8: simulation CSV columns, in this order (public contract).
CSV_COLUMNS = [
    "t", "x", "y", "theta", "v", "w",
    "x_r", "y_r", "theta_r", "v_r", "w_r",
    "x_e", "y_e", "theta_e", "e_v", "e_w", "s1", "s2", "gamma1", "gamma2",
    "tau_r", "tau_l", "volt_r", "volt_l",
]

#: Per closed-loop period, beyond the row: the true tracking error (5) of the
#: plant (theta_e unwrapped), the lumped uncertainty delta (25) per channel,
#: the integral of e_c and whether a voltage saturated (1) or not (0).
TRUTH = ["x_e", "y_e", "theta_e", "delta_1", "delta_2", "integral_v", "integral_w",
         "saturated"]

#: What the second metrics pass (max V with the run's Gamma*) reads per row.
LYAPUNOV_SAMPLE = ["x_e", "y_e", "theta_e", "s1", "s2", "gamma1", "gamma2"]

#: Running state of the metrics over a run's rows, in row order.
METRICS_ACCUMULATOR = [
    "samples", "first_t", "last_t",
    "sum_abs_x_e", "sum_abs_y_e", "sum_abs_theta_e", "sum_error_norm", "sum_speed_error",
    "torque_variation", "voltage_variation",
    "previous_tau_r", "previous_tau_l", "previous_volt_r", "previous_volt_l",
    "final_error", "final_position_error", "final_heading_error",
    "gamma_star_1", "gamma_star_2", "max_gamma", "max_integral", "saturated_samples",
    "max_lyapunov", "finite",
]

#: The metrics of a run: Table 1's (51) and chattering measures, then the campaign's.
METRICS = [
    "x_e", "y_e", "theta_e", "mse", "chatter", "torque_variation", "voltage_variation",
    "final_error", "final_position_error", "final_heading_error", "max_lyapunov",
    "max_gamma", "gamma_star_1", "gamma_star_2", "max_integral", "saturated_fraction",
]
