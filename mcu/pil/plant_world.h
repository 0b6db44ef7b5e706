/* The simulated robot behind hal.h for closed-loop PIL: the generated float
 * plant step wmr_plant_rk4 (the same model as the host simulation), with
 * the voltage held over each control period. */
#ifndef MCU_PLANT_WORLD_H
#define MCU_PLANT_WORLD_H

#include <stdint.h>

#include "hal.h"
#include "wmr_dimensions.h"

typedef struct {
    float state[WMR_NX_PLANT];             /* x [m], y [m], theta [rad], v [m/s], w [rad/s] */
    float parameters[WMR_NP_PLANT];        /* true robot, motor, disturbance, payload */
    float dt_s;                            /* RK4 step [s] */
    uint32_t steps_per_sample;             /* RK4 steps per control period */
    uint32_t steps;                        /* RK4 steps taken; t = steps * dt_s */
} plant_world_t;

void plant_world_init(plant_world_t *p, const float q0[3], const float parameters[WMR_NP_PLANT],
                      float dt_s, uint32_t steps_per_sample);
/* A hal_world_t whose ctx is p. */
hal_world_t plant_world_hal(plant_world_t *p);

#endif
