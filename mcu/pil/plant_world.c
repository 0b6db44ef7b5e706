#include "plant_world.h"

#include <string.h>

#include "wmr_plant_rk4.h"

_Static_assert(wmr_plant_rk4_SZ_IW == 0 && wmr_plant_rk4_SZ_W == 0, "called without work arrays");

void plant_world_init(plant_world_t *p, const float q0[3], const float parameters[WMR_NP_PLANT],
                      float dt_s, uint32_t steps_per_sample)
{
    memset(p, 0, sizeof *p);
    memcpy(p->state, q0, 3u * sizeof(float)); /* starts at rest */
    memcpy(p->parameters, parameters, sizeof p->parameters);
    p->dt_s = dt_s;
    p->steps_per_sample = steps_per_sample;
}

static void sense(void *ctx, hal_sensors_t *out)
{
    const plant_world_t *p = ctx;
    /* Ideal encoders and pose estimate: (49) from the true body velocities. */
    const float half = 0.5f * p->parameters[WMR_PLANT_PARAMETER_WHEEL_SEPARATION];
    const float r = p->parameters[WMR_PLANT_PARAMETER_WHEEL_RADIUS];
    const float v = p->state[WMR_PLANT_STATE_V], w = p->state[WMR_PLANT_STATE_W];
    out->wheel_speed_rad_s[WMR_WHEEL_RIGHT] = (v + half * w) / r;
    out->wheel_speed_rad_s[WMR_WHEEL_LEFT] = (v - half * w) / r;
    out->x_m = p->state[WMR_PLANT_STATE_X];
    out->y_m = p->state[WMR_PLANT_STATE_Y];
    out->theta_rad = p->state[WMR_PLANT_STATE_THETA];
}

static void advance(void *ctx, const hal_actuators_t *u, float period_s)
{
    plant_world_t *p = ctx;
    (void)period_s; /* the plant keeps its own time base, dt_s x steps */
    for (uint32_t j = 0; j < p->steps_per_sample; ++j) {
        float next[WMR_NX_PLANT];
        const float t = (float)p->steps * p->dt_s;
        const float *arg[5] = {p->state, u->voltage_v, &t, &p->dt_s, p->parameters};
        float *res[1] = {next};
        (void)wmr_plant_rk4(arg, res, 0, 0, 0);
        memcpy(p->state, next, sizeof next);
        p->steps++;
    }
}

hal_world_t plant_world_hal(plant_world_t *p)
{
    return (hal_world_t){p, sense, advance};
}
