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
    "ADAPTIVE_LAWS",
    "PLANT_PARAMETERS",
    "MOTOR_PARAMETERS",
    "CSV_COLUMNS",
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
    "sigma",                # sigma-modification leakage; 0 = none (paper)
    "e_modification",       # e-modification leakage [1/(m/s)]; 0 = none (paper)
    "dead_zone",            # no adaptation while |s_i| <= dead_zone [m/s, rad/s]; 0 = none
    "projection_bound",     # projection keeps Gamma_hat_i <= bound; 0 = none (paper)
]

#: Adaptive laws of the ASMC (config ``adaptive.law``): each switches on one of
#: the parameters above, the others stay 0.
ADAPTIVE_LAWS = ["paper", "sigma", "e_modification", "dead_zone", "projection"]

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
