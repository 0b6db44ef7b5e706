/* The firmware's control task: once per HAL tick, sense, take the reference
 * sample, run the generated typed float ASMC controller, actuate. Knows
 * nothing of QEMU or of the plant; hal.h is its only view of the machine. */
#ifndef MCU_CONTROL_TASK_H
#define MCU_CONTROL_TASK_H

#include <stdint.h>

#include "wmr_asmc_controller.h"

typedef enum { CONTROL_TRAJECTORY_LINE = 0, CONTROL_TRAJECTORY_EIGHT = 1 } control_trajectory_t;

typedef struct {
    wmr_asmc_controller controller;  /* generated API state (integrals, Gamma_hat) */
    control_trajectory_t trajectory;
    float period_s;                  /* T_s, from the controller parameters [s] */
    float wheel_radius_m;            /* r, to turn wheel speeds into v, w [m] */
    float wheel_separation_m;        /* 2R [m] */
    uint32_t samples;                /* control_task_step calls so far */
    uint32_t faults;                 /* samples whose status was not WMR_STATUS_OK */
    int status;                      /* last wmr_status */
    float time_s;                    /* t_k of the last sample [s] */
    float velocity[WMR_NVELOCITY];   /* last measured v [m/s], w [rad/s] */
    float reference[WMR_NREF];       /* last reference sample, WMR_REFERENCE_* order */
    wmr_controller_output output;    /* last controller output (zero on a fault) */
} control_task_t;

/* Status of wmr_asmc_controller_init; the task must not run unless OK. */
int control_task_init(control_task_t *task, const float parameters[WMR_NP_CONTROLLER],
                      const float initial_gamma[2], control_trajectory_t trajectory);

/* One sample, to be called right after hal_wait_tick(). Returns the status;
 * on a fault the voltages written are zero (the API's safe output). */
int control_task_step(control_task_t *task);

#endif
