/* Hand-written ASMC step (bench yardstick); see asmc_step.c. */
#ifndef BENCH_HANDWRITTEN_ASMC_STEP_H
#define BENCH_HANDWRITTEN_ASMC_STEP_H

#include "wmr_dimensions.h"

#ifndef WMR_REAL
#define WMR_REAL double
#endif
typedef WMR_REAL real;

/* parameters in the order of enum wmr_controller_parameter_index. */
int handwritten_asmc_step(const real pose[3], const real velocity[2], const real reference[7],
                          const real state[4], const real parameters[WMR_NP_CONTROLLER],
                          real torque[2], real voltage[2], real state_next[4], real surface[2],
                          real velocity_error[2], real tracking_error[3], real *saturated);

#endif
