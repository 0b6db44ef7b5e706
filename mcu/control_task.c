#include "control_task.h"

#include "hal.h"
#include "wmr_reference_eight.h"
#include "wmr_reference_line.h"

/* Called without work arrays below; a model change that needs them must fail here. */
_Static_assert(wmr_reference_eight_SZ_IW == 0 && wmr_reference_eight_SZ_W == 0, "work arrays");
_Static_assert(wmr_reference_line_SZ_IW == 0 && wmr_reference_line_SZ_W == 0, "work arrays");

int control_task_init(control_task_t *task, const float parameters[WMR_NP_CONTROLLER],
                      const float initial_gamma[2], control_trajectory_t trajectory)
{
    task->trajectory = trajectory;
    task->period_s = parameters[WMR_CONTROLLER_PARAMETER_SAMPLE_PERIOD];
    task->wheel_radius_m = parameters[WMR_CONTROLLER_PARAMETER_WHEEL_RADIUS];
    task->wheel_separation_m = parameters[WMR_CONTROLLER_PARAMETER_WHEEL_SEPARATION];
    task->samples = 0u;
    task->faults = 0u;
    task->status = wmr_asmc_controller_init(&task->controller, parameters, initial_gamma);
    return task->status;
}

static void reference_at(control_trajectory_t trajectory, float t_s, float out[WMR_NREF])
{
    const float *arg[1] = {&t_s};
    float *res[1] = {out};
    if (trajectory == CONTROL_TRAJECTORY_EIGHT) {
        (void)wmr_reference_eight(arg, res, 0, 0, 0);
    } else {
        (void)wmr_reference_line(arg, res, 0, 0, 0);
    }
}

int control_task_step(control_task_t *task)
{
    hal_sensors_t sensed;
    hal_read_sensors(&sensed);
    /* t_k from the sample index, not by accumulation: no drift over a run. */
    task->time_s = (float)task->samples * task->period_s;
    reference_at(task->trajectory, task->time_s, task->reference);

    /* (49) inverted: body velocities from the two wheel encoders. */
    const float r = task->wheel_radius_m;
    const float w_right = sensed.wheel_speed_rad_s[WMR_WHEEL_RIGHT];
    const float w_left = sensed.wheel_speed_rad_s[WMR_WHEEL_LEFT];
    task->velocity[WMR_VELOCITY_V] = 0.5f * r * (w_right + w_left);
    task->velocity[WMR_VELOCITY_W] = r * (w_right - w_left) / task->wheel_separation_m;
    const float pose[WMR_NPOSE] = {sensed.x_m, sensed.y_m, sensed.theta_rad};

    task->status = wmr_asmc_controller_step(&task->controller, pose, task->velocity,
                                            task->reference, &task->output);
    task->faults += task->status != WMR_STATUS_OK;
    const hal_actuators_t u = {{task->output.voltage[WMR_WHEEL_RIGHT],
                                task->output.voltage[WMR_WHEEL_LEFT]}};
    hal_write_actuators(&u);
    task->samples++;
    return task->status;
}
