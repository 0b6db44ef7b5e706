/* Hand-written float ASMC sample: the yardstick the generated step is
 * measured against (instructions per step). Same contract as the CasADi
 * Function wmr_asmc_step (model/functions.py, controller_step("asmc")):
 * same inputs in the same orders, same outputs, same saturation,
 * anti-windup and bounds, same adaptive law (30) with its robust
 * modifications (model/controller.py), parameters passed every call
 * (nothing cached at init), so the two do the same work. No input guard: compare it with the
 * raw generated step; the guard's cost is measured separately. */
#ifndef HANDWRITTEN_ASMC_STEP_H
#define HANDWRITTEN_ASMC_STEP_H

#include "wmr_dimensions.h"

/* Orders follow model/names.py. */
enum {
    HW_POSE = 3,      /* x [m], y [m], theta [rad] */
    HW_VELOCITY = 2,  /* v [m/s], w [rad/s] */
    HW_REFERENCE = 7, /* x_r, y_r, theta_r, v_r, w_r, v_r_dot, w_r_dot */
    HW_STATE = 4,     /* integral_v [m], integral_w [rad], gamma_1, gamma_2 */
    HW_PARAMETERS = WMR_NP_CONTROLLER, /* enum wmr_controller_parameter_index */
};

typedef struct {
    float torque_nm[2];       /* applied wheel torque, right/left [N m] */
    float voltage_v[2];       /* motor voltage after the limit [V] */
    float state_next[4];      /* z_{k+1}, order of HW_STATE */
    float surface[2];         /* s [m/s, rad/s] */
    float velocity_error[2];  /* e_c [m/s, rad/s] */
    float tracking_error[3];  /* x_e [m], y_e [m], theta_e wrapped to (-pi, pi] [rad] */
    float saturated;          /* 1 if any voltage was clipped, else 0 */
} hw_asmc_out_t;

void hw_asmc_step(const float pose[HW_POSE], const float velocity[HW_VELOCITY],
                  const float reference[HW_REFERENCE], const float state[HW_STATE],
                  const float parameters[HW_PARAMETERS], hw_asmc_out_t *out);

#endif
