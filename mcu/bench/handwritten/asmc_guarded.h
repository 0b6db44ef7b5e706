/* Hand-written GUARDED float ASMC sample: hw_asmc_step (asmc_step.h) behind
 * a hand-written fault guard with the semantics of the typed generated API
 * wmr_asmc_controller_step, so the two can be compared like for like.
 *
 * Every sample, all 44 inputs (pose, velocity, reference, state and the 28
 * parameters, which are passed every call as in hw_asmc_step) are checked
 * against the limits of model/limits.py; a refusal, or a finite input whose
 * outputs come out non-finite, returns a fault status with an all-zero
 * output and the controller state left untouched. */
#ifndef HANDWRITTEN_ASMC_GUARDED_H
#define HANDWRITTEN_ASMC_GUARDED_H

#include "asmc_step.h"

/* Same values as enum wmr_status / model/limits.py Status. */
enum {
    HW_STATUS_OK = 0,
    HW_STATUS_NOT_FINITE = 1,   /* an input element is NaN or +-Inf */
    HW_STATUS_OUT_OF_RANGE = 2, /* an input element is finite but outside its limits */
    HW_STATUS_BAD_OUTPUT = 3,   /* inputs valid, an output came out non-finite */
};

/* What the typed API's wmr_controller_output holds. */
typedef struct {
    float torque_nm[2];      /* [N m] right, left */
    float voltage_v[2];      /* [V] */
    float surface[2];        /* s [m/s, rad/s] */
    float velocity_error[2]; /* e_c [m/s, rad/s] */
    float tracking_error[3]; /* x_e [m], y_e [m], theta_e [rad] */
    int saturated;           /* 1 if a voltage was clipped */
} hw_guarded_out_t;

/* One guarded sample. state (HW_STATE order) is the controller state, read
 * and, only on HW_STATUS_OK, advanced in place by T_s. On any other status
 * *out is all zero and state is unchanged. */
int hw_asmc_guarded_step(float state[HW_STATE], const float pose[HW_POSE],
                         const float velocity[HW_VELOCITY], const float reference[HW_REFERENCE],
                         const float parameters[HW_PARAMETERS], hw_guarded_out_t *out);

/* The input test alone: 1 if every element is finite and inside its limits. */
int hw_inputs_valid(const float pose[HW_POSE], const float velocity[HW_VELOCITY],
                    const float reference[HW_REFERENCE], const float state[HW_STATE],
                    const float parameters[HW_PARAMETERS]);

#endif
