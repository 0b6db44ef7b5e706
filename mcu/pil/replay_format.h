/* Binary files exchanged between the host tests and the PIL firmware
 * (mcu/pil/replay_io.py writes and reads the same layout). Little-endian,
 * float32, no padding: both ends are little-endian and every field is 4
 * bytes, so the structs below are the file layout.
 *
 * Input file:  replay_header_t, float parameters[n_parameters],
 *              then n_records x replay_input_t
 * Output file: n_records x replay_output_t */
#ifndef MCU_REPLAY_FORMAT_H
#define MCU_REPLAY_FORMAT_H

#include <stdint.h>

#include "wmr_dimensions.h"

#define REPLAY_MAGIC 0x52524D57u /* "WMRR" */
#define REPLAY_VERSION 1u
#define REPLAY_PARAMETERS WMR_NP_CONTROLLER /* model/names.py CONTROLLER_PARAMETERS */

typedef struct {
    uint32_t magic;
    uint32_t version;
    uint32_t n_parameters;   /* REPLAY_PARAMETERS */
    uint32_t n_records;
    uint32_t record_floats;  /* sizeof(replay_input_t) / 4, a layout check */
    uint32_t flags;          /* reserved, 0 */
} replay_header_t;

/* One controller sample's inputs, orders of model/names.py. */
typedef struct {
    float pose[WMR_NPOSE];       /* x [m], y [m], theta [rad] */
    float velocity[WMR_NVELOCITY];   /* v [m/s], w [rad/s] */
    float reference[WMR_NREF];  /* x_r, y_r, theta_r, v_r, w_r, v_r_dot, w_r_dot */
    float state[WMR_NZ];      /* integral_v [m], integral_w [rad], gamma_1, gamma_2 */
} replay_input_t;

/* What the firmware computed for that sample. */
typedef struct {
    int32_t status;            /* controller status, 0 = ok */
    uint32_t instructions;     /* retired instructions of the step (icount) */
    float torque[WMR_NWHEELS];           /* [N m] right, left */
    float voltage[WMR_NWHEELS];          /* [V] */
    float state_next[WMR_NZ];       /* z_{k+1} */
    float surface[WMR_NWHEELS];
    float velocity_error[WMR_NWHEELS];
    float tracking_error[WMR_NQE];   /* x_e, y_e, theta_e (wrapped) */
    float saturated;           /* 0 or 1 */
} replay_output_t;

#endif
